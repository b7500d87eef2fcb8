#include "footing/hal/sim/scripted_gpio.hpp"

namespace footing::hal::sim {

bool ScriptedGpioInput::push(GpioEvent ev) noexcept {
  std::lock_guard lock(mutex_);
  if (size_ == kCapacity) {
    ++dropped_;
    return false;
  }
  queue_[(head_ + size_) % kCapacity] = ev;
  ++size_;
  return true;
}

void ScriptedGpioInput::fail_next() noexcept {
  std::lock_guard lock(mutex_);
  fail_next_ = true;
}

Result<bool> ScriptedGpioInput::wait_event(GpioEvent& out, Nanoseconds /*timeout_ns*/) {
  std::lock_guard lock(mutex_);
  if (fail_next_) {
    fail_next_ = false;
    return fail(Error::io_error);
  }
  if (size_ == 0 || queue_[head_].stamp_ns > clock_.now_ns()) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % kCapacity;
  --size_;
  level_ = out.edge == Edge::rising;
  return true;
}

Result<bool> ScriptedGpioInput::level() const {
  std::lock_guard lock(mutex_);
  return level_;
}

std::uint64_t ScriptedGpioInput::dropped() const noexcept {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace footing::hal::sim
