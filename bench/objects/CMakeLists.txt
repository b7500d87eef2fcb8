# Benchmark of the clustering and the per-object features (perception/objects, issue 19)
# on the synthetic sweep of tests/perception_obstacles/synthetic_sweep.hpp (the obstacle
# benchmark's scene); each clustering time also as a ratio against a brute-force O(n^2)
# clustering of the same points measured in the same run.
if(TARGET benchmark::benchmark)
  add_executable(bench_objects bench_objects.cpp)
  target_include_directories(bench_objects PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception_obstacles)
  target_link_libraries(bench_objects PRIVATE footing::perception_objects benchmark::benchmark footing_warnings)
endif()
