# The simulated world of the HIL bench (issue 8): scene files, ray casting, the laser's
# and the camera's view with ground truth, and the collection mode. Portable C++ (no OS
# headers), but bench code: it reads files and may throw internally at the YAML boundary.
add_library(footing_bench_world STATIC
  src/scene.cpp
  src/laser_model.cpp
  src/world.cpp
  src/render.cpp
  src/collect.cpp)
add_library(footing::bench_world ALIAS footing_bench_world)
target_include_directories(footing_bench_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(footing_bench_world
  PUBLIC footing::core footing_dep::eigen
  PRIVATE footing_dep::yaml_cpp Threads::Threads footing_warnings)
target_compile_definitions(footing_bench_world PRIVATE
  FOOTING_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/bench/scenarios")

add_subdirectory(tools)
