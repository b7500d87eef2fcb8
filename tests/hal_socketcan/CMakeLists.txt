# Host unit tests of the SocketCAN backend's pure parts. The socket code itself is
# tested against the kernel's vcan in a VM (tests/kernel).
footing_add_test(can SOURCES test_can_error_state.cpp LIBS footing::hal_socketcan LABELS can)
