# Shared part of the cross toolchain files. Expects FOOTING_TARGET_TRIPLET, FOOTING_QEMU
# and CMAKE_SYSTEM_PROCESSOR.
#
# Debian multiarch keeps target libraries in /usr/lib/<triplet> and target headers in
# /usr/include/<triplet>, next to the host's. The find-root modes below make find_*()
# look only at the target's files: libraries and packages ONLY under the roots (the
# multiarch directory first, via CMAKE_LIBRARY_ARCHITECTURE), programs NEVER (build
# tools run on the host), and the host's own multiarch directories are ignored outright,
# so an x86 library cannot be picked up. FootingDependencies.cmake double-checks.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${FOOTING_TARGET_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${FOOTING_TARGET_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${FOOTING_TARGET_TRIPLET})

set(CMAKE_FIND_ROOT_PATH /usr/${FOOTING_TARGET_TRIPLET} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_IGNORE_PATH
  /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu /usr/include/x86_64-linux-gnu
  /usr/lib/x86_64-linux-gnu/cmake /usr/lib/i386-linux-gnu)

# pkg-config (used by FindPNG's helpers and others) must read the target's .pc files.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${FOOTING_TARGET_TRIPLET}/pkgconfig:/usr/share/pkgconfig)

# Target binaries run under qemu-user. No -L: the target's loader and C library come from
# the multiarch packages (libc6:arm64 / libc6:armhf, pulled in by the target libraries)
# at their usual paths, all of one version. Pointing -L at the cross toolchain's own
# /usr/<triplet> mixes its older loader with the multiarch libc.so.6, and with that mix
# every pthread_create hangs under qemu.
find_program(FOOTING_QEMU_PATH ${FOOTING_QEMU} REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${FOOTING_QEMU_PATH})
