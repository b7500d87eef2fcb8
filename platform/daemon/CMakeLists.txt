# footingd: the composition root (library footing::daemon, so tests can drive its loop)
# and the program. Packaging (install rules, CPack) is in platform/packaging/.
#
# footing::device_factory makes every device footingd and the HIL bench's rig run, one
# function per device family (footing/daemon/device_factory.hpp), with the record taps
# on their streams. The simulated devices come from sim/ through one seam, the factory's
# simulated family (footing/daemon/sim_devices.hpp): with FOOTING_WITH_SIM it is
# footing::daemon_sim, the only platform library that may link sim/ (sim/ is added after
# platform/: the targets resolve at generate time); without, a stub that refuses
# `backend: sim`.
set(factory_sources device_factory.cpp stream_taps.cpp)
set(factory_private_libs "")
if(FOOTING_WITH_SIM)
  footing_library(daemon_sim MODULE platform
    ALLOWED core perception hal platform sim
    SOURCES sim_devices.cpp
    PUBLIC_LIBS footing::platform footing::perception footing::hal_interfaces
    PRIVATE_LIBS footing::sim_devices)
  list(APPEND factory_private_libs footing::daemon_sim)
else()
  list(APPEND factory_sources sim_devices_absent.cpp)
endif()
footing_library(device_factory MODULE platform
  ALLOWED core perception hal locomotion_if platform
  SOURCES ${factory_sources}
  PUBLIC_LIBS footing::platform footing::hal footing::onboard_core
  PRIVATE_LIBS ${factory_private_libs})

footing_library(daemon MODULE platform
  ALLOWED core perception hal locomotion_if platform
  SOURCES command_line.cpp composition_root.cpp composition_devices.cpp composition_report.cpp
    acquisition_queues.cpp acquisition_thread.cpp replay_source.cpp device_geometry.cpp can_monitor.cpp
    startup_inputs.cpp live_publisher.cpp live_encoders.cpp frame_tree.cpp
  EXTERNAL footing_dep::nlohmann_json
  PUBLIC_LIBS footing::device_factory footing::platform footing::hal footing::locomotion_if
    footing::onboard_core footing::live_view footing::foxglove
  PRIVATE_LIBS footing::tool footing_dep::nlohmann_json)
target_compile_definitions(footing_daemon PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

add_executable(footingd main.cpp)
target_link_libraries(footingd PRIVATE footing::daemon footing::platform footing::tool footing_warnings)
target_compile_definitions(footingd PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../packaging/CMakeLists.txt OPTIONAL)
