# The bench is built on hosted host builds only (bench/ is skipped in cross and asan presets).
if(TARGET footing_bench_hil)
  footing_add_test(hil SOURCES test_sim_link.cpp LIBS footing::bench_hil)
endif()
