# Benchmark of the terrain map (perception/mapping, issue 14): one scan's update, the
# geometry layers, the CRF's spatial step and the whole spatio-temporal step, each also as
# a ratio against the Gibbs-sampling reference (paper 000's solver) measured in the same run.
if(TARGET benchmark::benchmark)
  add_executable(bench_map bench_map.cpp)
  target_link_libraries(bench_map PRIVATE footing::perception_mapping benchmark::benchmark footing_bench_common footing_warnings)
endif()
