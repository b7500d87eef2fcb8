# Benchmarks of perception/objects (issue 19).
# bench_object_clusters: the clustering and the per-object features on the synthetic sweep
# of tests/perception_obstacles/synthetic_sweep.hpp (the obstacle benchmark's scene); each
# clustering time also as a ratio against a brute-force O(n^2) clustering of the same
# points measured in the same run.
# bench_object_forest: the object classifier's random forest, predict per object for 10,
# 100 and 200 trees, as a ratio against a nearest-class-mean classifier measured in the
# same run.
if(TARGET benchmark::benchmark)
  add_executable(bench_object_clusters bench_object_clusters.cpp)
  target_include_directories(bench_object_clusters PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception_obstacles)
  target_link_libraries(bench_object_clusters PRIVATE footing::perception_objects benchmark::benchmark
    footing_bench_common footing_warnings)
  add_executable(bench_object_forest bench_object_forest.cpp)
  target_link_libraries(bench_object_forest PRIVATE footing::perception_objects benchmark::benchmark
    footing_bench_common footing_warnings)
endif()
