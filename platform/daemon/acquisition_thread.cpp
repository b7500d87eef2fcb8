#include "footing/daemon/acquisition_thread.hpp"

#include <pthread.h>
#include <chrono>

#include "footing/platform/realtime.hpp"

namespace footing::daemon {

void AcquisitionThread::start(const char* name, Step step, platform::WakeEvent& wake,
                              platform::ThreadRealtime realtime, bool realtime_enabled) {
  stop();
  step_ = std::move(step);
  wake_ = &wake;
  {
    std::lock_guard lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this, name, realtime, realtime_enabled] {
    ::pthread_setname_np(::pthread_self(), name);
    run(realtime, realtime_enabled);
  });
}

void AcquisitionThread::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void AcquisitionThread::run(platform::ThreadRealtime realtime, bool realtime_enabled) {
  if (realtime_enabled && !platform::apply_thread_realtime(realtime)) counters_.realtime_refused.store(true);
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stop_) return;
    }
    const auto begin = std::chrono::steady_clock::now();
    auto r = step_(kStepTimeoutNs);
    if (r && *r) {
      counters_.published.fetch_add(1, std::memory_order_relaxed);
      wake_->signal();
      continue;
    }
    if (!r) counters_.errors.fetch_add(1, std::memory_order_relaxed);
    if (std::chrono::steady_clock::now() - begin < std::chrono::nanoseconds(kIdleNs)) {
      counters_.idles.fetch_add(1, std::memory_order_relaxed);
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, std::chrono::nanoseconds(kIdleNs), [this] { return stop_; });
    }
  }
}

}  // namespace footing::daemon
