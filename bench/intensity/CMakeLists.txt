# Intensity benchmarks (host only): classification time against a trivial pass and the
# 1 ms / 25,000 points target, training time against the 30 s / 12M readings target, and
# the accuracy of each classifier on synthetic segments.
if(TARGET benchmark::benchmark AND TARGET footing_intensity_tool_support)
  add_executable(bench_intensity bench_intensity.cpp)
  target_link_libraries(bench_intensity PRIVATE footing_intensity_tool_support benchmark::benchmark footing_warnings)
endif()

# The incidence-angle experiment (issue #3): range-only against (range bin, incidence bin)
# models on collected or scanned readings. A harness library (tested in tests/incidence_harness)
# and its tool; run_incidence_experiment.sh reproduces docs/intensity-model.md's figures.
if(TARGET footing_intensity_tool_support)
  add_library(footing_incidence_harness STATIC incidence_harness.cpp)
  target_include_directories(footing_incidence_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(footing_incidence_harness PUBLIC footing::perception_intensity footing::core
    PRIVATE footing_warnings)
  footing_module(footing_incidence_harness bench ALLOWED core perception)
  add_executable(footing-incidence-experiment footing_incidence_experiment.cpp)
  target_link_libraries(footing-incidence-experiment PRIVATE footing_incidence_harness
    footing_intensity_tool_support footing::tool footing_warnings)
endif()
