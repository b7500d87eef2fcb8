# footingd: the composition root (library footing::daemon, so tests can drive its loop)
# and the program. Packaging (install rules, CPack) is in platform/packaging/.
# With the bench (FOOTING_BUILD_BENCH) the simulated devices come from bench/world; a
# build without it (the cross presets) refuses `sim` laser and camera backends at start.
set(daemon_sources command_line.cpp composition_root.cpp acquisition_thread.cpp stream_taps.cpp device_geometry.cpp
  can_monitor.cpp)
set(daemon_allowed core perception hal locomotion_if platform)
if(FOOTING_BUILD_BENCH)
  list(APPEND daemon_sources sim_world.cpp)
endif()
footing_library(daemon MODULE platform
  ALLOWED ${daemon_allowed}
  SOURCES ${daemon_sources}
  PUBLIC_LIBS footing::platform footing::hal footing::locomotion_if footing::terrain_pipeline
  PRIVATE_LIBS footing::geometry_camera_info)
target_compile_definitions(footing_daemon PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")
if(FOOTING_BUILD_BENCH)
  # bench/ is added after platform/: the target is resolved at generate time.
  target_link_libraries(footing_daemon PRIVATE footing::bench_hil)
  target_compile_definitions(footing_daemon PRIVATE FOOTING_DAEMON_SIM_WORLD=1)
endif()

add_executable(footingd main.cpp)
target_link_libraries(footingd PRIVATE footing::daemon footing::platform footing_warnings)
target_compile_definitions(footingd PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../packaging/CMakeLists.txt OPTIONAL)
