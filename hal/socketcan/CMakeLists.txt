# SocketCAN backend of hal::CanBus. can_error_state.cpp is pure (error frame -> bus state,
# kernel stamp -> monotonic) and unit-tested on the host (tests/hal_socketcan); socketcan_bus.cpp
# holds the socket calls and is tested against vcan in a VM (tests/kernel).
footing_library(hal_socketcan MODULE hal ALLOWED core
  SOURCES src/can_error_state.cpp src/socketcan_bus.cpp
  PUBLIC_LIBS footing::hal_interfaces)
