// The WebSocket transport under the live view: websocketpp's server over Boost.Asio,
// behind an interface that is plain C++17 (no websocketpp types), because websocketpp
// 0.8.2 compiles only as C++17 and the rest of Footing is C++23 (see CMakeLists.txt).
// Private to platform/live_view.
//
// Threads: listen() on the caller's thread (start-up); run() is the server's thread (the
// io loop: accepts, handshakes, reads, writes, and calls every handler and on_tick);
// stop() from any thread. send_*() and buffered_bytes() only from the server's thread,
// i.e. from inside a handler. Allocates (websocketpp buffers every message it sends).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace footing::live_view::detail {

using ConnectionId = std::uint64_t;  // 1, 2, ... in order of opening; never reused

struct EndpointOptions {
  std::string bind_address = "127.0.0.1";  // numeric IPv4 or IPv6 address
  std::uint16_t port = 8765;               // 0: any free port (port() says which)
  std::string token;                       // non-empty: a client must present it
  std::string subprotocol;                 // a client must ask for it; it is selected
  unsigned tick_ms = 10;                   // on_tick period
  int send_buffer_bytes = 0;               // > 0: each connection's SO_SNDBUF
};

// Why a handshake was refused (the HTTP status the client gets).
enum class Refusal : std::uint8_t { no_subprotocol /* 400 */, bad_token /* 401 */ };

struct EndpointHandlers {
  std::function<void(ConnectionId, const std::string& remote)> on_open;
  std::function<void(ConnectionId)> on_close;
  std::function<void(ConnectionId, const std::string& text)> on_text;
  std::function<void(ConnectionId)> on_binary;  // the protocol's client binary ops are not served
  std::function<void(Refusal)> on_refused;
  std::function<void()> on_tick;
};

class WsEndpoint {
 public:
  WsEndpoint();
  ~WsEndpoint();
  WsEndpoint(const WsEndpoint&) = delete;
  WsEndpoint& operator=(const WsEndpoint&) = delete;

  // Binds and listens. false with `error` set (e.g. "127.0.0.1:8765: Address already in use").
  bool listen(const EndpointOptions& options, EndpointHandlers handlers, std::string& error);
  [[nodiscard]] std::uint16_t port() const noexcept;
  // The io loop; returns after stop().
  void run();
  // Ends run() soon; open connections are dropped. Any thread; idempotent.
  void stop() noexcept;

  // Server thread only. false: the connection is gone or refused the message.
  bool send_text(ConnectionId id, const std::string& text);
  bool send_binary(ConnectionId id, const void* data, std::size_t size);
  // Bytes websocketpp holds for the connection, not yet handed to the socket; 0 if gone.
  [[nodiscard]] std::size_t buffered_bytes(ConnectionId id) const;
  void close(ConnectionId id, const std::string& reason);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace footing::live_view::detail
