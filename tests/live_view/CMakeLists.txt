# footing::live_view (platform/live_view): the channel queues, the protocol's messages and
# the server over real sockets (a raw-socket client in ws_test_client.cpp, so the tests
# can send bad handshakes and play a viewer that never reads). The client the viewers
# use, @foxglove/ws-protocol, is run against footingd by tests/js/ws (ctest live_view_js).
footing_add_test(live_view
  SOURCES test_channel_queue.cpp test_protocol.cpp test_server.cpp ws_test_client.cpp
  LIBS footing::live_view footing_dep::nlohmann_json footing_test_alloc_counter
  LABELS live_view)
