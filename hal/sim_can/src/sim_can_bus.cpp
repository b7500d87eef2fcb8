#include "footing/hal/sim_can/sim_can_bus.hpp"

#include <algorithm>

namespace footing::hal {

void SimCanWire::inject_bus_off(Nanoseconds duration_ns) {
  const std::lock_guard lock(mutex_);
  bus_off_until_ns_ = std::max(bus_off_until_ns_, clock_.now_ns() + duration_ns);
}

void SimCanWire::inject_tx_full(std::size_t n) {
  const std::lock_guard lock(mutex_);
  tx_full_remaining_ += n;
}

SimCanBus::SimCanBus(SimCanWire& wire, std::size_t rx_capacity, int tx_retries)
    : wire_(wire), tx_retries_(tx_retries), ring_(std::max<std::size_t>(rx_capacity, 1)) {
  const std::lock_guard lock(wire_.mutex_);
  wire_.nodes_.push_back(this);
}

SimCanBus::~SimCanBus() {
  const std::lock_guard lock(wire_.mutex_);
  std::erase(wire_.nodes_, this);
}

Status SimCanBus::open() {
  const std::lock_guard lock(wire_.mutex_);
  open_ = true;
  return ok();
}

void SimCanBus::update_state_locked() const {
  const bool off = wire_.clock_.now_ns() < wire_.bus_off_until_ns_;
  if (off && !was_bus_off_) ++counters_.bus_off;
  if (!off && was_bus_off_) ++counters_.recoveries;
  was_bus_off_ = off;
}

Status SimCanBus::send(const CanFrame& frame) {
  const std::lock_guard lock(wire_.mutex_);
  if (!open_) return fail(Error::not_connected);
  update_state_locked();
  if (was_bus_off_) {
    ++counters_.tx_dropped;
    return fail(Error::not_connected);
  }
  for (int attempt = 0;; ++attempt) {
    if (wire_.tx_full_remaining_ == 0) break;
    --wire_.tx_full_remaining_;
    if (attempt >= tx_retries_) {
      ++counters_.tx_dropped;
      return fail(Error::timeout);
    }
    ++counters_.tx_retries;
  }
  CanFrame stamped = frame;
  stamped.stamp_ns = wire_.clock_.now_ns();
  for (SimCanBus* node : wire_.nodes_) {
    if (node != this && node->open_) node->deliver_locked(stamped);
  }
  ++counters_.tx_ok;
  return ok();
}

void SimCanBus::deliver_locked(const CanFrame& frame) {
  if (count_ == ring_.size()) {
    ++counters_.rx_overflow;  // drop the newest: the reader is behind
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = frame;
  ++count_;
}

Result<bool> SimCanBus::receive(CanFrame& out, Nanoseconds /*timeout_ns*/) {
  const std::lock_guard lock(wire_.mutex_);
  if (!open_) return fail(Error::not_connected);
  update_state_locked();
  if (count_ == 0) return false;
  out = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --count_;
  ++counters_.rx_ok;
  return true;
}

CanBusState SimCanBus::state() const {
  const std::lock_guard lock(wire_.mutex_);
  update_state_locked();
  return was_bus_off_ ? CanBusState::bus_off : CanBusState::error_active;
}

CanCounters SimCanBus::counters() const {
  const std::lock_guard lock(wire_.mutex_);
  update_state_locked();
  return counters_;
}

}  // namespace footing::hal
