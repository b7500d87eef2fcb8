# Kernel tests: our V4L2 and SocketCAN drivers against the real vivid and vcan drivers,
# inside a small VM booted under qemu-system-x86_64 (docs/kernel-tests.md). One ctest,
# "kernel_vm" (label "kernel"), builds or reuses the VM image and runs the guest programs.
# Host preset only: the guest is x86-64 and runs our binaries without sanitizer runtimes.
if(CMAKE_CROSSCOMPILING OR FOOTING_SANITIZE)
  message(STATUS "tests/kernel: the VM kernel tests are skipped in this preset "
                 "(they run in the host preset only: x86-64 guest, no sanitizer runtime in it)")
  return()
endif()

# The guest programs are test executables but not host ctests: they need vcan and vivid.
function(footing_guest_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE footing_catch_main footing_warnings)
  target_precompile_headers(${name} REUSE_FROM footing_test_pch)
endfunction()
footing_guest_test(kernel_guest_can guest_can.cpp)
target_link_libraries(kernel_guest_can PRIVATE footing::hal_socketcan footing::platform)
set(guest_programs kernel_guest_can footing-candump)
if(TARGET footing_hal_v4l2)
  footing_guest_test(kernel_guest_v4l2 guest_v4l2.cpp)
  target_link_libraries(kernel_guest_v4l2 PRIVATE footing::hal_v4l2 footing::platform)
  list(APPEND guest_programs kernel_guest_v4l2 footing-grab)
endif()
add_custom_target(kernel_guest_programs DEPENDS ${guest_programs})

set(bin_args "")
foreach(p IN LISTS guest_programs)
  list(APPEND bin_args --bin $<TARGET_FILE:${p}>)
endforeach()
add_test(NAME kernel_vm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-vm-tests --out ${CMAKE_CURRENT_BINARY_DIR}/vm --timeout 400
          -- --init ${CMAKE_CURRENT_SOURCE_DIR}/guest-init ${bin_args})
set_tests_properties(kernel_vm PROPERTIES LABELS "kernel" TIMEOUT 480 RUN_SERIAL TRUE)
