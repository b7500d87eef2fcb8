// See fault_schedule.hpp.
#include "fault_schedule.hpp"

#include <cstdio>

namespace footing::bench::hil {

namespace {

// Scan faults show in the dropped-scan total; the others as a non-ok heartbeat.
bool scan_fault(FaultKind k) noexcept {
  return k == FaultKind::corrupt_bytes || k == FaultKind::bad_checksum || k == FaultKind::drop_scans;
}

// The counter of the component that must count the fault.
std::uint64_t fault_counter(const Rig& rig, FaultKind k) {
  const auto lc = rig.scanner->counters();
  switch (k) {
    case FaultKind::corrupt_bytes:
    case FaultKind::bad_checksum:
    case FaultKind::drop_scans: return lc.bad_checksums + lc.truncated_lines;
    case FaultKind::unplug: return lc.reconnects;
    case FaultKind::camera_stall: return rig.camera->counters().stalls;
    case FaultKind::bus_off: return rig.can.bus->counters().bus_off;
  }
  return 0;
}

void inject_scan_fault(Rig& rig, hal::sim::SimFault fault, int scans) {
  for (int i = 0; i < scans; ++i) rig.sensor->inject(fault);
}

}  // namespace

FaultSchedule::FaultSchedule(const std::vector<FaultSpec>& faults, Nanoseconds t0_ns) {
  for (const auto& f : faults) {
    Active a;
    a.outcome.spec = f;
    a.at_ns = t0_ns + static_cast<Nanoseconds>(f.at_s * 1e9);
    a.end_ns = a.at_ns + static_cast<Nanoseconds>(f.duration_s * 1e9);
    faults_.push_back(a);
  }
}

void FaultSchedule::inject_due(Rig& rig) {
  for (auto& f : faults_) {
    if (f.injected || rig.clock.now_ns() < f.at_ns) continue;
    f.injected = true;
    f.base_counter = fault_counter(rig, f.outcome.spec.kind);
    f.base_dropped = rig.onboard->last_status().dropped_laser_scans_total;
    const auto dur = f.end_ns - f.at_ns;
    const int count = f.outcome.spec.count;
    switch (f.outcome.spec.kind) {
      case FaultKind::corrupt_bytes: inject_scan_fault(rig, hal::sim::SimFault::flip_data_byte, count); break;
      case FaultKind::bad_checksum: inject_scan_fault(rig, hal::sim::SimFault::bad_checksum, count); break;
      case FaultKind::drop_scans: inject_scan_fault(rig, hal::sim::SimFault::truncate_line, count); break;
      case FaultKind::unplug: rig.link->unplug(dur); break;
      case FaultKind::camera_stall: rig.camera->inject_stall(dur); break;
      case FaultKind::bus_off: rig.can.wire->inject_bus_off(dur); break;
    }
  }
}

void FaultSchedule::judge(const Rig& rig) {
  const Nanoseconds now = rig.clock.now_ns();
  for (auto& f : faults_) {
    if (!f.injected) continue;
    const auto& st = rig.onboard->last_status();
    const bool not_ok = scan_fault(f.outcome.spec.kind) ? st.dropped_laser_scans_total != f.base_dropped
                                                        : st.state != loco::PerceptionState::ok;
    if (!f.detected && not_ok) {
      f.detected = true;
      f.outcome.detect_s = static_cast<double>(now - f.at_ns) / 1e9;
    }
    if (f.detected && !f.recovered && now >= f.end_ns && st.state == loco::PerceptionState::ok) {
      f.recovered = true;
      f.outcome.recover_s = static_cast<double>(now - f.end_ns) / 1e9;
    }
  }
}

std::vector<FaultOutcome> FaultSchedule::outcomes(const Rig& rig, std::uint64_t corrupted_scans_used) const {
  std::vector<FaultOutcome> out;
  const platform::HealthConfig& health = rig.pipeline_config.health;
  for (const auto& f : faults_) {
    FaultOutcome o = f.outcome;
    o.counted = fault_counter(rig, o.spec.kind) > f.base_counter;
    // Stated limits: a lost sensor is noticed within its health timeout plus one heartbeat
    // period; a dropped scan shows in the next heartbeat's total; recovery within 2.5 s
    // (the driver's reconnect backoff, and for the bus 1 s without errors).
    double detect_limit = 0.15;
    if (o.spec.kind == FaultKind::unplug) detect_limit = health.laser_timeout_ms / 1000.0 + 0.15;
    if (o.spec.kind == FaultKind::camera_stall) detect_limit = health.camera_timeout_ms / 1000.0 + 0.25;
    const bool scan = scan_fault(o.spec.kind);
    const bool detected_ok = o.detect_s >= 0.0 && o.detect_s <= detect_limit;
    const bool recovered_ok = scan || (o.recover_s >= 0.0 && o.recover_s <= 2.5);
    o.passed = o.counted && detected_ok && recovered_ok && corrupted_scans_used == 0;
    char note[200];
    std::snprintf(note, sizeof note, "detect limit %.2f s%s", detect_limit,
                  scan ? "" : ", recover limit 2.50 s");
    o.note = note;
    out.push_back(o);
  }
  return out;
}

}  // namespace footing::bench::hil
