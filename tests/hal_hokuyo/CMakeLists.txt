footing_add_test(hokuyo_parser SOURCES test_scip_parser.cpp LIBS footing::hal_hokuyo)
footing_add_test(hokuyo_sim SOURCES test_hokuyo_sim.cpp
  LIBS footing::hal_hokuyo footing::hal_sim footing::platform)
footing_add_test(hokuyo_replay SOURCES test_hokuyo_replay.cpp
  LIBS footing::hal_hokuyo footing::platform Threads::Threads)
footing_add_test(hokuyo_time SOURCES test_time_sync.cpp LIBS footing::hal_hokuyo)

# These three start threads (the simulated sensor's server, the capture writer). Under
# qemu-aarch64 with `-L /usr/aarch64-linux-gnu`, the loader of libc6-arm64-cross
# (2.36-8cross1) ends up with libc.so.6 of libc6:arm64 (2.36-9+deb12u15) and every
# pthread_create hangs; QEMU_SET_ENV=LD_LIBRARY_PATH=/usr/aarch64-linux-gnu/lib makes them
# match (docs/hokuyo.md). Until the toolchain does that, a short timeout instead of 600 s.
if(CMAKE_CROSSCOMPILING)
  set_tests_properties(hokuyo_sim hokuyo_replay PROPERTIES TIMEOUT 60 LABELS "unit;threads")
endif()

# footing-scan against footing-sim-hokuyo, by hand-like use of both tools.
if(TARGET footing-scan AND TARGET footing-sim-hokuyo)
  add_test(NAME hokuyo_footing_scan
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/footing_scan_vs_sim.sh
      $<TARGET_FILE:footing-sim-hokuyo> $<TARGET_FILE:footing-scan> ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(hokuyo_footing_scan PROPERTIES LABELS "unit;tools;threads" TIMEOUT 120)
  if(CMAKE_CROSSCOMPILING)
    set_tests_properties(hokuyo_footing_scan PROPERTIES TIMEOUT 60)
  endif()
endif()

# libFuzzer target for the SCIP parser. The project compiler is g++, so this invokes
# clang++ directly on the parser sources (they use the standard library and
# perception/core's header-only laser_scan.hpp for the UTM-30LX step count); host
# builds only. ctest -L fuzz runs it 5 s; run it longer by hand (docs/hokuyo.md).
find_program(FOOTING_CLANGXX NAMES clang++ clang++-14)
if(FOOTING_CLANGXX AND NOT CMAKE_CROSSCOMPILING)
  set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_scip_parser_clang)
  set(fuzz_src
    ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_scip_parser.cpp
    ${CMAKE_SOURCE_DIR}/hal/hokuyo/src/scip_parser.cpp
    ${CMAKE_SOURCE_DIR}/hal/hokuyo/src/scip_codec.cpp)
  add_custom_command(OUTPUT ${fuzz_bin}
    COMMAND ${FOOTING_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
      -fno-sanitize-recover=all -Wall -Wextra -Werror
      -I${CMAKE_SOURCE_DIR}/hal/hokuyo/include -I${CMAKE_SOURCE_DIR}/perception/core/include
      ${fuzz_src} -o ${fuzz_bin}
    DEPENDS ${fuzz_src}
      ${CMAKE_SOURCE_DIR}/hal/hokuyo/include/footing/hal/hokuyo/scip_parser.hpp
      ${CMAKE_SOURCE_DIR}/hal/hokuyo/include/footing/hal/hokuyo/scip_codec.hpp
      ${CMAKE_SOURCE_DIR}/perception/core/include/footing/core/laser_scan.hpp
    COMMENT "clang++ libFuzzer: fuzz_scip_parser"
    VERBATIM)
  add_custom_target(fuzz_scip_parser ALL DEPENDS ${fuzz_bin})
  add_executable(hokuyo_capture_to_stream fuzz/capture_to_stream.cpp)
  target_link_libraries(hokuyo_capture_to_stream PRIVATE footing_warnings)
  target_compile_definitions(hokuyo_capture_to_stream PRIVATE FOOTING_TEST_DATA_DIR="${FOOTING_TEST_DATA_DIR}")
  add_test(NAME hokuyo_fuzz_parser
    COMMAND ${CMAKE_COMMAND} -DFUZZER=${fuzz_bin} -DCONVERT=$<TARGET_FILE:hokuyo_capture_to_stream> -DCAPTURES=${FOOTING_TEST_DATA_DIR}/hokuyo
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_work -DSECONDS=5 -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(hokuyo_fuzz_parser PROPERTIES LABELS "fuzz" TIMEOUT 120)
endif()
