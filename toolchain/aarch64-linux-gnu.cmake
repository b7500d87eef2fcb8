# Cross-compilation for the robot's 64-bit ARM computer, with Debian's cross compiler
# (g++-aarch64-linux-gnu) and multiarch target libraries (apt-get install NAME:arm64).
# Tests run under qemu-user through CMAKE_CROSSCOMPILING_EMULATOR, so ctest just works.
set(FOOTING_TARGET_TRIPLET aarch64-linux-gnu)
set(FOOTING_QEMU qemu-aarch64)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch-cross.cmake)
