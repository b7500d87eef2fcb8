#include "footing/hal/sim/sim_scip_server.hpp"

#include <pthread.h>
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <vector>

namespace footing::hal::sim {
namespace {

std::int64_t mono_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace

std::int64_t SimScipServer::elapsed_ms() const { return (mono_ns() - start_ns_) / 1'000'000; }

Status SimScipServer::open_pty() {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_fd_ < 0 || ::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0) return fail(Error::io_error);
  const char* slave = ::ptsname(master_fd_);
  if (slave == nullptr) return fail(Error::io_error);
  slave_keep_fd_ = ::open(slave, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_keep_fd_ < 0) return fail(Error::io_error);
  // Raw line discipline: no echo (the sensor would hear its own replies), no CR/LF games.
  termios tio{};
  ::tcgetattr(slave_keep_fd_, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave_keep_fd_, TCSANOW, &tio);
  ::fcntl(master_fd_, F_SETFL, O_NONBLOCK);
  ::unlink(link_path_.c_str());
  if (::symlink(slave, link_path_.c_str()) != 0) return fail(Error::io_error);
  return ok();
}

void SimScipServer::close_pty() {
  ::unlink(link_path_.c_str());
  if (slave_keep_fd_ >= 0) ::close(slave_keep_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  slave_keep_fd_ = master_fd_ = -1;
}

Result<std::unique_ptr<SimScipServer>> SimScipServer::serve_pty(SimScipSensor& sensor, std::string link_path) {
  std::unique_ptr<SimScipServer> s(new SimScipServer(sensor));
  s->link_path_ = std::move(link_path);
  if (auto r = s->open_pty(); !r) {
    s->close_pty();
    return std::unexpected(r.error());
  }
  s->start_ns_ = mono_ns();
  s->thread_ = std::thread([p = s.get()] {
    ::pthread_setname_np(::pthread_self(), "sim-hokuyo");  // benchmarks tell its CPU apart
    p->run_pty();
  });
  return s;
}

Result<std::unique_ptr<SimScipServer>> SimScipServer::serve_tcp(SimScipSensor& sensor, std::uint16_t port) {
  std::unique_ptr<SimScipServer> s(new SimScipServer(sensor));
  s->listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s->listen_fd_ < 0) return fail(Error::io_error);
  const int one = 1;
  ::setsockopt(s->listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(s->listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(s->listen_fd_, 1) != 0) {
    ::close(s->listen_fd_);
    s->listen_fd_ = -1;
    return fail(Error::io_error);
  }
  socklen_t len = sizeof a;
  ::getsockname(s->listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  s->port_ = ntohs(a.sin_port);
  s->start_ns_ = mono_ns();
  s->thread_ = std::thread([p = s.get()] {
    ::pthread_setname_np(::pthread_self(), "sim-hokuyo");
    p->run_tcp();
  });
  return s;
}

SimScipServer::~SimScipServer() { stop(); }

void SimScipServer::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  close_pty();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

bool SimScipServer::pump(int fd) {
  std::vector<std::uint8_t> out;
  std::size_t out_pos = 0;
  std::array<std::uint8_t, 512> in{};
  while (!stop_) {
    pollfd p{fd, static_cast<short>(POLLIN | (out_pos < out.size() ? POLLOUT : 0)), 0};
    ::poll(&p, 1, 2);
    if ((p.revents & POLLIN) != 0) {
      const ssize_t n = ::read(fd, in.data(), in.size());
      if (n == 0) return true;  // peer closed
      if (n > 0) {
        std::lock_guard lock(mutex_);
        sensor_.receive(std::span(in.data(), static_cast<std::size_t>(n)));
      } else if (errno != EAGAIN && errno != EINTR) {
        return true;
      }
    } else if ((p.revents & (POLLHUP | POLLERR)) != 0) {
      return true;
    }
    bool drop = false;
    {
      std::lock_guard lock(mutex_);
      sensor_.advance_to_ms(elapsed_ms());
      if (out_pos == out.size()) {
        out.clear();
        out_pos = 0;
      }
      sensor_.take_output(out);
      // Nobody reading (a pty with no client): a real sensor drops what it cannot send.
      if (out.size() - out_pos > 256 * 1024) out_pos = out.size();
      drop = sensor_.take_disconnect();
    }
    while (out_pos < out.size()) {
      const ssize_t n = ::write(fd, out.data() + out_pos, out.size() - out_pos);
      if (n <= 0) break;
      out_pos += static_cast<std::size_t>(n);
    }
    if (drop) {
      // Let the half scan reach the reader before the link goes.
      for (int i = 0; i < 50 && out_pos < out.size(); ++i) {
        pollfd w{fd, POLLOUT, 0};
        ::poll(&w, 1, 2);
        const ssize_t n = ::write(fd, out.data() + out_pos, out.size() - out_pos);
        if (n > 0) out_pos += static_cast<std::size_t>(n);
      }
      // A pty hangup flushes what the reader has not read yet; wait (bounded) until the
      // driver has the half scan, so the test sees a scan cut short, not just a lost one.
      // The pty moves written bytes to the reader's queue asynchronously, so an empty queue
      // right after the write proves nothing: wait until it was seen full and then empty
      // (bounded at 200 ms; a physical unplug is just as unsynchronised).
      bool seen = false;
      for (int i = 0; i < 100 && slave_keep_fd_ >= 0; ++i) {
        int queued = 0;
        if (::ioctl(slave_keep_fd_, FIONREAD, &queued) != 0) break;
        if (queued > 0) seen = true;
        if (queued == 0 && (seen || i >= 25)) break;
        pollfd none{};
        ::poll(&none, 0, 2);
      }
      return false;
    }
  }
  return true;
}

void SimScipServer::run_pty() {
  while (!stop_) {
    const bool wants_disconnect = !pump(master_fd_);
    if (stop_) break;
    {
      std::lock_guard lock(mutex_);
      sensor_.on_disconnect();
    }
    if (wants_disconnect) {
      // Unplug: the device node vanishes, then a new one appears under the same name.
      ++disconnects_;
      close_pty();
      pollfd none{};
      ::poll(&none, 0, 20);
      if (!open_pty()) return;
    }
  }
}

void SimScipServer::run_tcp() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 5) <= 0) {
      std::lock_guard lock(mutex_);
      sensor_.advance_to_ms(elapsed_ms());
      continue;
    }
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) continue;
    const bool wants_disconnect = !pump(fd);
    ::close(fd);
    if (wants_disconnect) ++disconnects_;
    std::lock_guard lock(mutex_);
    sensor_.on_disconnect();
  }
}

}  // namespace footing::hal::sim
