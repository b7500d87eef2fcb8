# The simulated world of the HIL bench (issue 8): scene files, ray casting, the laser's
# and the camera's view with ground truth, and the collection mode. Portable C++ (no OS
# headers), but bench code: it reads files (platform::read_file) and may throw internally at
# the YAML boundary.
# The built-in scenarios are compiled in (see cmake/embed_scenarios.cmake).
file(GLOB footing_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/scenarios/*.yaml)
set(footing_builtin_scenarios_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
add_custom_command(
  OUTPUT ${footing_builtin_scenarios_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${footing_builtin_scenarios_cpp} "-DSCENARIOS=${footing_scenario_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${footing_scenario_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Compiling in the built-in scenarios"
  VERBATIM)

add_library(footing_bench_world STATIC
  ${footing_builtin_scenarios_cpp}
  src/scene.cpp
  src/laser_model.cpp
  src/world.cpp
  src/render.cpp
  src/collect.cpp)
add_library(footing::bench_world ALIAS footing_bench_world)
target_include_directories(footing_bench_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(footing_bench_world
  PUBLIC footing::core footing_dep::eigen
  PRIVATE footing::platform footing_dep::yaml_cpp Threads::Threads footing_warnings)

add_subdirectory(tools)
