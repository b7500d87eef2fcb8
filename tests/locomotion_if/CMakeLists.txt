# A C99 user of footing_loco.h (keeps the C header valid C; C-only warning flags).
add_library(loco_c_api_user STATIC c_api_user.c)
set_target_properties(loco_c_api_user PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(loco_c_api_user PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion
  $<$<BOOL:${FOOTING_WERROR}>:-Werror>)
target_link_libraries(loco_c_api_user PUBLIC footing::locomotion_if)
footing_module(loco_c_api_user test ALLOWED ${FOOTING_TEST_ALLOWED})

footing_add_test(locomotion_if
  SOURCES test_crc8.cpp test_codec.cpp test_receiver.cpp test_gait_selector.cpp test_c_api.cpp test_shape_codec.cpp
          test_shape_selector.cpp
  LIBS footing::locomotion_if loco_c_api_user)

# DBC cross-check against Debian's canmatrix (a real DBC tool): host only, it runs the
# C++ peer natively and needs /usr/bin/python3 with python3-canmatrix.
add_executable(loco_dbc_peer dbc_peer.cpp)
target_link_libraries(loco_dbc_peer PRIVATE footing::locomotion_if footing_warnings)
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME locomotion_if_dbc_canmatrix
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_crosscheck.py
            ${CMAKE_SOURCE_DIR}/locomotion_if/footing.dbc $<TARGET_FILE:loco_dbc_peer>)
  set_tests_properties(locomotion_if_dbc_canmatrix PROPERTIES LABELS "peer")
endif()

# footing-gaitsel on a scripted candump log (hosted, host only: runs both programs).
if(NOT CMAKE_CROSSCOMPILING AND FOOTING_BUILD_HOSTED)
  add_test(NAME locomotion_if_gaitsel_log
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/gaitsel_log_test.py
            $<TARGET_FILE:loco_dbc_peer> $<TARGET_FILE:footing-gaitsel> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(locomotion_if_gaitsel_log PROPERTIES LABELS "tool")
endif()

# Issue 18: a candump stamp too large for 64-bit nanoseconds (UB before), one too long
# to parse (read as 0 before) and negative microseconds: each an error with the line.
if(TARGET footing-gaitsel)
  foreach(case "big;(1.000000) vcan0 120#00\\n(9223372037.000000) vcan0 120#00\\n;:2: not a candump log line (out_of_range)"
               "long;(99999999999999999999999.000000) vcan0 120#00\\n;:1: not a candump log line (out_of_range)"
               "negative;(1.-00001) vcan0 120#00\\n;:1: not a candump log line (parse_error)")
    list(GET case 0 name)
    list(GET case 1 body)
    list(GET case 2 expect)
    add_test(NAME locomotion_if_gaitsel_stamp_${name}
      COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:footing-gaitsel> "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
              -DINPUT_FILE=${CMAKE_CURRENT_BINARY_DIR}/stamp-${name}.log "-DINPUT_TEXT=${body}"
              "-DARGS=--log;@FILE@" "-DEXPECT=@FILE@${expect}"
              -P ${CMAKE_SOURCE_DIR}/tests/support/expect_tool_error.cmake)
    set_tests_properties(locomotion_if_gaitsel_stamp_${name} PROPERTIES LABELS "unit;input")
  endforeach()
endif()
