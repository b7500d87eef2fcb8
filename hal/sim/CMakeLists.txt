# Simulated devices at the byte level. The SCIP 2.0 sensor produces the bytes a real
# UTM-30LX would; SimScipServer carries them over a pty or loopback TCP.
footing_library(hal_sim MODULE hal ALLOWED core
  SOURCES
    src/sim_scip_sensor.cpp
    src/sim_scip_server.cpp
    src/scripted_gpio.cpp
  PUBLIC_LIBS footing::hal_interfaces Threads::Threads)
