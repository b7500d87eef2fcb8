// poll()-based transports. Every wait has a timeout; EOF, POLLHUP and POLLERR all mean
// "the sensor is gone" (unplugged USB, closed socket) and become Error::not_connected
// so the driver reconnects.
#include "footing/hal/hokuyo/transport.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace footing::hal::hokuyo {
namespace {

int poll_ms(Nanoseconds timeout_ns) {
  if (timeout_ns <= 0) return 0;
  // Round up so a short positive timeout still waits.
  const Nanoseconds ms = (timeout_ns + kNsPerMs - 1) / kNsPerMs;
  return static_cast<int>(std::min<Nanoseconds>(ms, 60'000));
}

}  // namespace

FdTransport::~FdTransport() { FdTransport::close(); }

void FdTransport::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Result<std::size_t> FdTransport::read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) {
  if (fd_ < 0) return fail(Error::not_connected);
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, poll_ms(timeout_ns));
  if (r < 0) return errno == EINTR ? Result<std::size_t>(0) : fail(Error::io_error);
  if (r == 0) return 0;
  if ((p.revents & POLLIN) != 0) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) return fail(Error::not_connected);  // EOF
    if (errno == EAGAIN || errno == EINTR) return 0;
    return fail(Error::not_connected);  // EIO on an unplugged tty
  }
  if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) return fail(Error::not_connected);
  return 0;
}

Status FdTransport::write(std::span<const std::uint8_t> bytes, Nanoseconds timeout_ns) {
  if (fd_ < 0) return fail(Error::not_connected);
  std::size_t done = 0;
  int waits = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return fail(Error::not_connected);
    // Commands are a few bytes; one bounded wait for room is enough.
    if (++waits > 2) return fail(Error::timeout);
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, poll_ms(timeout_ns));
    if (r == 0) return fail(Error::timeout);
    if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) return fail(Error::not_connected);
  }
  return ok();
}

Status SerialTransport::open(Nanoseconds /*timeout_ns*/) {
  close();
  // O_NONBLOCK: open() of a tty must not wait for carrier; all reads are polled anyway.
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail(errno == ENOENT || errno == ENXIO || errno == ENODEV ? Error::not_connected : Error::io_error);
  termios tio{};
  if (::tcgetattr(fd_, &tio) == 0) {
    ::cfmakeraw(&tio);  // no echo, no line editing, no CR/LF translation: SCIP is byte-exact
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    ::cfsetispeed(&tio, B115200);
    ::cfsetospeed(&tio, B115200);
    if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
      close();
      return fail(Error::io_error);
    }
    ::tcflush(fd_, TCIOFLUSH);
  }
  // Not a tty (a FIFO in a test, say): raw bytes anyway, nothing to configure.
  return ok();
}

Status TcpTransport::open(Nanoseconds timeout_ns) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(port_);
  if (::getaddrinfo(host_.c_str(), port.c_str(), &hints, &res) != 0 || res == nullptr) {
    return fail(Error::invalid_argument);
  }
  Error err = Error::not_connected;
  for (addrinfo* ai = res; ai != nullptr; ai = ai->ai_next) {
    const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) continue;
    int r = ::connect(fd, ai->ai_addr, ai->ai_addrlen);
    if (r < 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      r = ::poll(&p, 1, poll_ms(timeout_ns));
      if (r == 0) {
        err = Error::timeout;
        r = -1;
      } else if (r > 0) {
        int so = 0;
        socklen_t len = sizeof so;
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so, &len);
        r = so == 0 ? 0 : -1;
      }
    }
    if (r == 0) {
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  return fd_ >= 0 ? ok() : fail(err);
}

}  // namespace footing::hal::hokuyo
