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

# Issue 19's route protocol (docs/localisation.md, "The route protocol"): the test of one
# run's observations on another run's map (route_protocol) and footing-localise, which runs
# the routes through the HIL bench.
if(TARGET footing::bench_hil)
  add_library(footing_route_protocol STATIC route_protocol.cpp run_files.cpp)
  target_include_directories(footing_route_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(footing_route_protocol PUBLIC footing::bench_hil footing::perception_localisation
    footing_bench_common footing::platform_io PRIVATE footing_warnings)
  footing_module(footing_route_protocol bench ALLOWED core perception hal locomotion_if platform platform_io sim tools)
  add_executable(footing-localise footing_localise.cpp)
  target_link_libraries(footing-localise PRIVATE footing_route_protocol footing::tool footing::platform footing_warnings)
endif()
