// See tilt_check.hpp.
#include "tilt_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace footing::bench::hil {

void TiltCheck::Stat::add(double x) noexcept {
  sum += x;
  sq += x * x;
  lo = std::min(lo, x);
  hi = std::max(hi, x);
  ++n;
}

void TiltCheck::add(const PointCloud& points, const sim::ScanTruth& truth) noexcept {
  const double rate = sim::tilt_rate_radps(world_, truth.world_ns);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points.scan_index[i] != points.scan_index[0] || points.step_index[i] < truth.first_step) continue;
    // The sensor casts step s at world_ns + (s - first_step) * step period (clusters: the
    // nearest of the cluster's steps, within (cluster - 1) steps of this).
    const auto k = static_cast<Nanoseconds>(points.step_index[i] - truth.first_step);
    const Nanoseconds true_ns = truth.world_ns + k * step_ns_;
    const Nanoseconds placed_ns = points.stamp_ns[i] - t0_ns_;
    time_us_.add(static_cast<double>(placed_ns - true_ns) * 1e-3);
    const double true_tilt = static_cast<double>(truth.tilt_rad) + rate * static_cast<double>(k * step_ns_) * 1e-9;
    const double e_mrad = (static_cast<double>(points.tilt_rad[i]) - true_tilt) * 1e3;
    (rate >= 0.0 ? up_mrad_ : down_mrad_).add(e_mrad);
  }
}

std::string TiltCheck::summary() const {
  auto mean = [](const Stat& s) { return s.n > 0 ? s.sum / static_cast<double>(s.n) : 0.0; };
  auto rms = [](const Stat& s) { return s.n > 0 ? std::sqrt(s.sq / static_cast<double>(s.n)) : 0.0; };
  char b[320];
  std::snprintf(b, sizeof b,
                "tilt check: %llu points, step time error mean %.1f us [%.1f, %.1f]; tilt error up mean %.3f rms %.3f "
                "mrad (%llu), down mean %.3f rms %.3f mrad (%llu)",
                static_cast<unsigned long long>(time_us_.n), mean(time_us_), time_us_.n ? time_us_.lo : 0.0,
                time_us_.n ? time_us_.hi : 0.0, mean(up_mrad_), rms(up_mrad_),
                static_cast<unsigned long long>(up_mrad_.n), mean(down_mrad_), rms(down_mrad_),
                static_cast<unsigned long long>(down_mrad_.n));
  return b;
}

}  // namespace footing::bench::hil
