# footing::live_view (platform/live_view): the channel queues, the protocol's messages and
# the server over real sockets (a raw-socket client in ws_test_client.cpp, so the tests
# can send bad handshakes and play a viewer that never reads). The client the viewers
# use, @foxglove/ws-protocol, is run against footingd by tests/js/ws (ctest live_view_js).
# The raw-socket viewer, also used by tests/daemon (the loop with a stuck viewer).
add_library(footing_test_ws_client STATIC ws_test_client.cpp)
target_include_directories(footing_test_ws_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(footing_test_ws_client PRIVATE footing_warnings)
footing_module(footing_test_ws_client test ALLOWED ${FOOTING_TEST_ALLOWED})

footing_add_test(live_view
  SOURCES test_channel_queue.cpp test_protocol.cpp test_server.cpp
  LIBS footing::live_view footing_dep::nlohmann_json footing_test_alloc_counter footing_test_ws_client
  LABELS live_view)

# footingd's live view seen by Foxglove's own client library (tests/js/ws, npm packages
# pinned by its package-lock.json and installed by scripts/setup): footingd on the
# simulated HAL, every channel subscribed, counts, schemas and stamps checked. Host
# builds with the simulator only (it runs footingd natively, with node).
if(FOOTING_WITH_SIM AND NOT CMAKE_CROSSCOMPILING)
  find_program(FOOTING_NODE node)
  if(FOOTING_NODE)
    add_test(NAME live_view_js COMMAND ${FOOTING_NODE} --test ${CMAKE_SOURCE_DIR}/tests/js/ws/)
    set_tests_properties(live_view_js PROPERTIES LABELS "live_view;daemon" TIMEOUT 330
      ENVIRONMENT "FOOTINGD=$<TARGET_FILE:footingd>;FOOTING_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  else()
    message(WARNING "node not found: the live view's client test (live_view_js) is not run; run scripts/setup")
  endif()
endif()

# footingd's live channels (platform/daemon/live_encoders.*, private to footing::daemon):
# each snapshot encoded exactly as footing-export's platform/foxglove encoder writes the
# same data, damaged snapshots refused, the rate gate.
footing_add_test(live_view_channels
  SOURCES test_live_channels.cpp
  LIBS footing::daemon footing::foxglove footing::locomotion_if footing_dep::nlohmann_json
  LABELS live_view)
target_include_directories(test_live_view_channels PRIVATE ${CMAKE_SOURCE_DIR}/platform/daemon)
