# footing::foxglove: the MCAP writer's byte layout and the Foxglove JSON encoders.
# The same files read by Foxglove's own reader (@mcap/core): tests/js/mcap, ctest
# foxglove_mcap_js (skipped with a message when node or the npm packages are missing).
footing_add_test(foxglove SOURCES test_mcap_writer.cpp test_messages.cpp
  LIBS footing::foxglove footing::locomotion_if footing_dep::boost LABELS viewer)

add_executable(foxglove_write_sample write_sample_mcap.cpp)
target_link_libraries(foxglove_write_sample PRIVATE footing::foxglove footing::locomotion_if footing_warnings)
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME foxglove_mcap_js
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_mcap_js.sh $<TARGET_FILE:foxglove_write_sample>
      ${CMAKE_SOURCE_DIR}/tests/js/mcap ${CMAKE_CURRENT_BINARY_DIR}/mcap_js)
  set_tests_properties(foxglove_mcap_js PROPERTIES LABELS "unit;viewer" SKIP_RETURN_CODE 77)
endif()
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME foxglove_mcap_screenshots
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_screenshots.sh $<TARGET_FILE:foxglove_write_sample>
      ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mcap_screenshots)
  set_tests_properties(foxglove_mcap_screenshots PROPERTIES LABELS "unit;viewer" SKIP_RETURN_CODE 77)
endif()
# End to end, on the simulated HAL: footingd records, footing-export writes MCAP,
# @mcap/core reads it (about 20 s).
if(NOT CMAKE_CROSSCOMPILING AND FOOTING_WITH_SIM)
  add_test(NAME foxglove_export_e2e
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_export_e2e.sh $<TARGET_FILE:footingd> $<TARGET_FILE:footing-export>
      ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/export_e2e)
  set_tests_properties(foxglove_export_e2e PROPERTIES LABELS "viewer;daemon" SKIP_RETURN_CODE 77 TIMEOUT 400)
endif()
