# The simulator's device adapters: what turns the simulated world into the bytes and
# frames of the simulated HAL backends (hal/sim, hal/sim_camera), and what the on-board
# pipeline must know about a scene (geometry, a trained intensity model).
#   world_range_source  the world ray-cast for each scan the simulated Hokuyo sends
#   sim_link_transport  the real Hokuyo driver's wire to the simulated sensor on simulated time
#   scene_setup         a scene's camera/laser/tilt geometry and its trained intensity model
#   sim_world           footingd's simulated devices (through platform/daemon/sim_devices.cpp)
footing_library(sim_devices MODULE sim ALLOWED core perception hal
  SOURCES
    src/sim_link_transport.cpp
    src/world_range_source.cpp
    src/scene_setup.cpp
    src/sim_world.cpp
  PUBLIC_LIBS footing::sim_world footing::hal_hokuyo footing::hal_sim footing::hal_sim_camera footing::perception_tilt
              footing::perception_geometry footing::perception_intensity footing::core)
