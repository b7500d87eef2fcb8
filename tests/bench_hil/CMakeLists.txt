# footing::bench_hil (bench/hil): the whole bench, short: one moving scenario, Color +
# likelihood, every fault kind. The tool exits non-zero when a fault is not counted, not
# noticed in time, not recovered from, or when a scan built from corrupted bytes reached
# the pipeline. Host presets only (FOOTING_BUILD_BENCH is off in asan and cross).
# The report's class colours come from the one terrain palette.
if(FOOTING_BUILD_BENCH AND TARGET footing_bench_hil)
  footing_add_test(hil_report_colours SOURCES test_report_colours.cpp LIBS footing::bench_hil)
  # The report's data files (what report_figures.py draws from) and render_figures().
  footing_add_test(hil_report_data SOURCES test_report_data.cpp LIBS footing::bench_hil footing::platform)
  # The per-class scores: F1, macro-F1, the weakest class, and the report's columns.
  footing_add_test(hil_class_scores SOURCES test_class_scores.cpp LIBS footing::bench_hil)
  # Issue 15: the ground estimator against the per-return truth, obstacle_metrics.csv's rows
  # and the obstacle features file's preamble.
  footing_add_test(hil_obstacle_metrics SOURCES test_obstacle_metrics.cpp LIBS footing::bench_hil)
  # Issue 19: the object rows of --object-features (clusters, majority truth, purity, drops).
  footing_add_test(hil_object_rows SOURCES test_object_evaluation.cpp LIBS footing::bench_hil)
endif()
# The report's matplotlib figures (bench/hil/tools/report_figures.py) on the small report
# in figures/: sizes, the palette's colours in the legends, errors naming file:line, exit
# 3 without matplotlib. Needs /usr/bin/python3 with python3-matplotlib (scripts/setup);
# without it the test fails, saying so. Where the bench is built (host presets).
if(FOOTING_BUILD_BENCH AND TARGET footing-bench AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME bench_report_figures
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_figures_test.py ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/report_figures)
  set_tests_properties(bench_report_figures PROPERTIES LABELS "figures" TIMEOUT 300)
endif()
if(FOOTING_BUILD_BENCH AND TARGET footing-bench)
  add_test(NAME bench_faults
    COMMAND footing-bench --scenario outdoor1 --segmenter color --classifier likelihood --duration 5
            --faults "checksum@1.0,corrupt@1.2,drop@1.4:2,unplug@1.6:0.4,camera-stall@2.4:0.7,bus-off@3.2:0.2"
            --report ${CMAKE_CURRENT_BINARY_DIR}/bench_faults)
  set_tests_properties(bench_faults PROPERTIES LABELS "bench" TIMEOUT 600)
endif()
# The terrain map's scores (bench/hil/src/map_scoring.hpp) on small synthetic maps and truths.
if(FOOTING_BUILD_BENCH AND TARGET footing_bench_hil)
  footing_add_test(hil_map_scoring SOURCES test_map_scoring.cpp LIBS footing::bench_hil)
endif()
