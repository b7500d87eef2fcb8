# locomotion_if/: the CAN contract with the gait selector. Freestanding C++17 (no heap,
# no exceptions, no RTTI, no OS headers) so the receiving microcontroller links the same
# code. footing.dbc is the source of truth for every message and signal.
file(GLOB loco_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
footing_library(locomotion_if MODULE locomotion_if SOURCES ${loco_sources})
set_target_properties(footing_locomotion_if PROPERTIES CXX_STANDARD 17)
target_compile_options(footing_locomotion_if PRIVATE -ffreestanding -fno-exceptions -fno-rtti)

# Link check: the library's objects linked with no C or C++ runtime at all. Any use of
# the heap, exceptions, RTTI or libc beyond mem* (which every MCU runtime provides)
# leaves an undefined symbol and fails the build.
# Sanitizer flags would pull in their runtimes, so the check is left out of those builds.
if(NOT FOOTING_SANITIZE)
add_executable(locomotion_if_freestanding_check freestanding_check/entry.cpp)
set_target_properties(locomotion_if_freestanding_check PROPERTIES CXX_STANDARD 17)
target_compile_options(locomotion_if_freestanding_check PRIVATE -ffreestanding -fno-exceptions -fno-rtti -fno-stack-protector)
target_link_options(locomotion_if_freestanding_check PRIVATE -nostdlib -nostartfiles -static -Wl,--gc-sections)
target_link_libraries(locomotion_if_freestanding_check PRIVATE footing_locomotion_if)
endif()

# Host tools (footing-gaitsel). They link footing::platform and footing::hal, which are
# defined after this folder; target names resolve at generate time, so that is fine.
if(FOOTING_BUILD_HOSTED)
  add_subdirectory(tools)
endif()
