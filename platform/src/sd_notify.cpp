#include "footing/platform/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace footing::platform {

SdNotifier SdNotifier::from_environment() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  if (socket == nullptr || *socket == '\0') return SdNotifier();
  Nanoseconds watchdog_ns = 0;
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  bool for_us = true;
  if (pid != nullptr && *pid != '\0') {
    long long p = 0;
    const std::string_view s(pid);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), p);
    for_us = r.ec == std::errc{} && p == static_cast<long long>(::getpid());
  }
  if (usec != nullptr && for_us) {
    long long us = 0;
    const std::string_view s(usec);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), us);
    if (r.ec == std::errc{} && us > 0) watchdog_ns = static_cast<Nanoseconds>(us) * kNsPerUs;
  }
  return SdNotifier(socket, watchdog_ns);
}

SdNotifier::SdNotifier(std::string socket_path, Nanoseconds watchdog_timeout_ns)
    : path_(std::move(socket_path)), watchdog_timeout_ns_(watchdog_timeout_ns) {
  if (path_.empty() || path_.size() >= sizeof(sockaddr_un{}.sun_path)) {
    path_.clear();
    return;
  }
  if (path_.front() == '@') path_.front() = '\0';
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
}

SdNotifier::SdNotifier(SdNotifier&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      path_(std::move(other.path_)),
      watchdog_timeout_ns_(other.watchdog_timeout_ns_),
      last_kick_ns_(other.last_kick_ns_),
      kicked_(other.kicked_),
      sent_(other.sent_.load()),
      errors_(other.errors_.load()) {}

SdNotifier& SdNotifier::operator=(SdNotifier&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    watchdog_timeout_ns_ = other.watchdog_timeout_ns_;
    last_kick_ns_ = other.last_kick_ns_;
    kicked_ = other.kicked_;
    sent_.store(other.sent_.load());
    errors_.store(other.errors_.load());
  }
  return *this;
}

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

Status SdNotifier::notify(std::string_view state) noexcept {
  if (fd_ < 0) return ok();
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path_.data(), path_.size());
  // Abstract names are exactly path_.size() bytes long; paths get their terminating NUL.
  const std::size_t len = offsetof(sockaddr_un, sun_path) + path_.size() + (path_.front() == '\0' ? 0U : 1U);
  const ssize_t r = ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr),
                             static_cast<socklen_t>(len));
  if (r != static_cast<ssize_t>(state.size())) {
    errors_.fetch_add(1, std::memory_order_relaxed);
    return fail(Error::io_error);
  }
  sent_.fetch_add(1, std::memory_order_relaxed);
  return ok();
}

Status SdNotifier::kick_watchdog(Nanoseconds now_ns) noexcept {
  if (fd_ < 0 || watchdog_timeout_ns_ <= 0) return ok();
  if (kicked_ && now_ns - last_kick_ns_ < watchdog_timeout_ns_ / 2) return ok();
  kicked_ = true;
  last_kick_ns_ = now_ns;
  return watchdog();
}

}  // namespace footing::platform
