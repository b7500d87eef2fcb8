# Simulated CAN: an in-process bus that carries real CAN frames between nodes, with
# fault injection (bus-off, TX queue full). Used by the HIL bench and the daemon tests.
footing_library(hal_sim_can MODULE hal ALLOWED core
  SOURCES src/sim_can_bus.cpp
  PUBLIC_LIBS footing::hal_interfaces Threads::Threads)
