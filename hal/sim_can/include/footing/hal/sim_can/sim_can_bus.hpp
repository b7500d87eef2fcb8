// A simulated CAN bus. A SimCanWire is the cable; each SimCanBus is one
// node's controller on it. A frame sent by one node is delivered to every other node's
// receive queue (fixed capacity, chosen at construction; overflow is counted), stamped
// with the wire's clock. Frames are the same CanFrame the SocketCAN backend carries.
//
// Fault injection on the wire: bus-off for a time (every node's send fails and its state
// is bus_off until the time passes, then it recovers and counts the recovery), and a
// forced "TX queue full" for a number of sends (the node retries a bounded number of
// times, then drops and counts, as the SocketCAN backend does on ENOBUFS).
//
// Thread-safe: a mutex guards the wire (held for a copy of one frame per node).
// Allocation happens only in the constructors.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/hal/can_bus.hpp"

namespace footing::hal {

class SimCanBus;

class SimCanWire {
 public:
  explicit SimCanWire(const Clock& clock) noexcept : clock_(clock) {}

  // The bus is off from now until now + duration_ns: sends fail, nodes report bus_off.
  void inject_bus_off(Nanoseconds duration_ns);
  // The next n sends (from any node) find the TX queue full.
  void inject_tx_full(std::size_t n);

  [[nodiscard]] const Clock& clock() const noexcept { return clock_; }

 private:
  friend class SimCanBus;
  const Clock& clock_;
  mutable std::mutex mutex_;
  std::vector<SimCanBus*> nodes_;
  Nanoseconds bus_off_until_ns_ = 0;
  std::size_t tx_full_remaining_ = 0;
};

class SimCanBus final : public CanBus {
 public:
  // rx_capacity: frames this node can hold unread. tx_retries: bounded retry on a full
  // TX queue before the frame is dropped.
  SimCanBus(SimCanWire& wire, std::size_t rx_capacity, int tx_retries = 3);
  ~SimCanBus() override;
  SimCanBus(const SimCanBus&) = delete;
  SimCanBus& operator=(const SimCanBus&) = delete;

  Status open() override;
  // Error::not_connected when the bus is off (counted as tx_dropped); Error::timeout when
  // the TX queue stayed full through the bounded retry (counted as tx_dropped).
  Status send(const CanFrame& frame) override;
  // Never waits on the simulated clock: returns false at once when nothing is queued
  // (simulated time only moves when the bench moves it).
  Result<bool> receive(CanFrame& out, Nanoseconds timeout_ns) override;
  [[nodiscard]] CanBusState state() const override;
  [[nodiscard]] CanCounters counters() const override;

 private:
  void deliver_locked(const CanFrame& frame);  // called with the wire's mutex held
  void update_state_locked() const;

  SimCanWire& wire_;
  int tx_retries_;
  std::vector<CanFrame> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  bool open_ = false;
  mutable bool was_bus_off_ = false;
  mutable CanCounters counters_{};
};

}  // namespace footing::hal
