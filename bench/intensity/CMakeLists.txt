# Intensity benchmarks (host only): classification time against a trivial pass and the
# 1 ms / 25,000 points target, training time against the 30 s / 12M readings target, and
# the accuracy of each classifier on synthetic segments.
if(TARGET benchmark::benchmark AND TARGET footing_intensity_tool_support)
  add_executable(bench_intensity bench_intensity.cpp)
  target_link_libraries(bench_intensity PRIVATE footing_intensity_tool_support benchmark::benchmark footing_warnings)
endif()
