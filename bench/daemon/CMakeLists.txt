# footingd on the simulated HAL: scan-to-CAN latency, memory and CPU against issue #9's
# targets (run_daemon_bench.py; docs/daemon.md, "Benchmarks"). The ctest only checks
# that a short run produces every figure: the targets are not asserted (shared machine).
if(TARGET footingd AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME daemon_bench_smoke
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_daemon_bench.py $<TARGET_FILE:footingd>
            --seconds 3 --warmup 1 --training 25000 --world-scan none --no-realtime
            --json ${CMAKE_CURRENT_BINARY_DIR}/daemon_bench_smoke.json)
  set_tests_properties(daemon_bench_smoke PROPERTIES LABELS "bench" TIMEOUT 90 RUN_SERIAL TRUE)
endif()
