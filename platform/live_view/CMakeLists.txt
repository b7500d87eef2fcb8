# platform/live_view: footingd's live view, a Foxglove WebSocket server
# (`foxglove.websocket.v1`, docs/live_view.md) on websocketpp over Boost.Asio.
#
# Two libraries, because Debian's websocketpp 0.8.2 does not compile as C++20 (its
# class templates name their constructors with template-ids, which C++20 forbids):
#   live_view_ws  the one translation unit that includes websocketpp, built as C++17 behind
#                 an internal C++17-clean interface (src/ws_endpoint.hpp);
#   live_view     the channels, their bounded queues, the protocol and the server thread
#                 (C++23, like the rest of Footing). Nothing else includes websocketpp.
footing_header_only_dep(websocketpp websocketpp/version.hpp)  # libwebsocketpp-dev
footing_header_only_dep(nlohmann_json nlohmann/json.hpp)      # nlohmann-json3-dev

footing_library(live_view_ws MODULE platform
  ALLOWED core
  EXTERNAL footing_dep::websocketpp footing_dep::boost
  SOURCES src/ws_endpoint.cpp
  PRIVATE_LIBS footing_dep::websocketpp footing_dep::boost Threads::Threads)
set_target_properties(footing_live_view_ws PROPERTIES CXX_STANDARD 17)
# websocketpp over Boost.Asio with the standard library's thread, memory and chrono.
target_compile_definitions(footing_live_view_ws PRIVATE _WEBSOCKETPP_CPP11_STL_)

footing_library(live_view MODULE platform
  ALLOWED core
  EXTERNAL footing_dep::nlohmann_json
  SOURCES src/channel_queue.cpp src/protocol.cpp src/server.cpp
  PUBLIC_LIBS footing::core
  PRIVATE_LIBS footing::live_view_ws footing_dep::nlohmann_json Threads::Threads)
