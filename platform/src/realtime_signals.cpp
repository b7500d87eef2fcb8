#include "footing/platform/realtime_signals.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <ctime>

namespace footing::platform {

Result<std::unique_ptr<StopSignals>> StopSignals::install() {
  std::unique_ptr<StopSignals> s(new StopSignals());
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  if (::pthread_sigmask(SIG_BLOCK, &mask, &s->previous_) != 0) return fail(Error::io_error);
  s->signal_fd_ = ::signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK);
  s->event_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (s->signal_fd_ < 0 || s->event_fd_ < 0) return fail(Error::io_error);  // destructor cleans up
  return s;
}

StopSignals::~StopSignals() {
  if (signal_fd_ >= 0) ::close(signal_fd_);
  if (event_fd_ >= 0) ::close(event_fd_);
  // Once a stop signal has come, the process is stopping: keep SIGINT and SIGTERM blocked.
  // The same signal often comes twice (timeout(1) signals the command and then its process
  // group; systemd and a terminal's ^C do the same), and a second copy delivered after
  // the mask is restored would kill the process mid-shutdown, before its summary (seen:
  // scripts/demo's footingd exited 130 under load).
  if (signal_.load(std::memory_order_relaxed) == 0) ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

void StopSignals::request_stop() noexcept {
  stop_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  (void)!::write(event_fd_, &one, sizeof one);
}

Result<bool> StopSignals::wait(Nanoseconds timeout_ns, int wake_fd) noexcept {
  if (stop_requested()) return true;
  pollfd fds[3] = {{signal_fd_, POLLIN, 0}, {event_fd_, POLLIN, 0}, {wake_fd, POLLIN, 0}};
  if (timeout_ns < 0) timeout_ns = 0;
  const timespec ts{static_cast<time_t>(timeout_ns / kNsPerS), static_cast<long>(timeout_ns % kNsPerS)};
  const int r = ::ppoll(fds, wake_fd >= 0 ? 3 : 2, &ts, nullptr);
  if (r < 0) {
    if (errno == EINTR) return stop_requested();
    return fail(Error::io_error);
  }
  if (r == 0) return false;
  if ((fds[0].revents & POLLIN) != 0) {
    signalfd_siginfo info{};
    if (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      signal_.store(static_cast<int>(info.ssi_signo), std::memory_order_relaxed);
      stop_.store(true, std::memory_order_release);
    }
  }
  if ((fds[1].revents & POLLIN) != 0) {
    std::uint64_t n = 0;
    (void)!::read(event_fd_, &n, sizeof n);
  }
  if (wake_fd >= 0 && (fds[2].revents & POLLIN) != 0) {
    std::uint64_t n = 0;
    (void)!::read(wake_fd, &n, sizeof n);
  }
  return stop_requested();
}

Result<std::unique_ptr<WakeEvent>> WakeEvent::create() {
  const int fd = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (fd < 0) return fail(Error::io_error);
  return std::unique_ptr<WakeEvent>(new WakeEvent(fd));
}

WakeEvent::~WakeEvent() { ::close(fd_); }

void WakeEvent::signal() noexcept {
  const std::uint64_t one = 1;
  (void)!::write(fd_, &one, sizeof one);
}

}  // namespace footing::platform
