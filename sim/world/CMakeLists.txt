# The simulated world (issue 8): scene files, ray casting, the laser's and the camera's
# view with ground truth, and the collection mode. Portable C++ (no OS headers); it reads
# scene files through platform_io (read_file, the YAML reader and its schema layer).
# The built-in scenarios (sim/scenarios) are compiled in (see cmake/embed_scenarios.cmake).
file(GLOB footing_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/sim/scenarios/*.yaml)
set(footing_builtin_scenarios_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
add_custom_command(
  OUTPUT ${footing_builtin_scenarios_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${footing_builtin_scenarios_cpp} "-DSCENARIOS=${footing_scenario_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${footing_scenario_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Compiling in the built-in scenarios"
  VERBATIM)

footing_library(sim_world MODULE sim ALLOWED core platform_io
  EXTERNAL footing_dep::eigen footing_dep::yaml_cpp
  SOURCES
    ${footing_builtin_scenarios_cpp}
    src/scene.cpp
    src/laser_model.cpp
    src/world.cpp
    src/render.cpp
    src/collect.cpp
    src/truth.cpp
  PUBLIC_LIBS footing::core footing::platform_io footing_dep::eigen
  PRIVATE_LIBS footing_dep::yaml_cpp Threads::Threads)

add_subdirectory(tools)
