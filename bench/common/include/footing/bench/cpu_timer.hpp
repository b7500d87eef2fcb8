// Thread CPU time for the benchmarks, and the counters every benchmark reports: ms per
// iteration, the ratio to a baseline measured in the same process (the machine is shared
// and noisy, so only ratios compare across runs) and the share of a budget.
// CPU time, not wall time: another process on the same core does not count against us.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "footing/bench/thread_cpu.hpp"

namespace footing::bench {

// The median thread CPU time of `runs` calls of f (a baseline's time).
template <class F>
double median_cpu_ms(int runs, F&& f) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(std::max(runs, 1)));
  for (int i = 0; i < std::max(runs, 1); ++i) {
    const double t0 = thread_cpu_ms();
    f();
    t.push_back(thread_cpu_ms() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Times the loop body between start() and stop(); when destroyed, writes the counters
// ms (per iteration), vs_<baseline> and <baseline>_ms, and budget (ms / target_ms) when
// target_ms > 0.
struct CpuTimer {
  benchmark::State& state;
  double target_ms;
  double baseline_ms;
  std::string baseline_name;  // counter names: "vs_" + name, name + "_ms"
  double total_ms = 0;
  double t0 = 0;
  CpuTimer(benchmark::State& s, double target, double baseline, std::string name)
      : state(s), target_ms(target), baseline_ms(baseline), baseline_name(std::move(name)) {}
  void start() noexcept { t0 = thread_cpu_ms(); }
  void stop() noexcept { total_ms += thread_cpu_ms() - t0; }
  CpuTimer(const CpuTimer&) = delete;
  CpuTimer& operator=(const CpuTimer&) = delete;
  ~CpuTimer() {
    const double per = total_ms / double(std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["ms"] = per;
    state.counters["vs_" + baseline_name] = per / baseline_ms;
    state.counters[baseline_name + "_ms"] = baseline_ms;
    if (target_ms > 0) state.counters["budget"] = per / target_ms;
  }
};

}  // namespace footing::bench
