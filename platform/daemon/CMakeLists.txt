# footingd: the composition root (library footing::daemon, so tests can drive its loop)
# and the program. Packaging (install rules, CPack) is in platform/packaging/.
# The simulated devices come from sim/ through one seam, the device factory's simulated
# family (footing/daemon/sim_devices.hpp): with FOOTING_WITH_SIM it is footing::daemon_sim,
# the only platform library that may link sim/ (sim/ is added after platform/: the
# targets resolve at generate time); without, a stub that refuses `backend: sim`.
set(daemon_sources command_line.cpp composition_root.cpp composition_devices.cpp composition_replay.cpp acquisition_thread.cpp stream_taps.cpp device_geometry.cpp
  can_monitor.cpp startup_inputs.cpp)
set(daemon_allowed core perception hal locomotion_if platform)
set(daemon_private_libs footing::tool)
if(FOOTING_WITH_SIM)
  footing_library(daemon_sim MODULE platform
    ALLOWED core perception hal platform sim
    SOURCES sim_devices.cpp
    PUBLIC_LIBS footing::platform footing::perception footing::hal_interfaces
    PRIVATE_LIBS footing::sim_devices)
  list(APPEND daemon_private_libs footing::daemon_sim)
else()
  list(APPEND daemon_sources sim_devices_absent.cpp)
endif()
footing_library(daemon MODULE platform
  ALLOWED ${daemon_allowed}
  SOURCES ${daemon_sources}
  PUBLIC_LIBS footing::platform footing::hal footing::locomotion_if footing::onboard_core
  PRIVATE_LIBS ${daemon_private_libs})
target_compile_definitions(footing_daemon PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

add_executable(footingd main.cpp)
target_link_libraries(footingd PRIVATE footing::daemon footing::platform footing::tool footing_warnings)
target_compile_definitions(footingd PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../packaging/CMakeLists.txt OPTIONAL)
