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

# The loop with the live view and a viewer that never reads (issue 16;
# run_live_view_bench.py, docs/live_view.md): the ctest only checks that a short run
# produces every figure and that the viewer did get stuck (messages dropped for it).
if(TARGET footingd AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME live_view_bench_smoke
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_live_view_bench.py $<TARGET_FILE:footingd>
            --seconds 3 --warmup 1 --training 25000 --no-realtime
            --json ${CMAKE_CURRENT_BINARY_DIR}/live_view_bench_smoke.json)
  # Three footingd start-ups (each waited for on its daemon.ready line, at most 120 s): the
# timeout leaves room for ASan's slower start.
set_tests_properties(live_view_bench_smoke PROPERTIES LABELS "bench;live_view" TIMEOUT 480 RUN_SERIAL TRUE)
endif()
