// Clean shutdown on SIGINT and SIGTERM through a signalfd: no asynchronous handler runs,
// the loop's timed wait *is* the wait for a stop request.
//
//   auto stop = StopSignals::install();   // main thread, before any other thread starts,
//                                         // so every thread inherits the blocked mask
//   while (!stop->wait(period_ns).value_or(true)) { run one cycle; }
//
// install() blocks SIGINT and SIGTERM in the calling thread; the destructor restores the
// previous mask of the thread it runs on, unless a stop signal came (then they stay
// blocked: a second copy of the signal must not kill the process while it stops). request_stop() (any thread) wakes a waiter too.
// Real-time contract: wait() and stop_requested() allocate nothing; wait() blocks at most
// timeout_ns. Thread-safe: any number of threads may call stop_requested/request_stop;
// wait() from one thread at a time.
#pragma once

#include <signal.h>

#include <atomic>
#include <memory>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::platform {

class StopSignals {
 public:
  static Result<std::unique_ptr<StopSignals>> install();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Waits at most timeout_ns (0: poll), or until `wake_fd` (an eventfd, see WakeEvent;
  // -1: none) is signalled, which it also resets. true: stop requested (now or before).
  // Error::io_error if the wait itself failed.
  Result<bool> wait(Nanoseconds timeout_ns, int wake_fd = -1) noexcept;
  [[nodiscard]] bool stop_requested() const noexcept { return stop_.load(std::memory_order_acquire); }
  // The signal that asked to stop (SIGINT or SIGTERM), 0 for request_stop() or none.
  [[nodiscard]] int stop_signal() const noexcept { return signal_.load(std::memory_order_relaxed); }
  void request_stop() noexcept;

 private:
  StopSignals() = default;
  int signal_fd_ = -1;
  int event_fd_ = -1;
  sigset_t previous_{};
  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
};

// "New data is queued": producer threads signal() after publishing, the loop waits on
// fd() together with the stop signals, so it runs as soon as a scan arrives instead of
// at its next period. signal() never blocks or allocates (eventfd, non-blocking).
class WakeEvent {
 public:
  static Result<std::unique_ptr<WakeEvent>> create();
  ~WakeEvent();
  WakeEvent(const WakeEvent&) = delete;
  WakeEvent& operator=(const WakeEvent&) = delete;
  void signal() noexcept;
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  explicit WakeEvent(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace footing::platform
