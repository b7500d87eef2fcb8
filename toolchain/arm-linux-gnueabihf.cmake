# Cross-compilation for 32-bit ARM (armhf: ARMv7, hard float), the class of the
# locomotion controller's application processor. See debian-multiarch-cross.cmake.
set(FOOTING_TARGET_TRIPLET arm-linux-gnueabihf)
set(FOOTING_QEMU qemu-arm)
set(CMAKE_SYSTEM_PROCESSOR arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch-cross.cmake)
