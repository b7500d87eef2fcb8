// The servo as tests see it from outside: its own period and phase, and the index switch's
// event times, for scripted sweeps against the tilt model.
#pragma once

#include "footing/tilt/tilt_model.hpp"

namespace footing::test {

struct TrueServo {
  tilt::TiltWave profile;
  double period_ns;
  double t0_ns;  // time of phase 0
  [[nodiscard]] double angle(double t_ns) const { return profile.angle_at_phase((t_ns - t0_ns) / period_ns); }
  [[nodiscard]] double index_time(int k) const { return t0_ns + (profile.index_phase + k) * period_ns; }
};

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace footing::test
