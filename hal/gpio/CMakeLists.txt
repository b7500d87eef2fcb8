# GPIO through libgpiod 1.6 (line events with kernel timestamps), and the small consumers
# of GPIO inputs (e-stop, scanner sync pulses).
footing_library(hal_gpio MODULE hal ALLOWED core
  EXTERNAL footing_dep::gpiod
  SOURCES
    src/gpiod_lines.cpp
    src/edge_monitor.cpp
  PUBLIC_LIBS footing::hal_interfaces
  PRIVATE_LIBS footing_dep::gpiod)
