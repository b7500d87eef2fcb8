# Benchmark of the ground and the per-point features (perception/obstacles, issue 15) on a
# synthetic sweep made by tests/perception_obstacles/synthetic_sweep.hpp (shared with the
# tests, so both judge the same scene); each time also as a ratio against a plain
# least-squares plane through every point measured in the same run.
if(TARGET benchmark::benchmark)
  add_executable(bench_obstacles bench_obstacles.cpp)
  target_include_directories(bench_obstacles PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception_obstacles)
  target_link_libraries(bench_obstacles PRIVATE footing::perception_obstacles benchmark::benchmark footing_bench_common footing_warnings)
  # The classifier benchmarks train their SVMs with LIBSVM (the obstacle tools' library,
  # there wherever benchmarks are: host builds find libsvm-dev as they find the benchmark).
  target_link_libraries(bench_obstacles PRIVATE footing_obstacle_tool_support)
endif()
