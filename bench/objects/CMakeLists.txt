# Benchmark of the object classifier's random forest (perception/objects, issue 19): predict
# per object for 10, 100 and 200 trees, as a ratio against a nearest-class-mean classifier
# measured in the same run.
if(TARGET benchmark::benchmark)
  add_executable(bench_objects bench_objects.cpp)
  target_link_libraries(bench_objects PRIVATE footing::perception_objects benchmark::benchmark footing_warnings)
endif()
