// A minimal WebSocket client over a raw socket, for the live view's tests: it sends the
// handshake the test asks for (so refusals can be provoked), reads unfragmented frames,
// sends masked text frames, and can be told never to read (a stuck viewer). Test code
// only: the server side is websocketpp's.
#pragma once

#include <cstdint>
#include <string>

namespace footing::live_view::test {

struct Frame {
  std::uint8_t opcode = 0;  // 1 text, 2 binary, 8 close
  std::string payload;
};

class TestClient {
 public:
  struct Options {
    std::string target = "/";                           // request target, e.g. "/?token=x"
    std::string subprotocol = "foxglove.websocket.v1";  // empty: none asked for
    std::string extra_headers;                          // "Name: value\r\n" lines
    int receive_buffer_bytes = 0;                       // > 0: SO_RCVBUF before connecting
  };

  TestClient() = default;
  ~TestClient();
  TestClient(const TestClient&) = delete;
  TestClient& operator=(const TestClient&) = delete;

  // Connects to 127.0.0.1:port and sends the handshake; returns the HTTP status of the
  // answer (101 when upgraded), -1 when the connection failed.
  int connect(std::uint16_t port, const Options& options);
  [[nodiscard]] const std::string& response_headers() const noexcept { return headers_; }
  // Reads one frame (blocking, at most 10 s). false on timeout, close or error.
  bool read(Frame& out);
  bool send_text(const std::string& text);

 private:
  bool fill(std::size_t n);  // until buf_ holds n bytes
  int fd_ = -1;
  std::string buf_;
  std::string headers_;
};

}  // namespace footing::live_view::test
