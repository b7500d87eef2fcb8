// The faults of a run (BenchOptions::faults): injected into the rig's devices when due,
// then judged on what the heartbeat says (detected, recovered) and on the devices'
// counters (counted), against the limits docs/bench.md states.
#pragma once

#include <cstdint>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/clock.hpp"
#include "rig.hpp"

namespace footing::bench::hil {

class FaultSchedule {
 public:
  FaultSchedule(const std::vector<FaultSpec>& faults, Nanoseconds t0_ns);

  // Injects every fault due at the rig's clock.
  void inject_due(Rig& rig);
  // Notes detections and recoveries from the pipeline's last heartbeat.
  void judge(const Rig& rig);
  // The outcome of every fault, in schedule order.
  [[nodiscard]] std::vector<FaultOutcome> outcomes(const Rig& rig, std::uint64_t corrupted_scans_used) const;

 private:
  struct Active {
    FaultOutcome outcome;
    Nanoseconds at_ns = 0, end_ns = 0;
    bool injected = false, detected = false, recovered = false;
    std::uint64_t base_counter = 0;
    std::uint16_t base_dropped = 0;
  };
  std::vector<Active> faults_;
};

}  // namespace footing::bench::hil
