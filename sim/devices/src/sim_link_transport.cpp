#include "footing/sim/devices/sim_link_transport.hpp"

#include <algorithm>
#include <cstring>

namespace footing::sim {

SimLinkTransport::SimLinkTransport(hal::sim::SimScipSensor& sensor, SimClock& clock, Nanoseconds time_zero_ns,
                                   Nanoseconds step_ns)
    : sensor_(sensor),
      clock_(clock),
      time_zero_ns_(time_zero_ns),
      step_ns_(std::max<Nanoseconds>(step_ns, 1)) {
  pending_.reserve(64 * 1024);
}

Status SimLinkTransport::open(Nanoseconds timeout_ns) {
  if (clock_.now_ns() < plugged_at_ns_) {
    // The device node is not there: a real open fails at once (ENOENT), so no time passes.
    (void)timeout_ns;
    ++counters_.refused_opens;
    return fail(Error::not_connected);
  }
  open_ = true;
  broken_ = false;
  pending_.clear();
  pending_offset_ = 0;
  ++counters_.opens;
  return ok();
}

void SimLinkTransport::close() noexcept {
  if (open_) sensor_.on_disconnect();
  open_ = false;
  broken_ = false;
  pending_.clear();
  pending_offset_ = 0;
}

void SimLinkTransport::unplug(Nanoseconds replug_delay_ns) noexcept {
  plugged_at_ns_ = clock_.now_ns() + replug_delay_ns;
  drop_link();
}

void SimLinkTransport::drop_link() noexcept {
  if (!open_ || broken_) return;
  broken_ = true;
  ++counters_.disconnects;
  sensor_.on_disconnect();
}

void SimLinkTransport::pump() noexcept {
  const Nanoseconds elapsed_ns = clock_.now_ns() - time_zero_ns_;
  sensor_.advance_to_ms(elapsed_ns / kNsPerMs);
  if (pending_offset_ == pending_.size()) {
    pending_.clear();
    pending_offset_ = 0;
  }
  counters_.bytes_to_host += sensor_.take_output(pending_);
  if (sensor_.take_disconnect()) drop_link();
}

Result<std::size_t> SimLinkTransport::read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) {
  if (!open_) return fail(Error::not_connected);
  const Nanoseconds deadline_ns = clock_.now_ns() + std::max<Nanoseconds>(timeout_ns, 0);
  for (;;) {
    if (!broken_) pump();
    // Bytes that crossed before the link dropped are still delivered, as from a kernel buffer.
    if (pending_offset_ < pending_.size()) {
      const std::size_t n = std::min(buffer.size(), pending_.size() - pending_offset_);
      std::memcpy(buffer.data(), pending_.data() + pending_offset_, n);
      pending_offset_ += n;
      return n;
    }
    if (broken_) return fail(Error::not_connected);
    const Nanoseconds now = clock_.now_ns();
    if (now >= deadline_ns) return std::size_t{0};
    clock_.advance_ns(std::min(step_ns_, deadline_ns - now));
  }
}

Status SimLinkTransport::write(std::span<const std::uint8_t> bytes, Nanoseconds /*timeout_ns*/) {
  if (!open_ || broken_) return fail(Error::not_connected);
  pump();  // the sensor answers at the current time
  sensor_.receive(bytes);
  counters_.bytes_to_sensor += bytes.size();
  return ok();
}

}  // namespace footing::sim
