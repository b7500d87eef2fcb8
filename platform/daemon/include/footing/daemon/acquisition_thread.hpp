// One device's read loop on a thread of its own (laser, camera): it calls `step` with a
// bounded timeout until stopped. `step` fills its queue's producer slot and publishes;
// it returns true when it published, false for "nothing yet", an error while the
// device is away (the backends reconnect by themselves). After each publication the
// loop is woken. A step that returns at once with nothing (a device that never waits,
// or one that is reconnecting) is followed by a short idle, so the thread never spins.
//
// The thread applies its real-time settings first; a refusal is counted
// (realtime_refused) and the thread runs with normal scheduling. Counters are atomics
// the loop reads. The step function is called only from the thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/realtime_signals.hpp"

namespace footing::daemon {

struct AcquisitionCounters {
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> errors{0};  // steps that returned an error
  std::atomic<std::uint64_t> idles{0};
  std::atomic<bool> realtime_refused{false};
};

class AcquisitionThread {
 public:
  using Step = std::function<Result<bool>(Nanoseconds timeout_ns)>;
  static constexpr Nanoseconds kStepTimeoutNs = 100 * kNsPerMs;
  static constexpr Nanoseconds kIdleNs = 5 * kNsPerMs;

  AcquisitionThread() = default;
  ~AcquisitionThread() { stop(); }
  AcquisitionThread(const AcquisitionThread&) = delete;
  AcquisitionThread& operator=(const AcquisitionThread&) = delete;

  // `realtime`: applied when `realtime_enabled`. `wake` is signalled after each publication.
  // `name`: the thread's name (at most 15 characters; top -H, /proc/PID/task/*/comm).
  void start(const char* name, Step step, platform::WakeEvent& wake, platform::ThreadRealtime realtime,
             bool realtime_enabled);
  // Asks the thread to stop and joins it (at most one step timeout). Idempotent.
  void stop();
  [[nodiscard]] bool running() const noexcept { return thread_.joinable(); }
  [[nodiscard]] const AcquisitionCounters& counters() const noexcept { return counters_; }

 private:
  void run(platform::ThreadRealtime realtime, bool realtime_enabled);

  Step step_;
  platform::WakeEvent* wake_ = nullptr;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  AcquisitionCounters counters_;
};

}  // namespace footing::daemon
