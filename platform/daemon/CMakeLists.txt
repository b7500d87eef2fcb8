# footingd: the composition root (library footing::daemon, so tests can drive its loop)
# and the program. Packaging (install rules, CPack) is in platform/packaging/.
# The simulated devices come from bench/world and bench/hil, which every hosted build
# has (bench/ is added after platform/: the targets resolve at generate time).
set(daemon_sources command_line.cpp composition_root.cpp composition_devices.cpp composition_replay.cpp acquisition_thread.cpp stream_taps.cpp device_geometry.cpp
  can_monitor.cpp sim_world.cpp)
set(daemon_allowed core perception hal locomotion_if platform)
footing_library(daemon MODULE platform
  ALLOWED ${daemon_allowed}
  SOURCES ${daemon_sources}
  PUBLIC_LIBS footing::platform footing::hal footing::locomotion_if footing::terrain_pipeline
  PRIVATE_LIBS footing::geometry_camera_info footing::tool)
target_compile_definitions(footing_daemon PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")
target_link_libraries(footing_daemon PRIVATE footing::bench_hil)

add_executable(footingd main.cpp)
target_link_libraries(footingd PRIVATE footing::daemon footing::platform footing::tool footing_warnings)
target_compile_definitions(footingd PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../packaging/CMakeLists.txt OPTIONAL)
