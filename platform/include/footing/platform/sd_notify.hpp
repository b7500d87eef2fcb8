// systemd's readiness and watchdog protocol (sd_notify(3)) without libsystemd: one
// datagram per state change to the AF_UNIX socket named by $NOTIFY_SOCKET ("/path" or
// "@abstract"). Outside systemd (no $NOTIFY_SOCKET) every call is a successful no-op.
//
//   SdNotifier n = SdNotifier::from_environment();   // start-up
//   n.ready();                                      // after configuration and devices
//   loop { ...; n.kick_watchdog(clock.now_ns()); }   // sends WATCHDOG=1 every interval/2
//   n.stopping();
//
// Real-time contract: notify() and kick_watchdog() allocate nothing, never block (the
// socket is non-blocking) and report failures as Error::io_error, counted in errors().
// Thread-safe (one sendto per call; counters are atomics).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::platform {

class SdNotifier {
 public:
  // $NOTIFY_SOCKET, and the watchdog from $WATCHDOG_USEC when $WATCHDOG_PID is unset or
  // names this process.
  static SdNotifier from_environment();

  SdNotifier() = default;  // disabled
  // socket_path: "/run/..." or "@name" (abstract namespace); empty: disabled.
  explicit SdNotifier(std::string socket_path, Nanoseconds watchdog_timeout_ns = 0);
  SdNotifier(SdNotifier&& other) noexcept;
  SdNotifier& operator=(SdNotifier&& other) noexcept;
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;
  ~SdNotifier();

  [[nodiscard]] bool enabled() const noexcept { return fd_ >= 0; }
  // Sends `state` verbatim ("READY=1", "STATUS=...\nREADY=1"). ok() when disabled.
  Status notify(std::string_view state) noexcept;
  Status ready() noexcept { return notify("READY=1"); }
  Status stopping() noexcept { return notify("STOPPING=1"); }
  Status watchdog() noexcept { return notify("WATCHDOG=1"); }

  // The watchdog timeout systemd enforces (WatchdogSec), 0 when there is none.
  [[nodiscard]] Nanoseconds watchdog_timeout_ns() const noexcept { return watchdog_timeout_ns_; }
  // Sends WATCHDOG=1 when half the timeout has passed since the last one (no-op without
  // a watchdog). Call at least that often from the loop whose health it vouches for.
  Status kick_watchdog(Nanoseconds now_ns) noexcept;

  [[nodiscard]] std::uint64_t sent() const noexcept { return sent_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t errors() const noexcept { return errors_.load(std::memory_order_relaxed); }

 private:
  int fd_ = -1;
  std::string path_;  // '@' already replaced by '\0' for abstract sockets
  Nanoseconds watchdog_timeout_ns_ = 0;
  Nanoseconds last_kick_ns_ = 0;
  bool kicked_ = false;
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> errors_{0};
};

}  // namespace footing::platform
