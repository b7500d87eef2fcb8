#include "footing/platform/health.hpp"

namespace footing::platform {

HealthMonitor::HealthMonitor(const HealthConfig& config, bool camera_enabled) noexcept
    : laser_timeout_ns_(static_cast<Nanoseconds>(config.laser_timeout_ms) * kNsPerMs),
      camera_timeout_ns_(static_cast<Nanoseconds>(config.camera_timeout_ms) * kNsPerMs),
      camera_enabled_(camera_enabled) {}

void HealthMonitor::on_laser_scan(Nanoseconds stamp_ns) noexcept {
  if (!have_laser_ || stamp_ns > last_laser_ns_) last_laser_ns_ = stamp_ns;
  have_laser_ = true;
}

void HealthMonitor::on_camera_frame(Nanoseconds stamp_ns) noexcept {
  if (!have_camera_ || stamp_ns > last_camera_ns_) last_camera_ns_ = stamp_ns;
  have_camera_ = true;
}

void HealthMonitor::on_can(const hal::CanCounters& c, hal::CanBusState state) noexcept {
  can_errors_ = c.tx_dropped + c.error_frames + c.bus_off + c.rx_overflow;
  can_bus_off_ = state == hal::CanBusState::bus_off;
}

HealthStatus HealthMonitor::evaluate(Nanoseconds now_ns) noexcept {
  HealthStatus s = last_;
  s.laser_age_ns = have_laser_ ? now_ns - last_laser_ns_ : -1;
  s.camera_age_ns = have_camera_ ? now_ns - last_camera_ns_ : -1;
  s.laser_ok = have_laser_ && s.laser_age_ns <= laser_timeout_ns_;
  s.camera_ok = camera_enabled_ && have_camera_ && s.camera_age_ns <= camera_timeout_ns_;
  if (!s.laser_ok) {
    s.mode = PerceptionMode::no_laser;
  } else if (!s.camera_ok) {
    s.mode = PerceptionMode::laser_only;
  } else {
    s.mode = PerceptionMode::normal;
  }
  s.labels_unknown = !s.laser_ok;
  s.degraded = !s.laser_ok || (camera_enabled_ && !s.camera_ok);
  s.can_errors = can_errors_;
  s.can_bus_off = can_bus_off_;

  // Transitions. The start (no samples yet) is not a loss; the first sample is not a
  // recovery.
  s.laser_changed = !first_ && s.laser_ok != last_.laser_ok;
  s.camera_changed = !first_ && s.camera_ok != last_.camera_ok;
  s.mode_changed = first_ || s.mode != last_.mode;
  if (s.laser_changed) {
    if (s.laser_ok) {
      if (last_.laser_losses > 0) ++s.laser_recoveries;
    } else {
      ++s.laser_losses;
    }
  }
  if (s.camera_changed) {
    if (s.camera_ok) {
      if (last_.camera_losses > 0) ++s.camera_recoveries;
    } else {
      ++s.camera_losses;
    }
  }
  first_ = false;
  last_ = s;
  return s;
}

}  // namespace footing::platform
