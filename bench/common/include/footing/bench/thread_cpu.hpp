// Thread CPU time, for timing code in the benchmarks and bench tools (cpu_timer.hpp adds
// Google Benchmark's counters on top; tools that are not benchmarks include only this).
// CPU time, not wall time: another process on the same core does not count against us.
#pragma once

#include <ctime>

namespace footing::bench {

// CPU time of the calling thread, in milliseconds.
inline double thread_cpu_ms() noexcept {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

}  // namespace footing::bench
