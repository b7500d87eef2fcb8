# Benchmark of the particle filter (perception/localisation, issue 19) on the synthetic site
# of tests/perception_localisation/synthetic_site.hpp (shared with the tests, so both judge
# the same scene); each time also as a ratio against a straightforward update (per particle
# and cell: Eigen rotation, the saved map's own cell lookup, occupancy from elevation minus
# ground) measured in the same run.
if(TARGET benchmark::benchmark)
  add_executable(bench_localisation bench_localisation.cpp)
  target_include_directories(bench_localisation PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception_localisation)
  target_link_libraries(bench_localisation PRIVATE footing::perception_localisation benchmark::benchmark
    footing_bench_common footing_warnings)
endif()
