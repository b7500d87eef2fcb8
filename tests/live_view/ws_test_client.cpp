#include "ws_test_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstring>

namespace footing::live_view::test {

TestClient::~TestClient() {
  if (fd_ >= 0) ::close(fd_);
}

int TestClient::connect(std::uint16_t port, const Options& options) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return -1;
  if (options.receive_buffer_bytes > 0) {
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int));
  }
  timeval tv{10, 0};  // a safety net against a hung test, not synchronisation
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return -1;
  std::string req = "GET " + options.target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                    "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
  if (!options.subprotocol.empty()) req += "Sec-WebSocket-Protocol: " + options.subprotocol + "\r\n";
  req += options.extra_headers + "\r\n";
  if (::send(fd_, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) return -1;
  std::size_t end = std::string::npos;
  while ((end = buf_.find("\r\n\r\n")) == std::string::npos) {
    if (!fill(buf_.size() + 1)) return -1;
  }
  headers_ = buf_.substr(0, end + 4);
  buf_.erase(0, end + 4);
  // "HTTP/1.1 101 Switching Protocols"
  const auto sp = headers_.find(' ');
  return sp == std::string::npos ? -1 : std::atoi(headers_.c_str() + sp + 1);
}

bool TestClient::fill(std::size_t n) {
  char tmp[65536];
  while (buf_.size() < n) {
    const ssize_t r = ::recv(fd_, tmp, sizeof tmp, 0);
    if (r <= 0) return false;
    buf_.append(tmp, static_cast<std::size_t>(r));
  }
  return true;
}

bool TestClient::read(Frame& out) {
  if (!fill(2)) return false;
  const auto b0 = static_cast<std::uint8_t>(buf_[0]);
  const auto b1 = static_cast<std::uint8_t>(buf_[1]);
  std::size_t header = 2;
  std::uint64_t len = b1 & 0x7FU;
  if (len == 126) {
    header = 4;
  } else if (len == 127) {
    header = 10;
  }
  if (!fill(header)) return false;
  if (header > 2) {
    len = 0;
    for (std::size_t i = 2; i < header; ++i) len = (len << 8) | static_cast<std::uint8_t>(buf_[i]);
  }
  if (!fill(header + len)) return false;  // server frames are never masked
  out.opcode = b0 & 0x0FU;
  out.payload = buf_.substr(header, len);
  buf_.erase(0, header + len);
  return true;
}

bool TestClient::send_text(const std::string& text) {
  std::string f;
  f.push_back(static_cast<char>(0x81));  // FIN, text
  if (text.size() < 126) {
    f.push_back(static_cast<char>(0x80U | text.size()));
  } else {
    f.push_back(static_cast<char>(0x80U | 126U));
    f.push_back(static_cast<char>((text.size() >> 8) & 0xFFU));
    f.push_back(static_cast<char>(text.size() & 0xFFU));
  }
  const unsigned char mask[4] = {0x12, 0x34, 0x56, 0x78};  // clients must mask
  f.append(reinterpret_cast<const char*>(mask), 4);
  for (std::size_t i = 0; i < text.size(); ++i)
    f.push_back(static_cast<char>(text[i] ^ static_cast<char>(mask[i % 4])));
  return ::send(fd_, f.data(), f.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(f.size());
}

}  // namespace footing::live_view::test
