footing_add_test(hokuyo_parser SOURCES test_scip_parser.cpp LIBS footing::hal_hokuyo)
footing_add_test(hokuyo_sim SOURCES test_hokuyo_sim.cpp
  LIBS footing::hal_hokuyo footing::hal_sim footing::platform)
footing_add_test(hokuyo_replay SOURCES test_hokuyo_replay.cpp
  LIBS footing::hal_hokuyo footing::platform Threads::Threads)
footing_add_test(hokuyo_time SOURCES test_time_sync.cpp LIBS footing::hal_hokuyo)

# footing-scan against footing-sim-hokuyo, by hand-like use of both tools.
if(TARGET footing-scan AND TARGET footing-sim-hokuyo)
  add_test(NAME hokuyo_footing_scan
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/footing_scan_vs_sim.sh
      $<TARGET_FILE:footing-sim-hokuyo> $<TARGET_FILE:footing-scan> ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(hokuyo_footing_scan PROPERTIES LABELS "unit;tools" TIMEOUT 120)
endif()
