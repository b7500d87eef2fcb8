// The tilt model (perception/tilt) against scripted sweeps: a servo running a little off
// its commanded period, index events with jitter, bounces and a missed event; any period
// and any stamps without overflow.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "footing/tilt/tilt_model.hpp"
#include "true_servo.hpp"

using namespace footing;
using namespace footing::tilt;
using footing::test::kDeg;
using footing::test::TrueServo;

TEST_CASE("tilt model stays within 0.1 degree across jittery scripted sweeps") {
  const double mismatch = GENERATE(-0.005, 0.0, 0.01);  // servo slower/faster than commanded
  TiltWave p;
  p.min_angle_rad = 0.0;
  p.max_angle_rad = 30.0 * kDeg;
  p.period_ns = 2 * kNsPerS;
  p.index_phase = 0.05;
  const TrueServo servo{p, static_cast<double>(p.period_ns) * (1.0 + mismatch), 5.3e9};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-1.0e6, 1.0e6);  // +-1 ms on the switch

  TiltModel model(p);
  CHECK(model.angle_at(0).error() == Error::not_connected);
  double worst = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = servo.index_time(k) + jitter(rng);
    if (k == 20) continue;  // the switch missed one
    model.add_index(static_cast<Nanoseconds>(t));
    if (k == 10) model.add_index(static_cast<Nanoseconds>(t + 4e6));  // a bounce, 4 ms later
    if (k < 8) continue;  // let the fit settle
    // Until the next index event: the angle the loop would ask for right now.
    for (double s = t; s < servo.index_time(k + 1); s += 7e6) {
      const auto a = model.angle_at(static_cast<Nanoseconds>(s));
      REQUIRE(a.has_value());
      worst = std::max(worst, std::abs(static_cast<double>(*a) - servo.angle(s)));
    }
  }
  INFO("mismatch " << mismatch << ", worst error " << worst / kDeg << " deg");
  CHECK(worst < 0.1 * kDeg);
  CHECK(model.counters().bounces == 1);
  CHECK(model.counters().missed == 1);
  CHECK(model.counters().index_events == 39);
  CHECK(model.period_ns() == Approx(servo.period_ns).epsilon(1e-3));

  // Outside the history: stale.
  CHECK(model.angle_at(static_cast<Nanoseconds>(servo.index_time(0))).error() == Error::stale);
  CHECK(model.angle_at(static_cast<Nanoseconds>(servo.index_time(43))).error() == Error::stale);
}

// Issue 18: a scene with tilt.period_s: 1e-300 gave a zero period, and stamps near the
// int64 limits overflowed the model's differences. Any profile and any stamps are safe.
TEST_CASE("tilt model: any period and any stamps, no overflow, no infinite phase") {
  TiltWave p;
  p.min_angle_rad = 0.0;
  p.max_angle_rad = 0.5;
  p.period_ns =
      GENERATE(Nanoseconds{0}, Nanoseconds{-5}, Nanoseconds{1}, std::numeric_limits<Nanoseconds>::max());
  TiltModel model(p);
  CHECK(model.wave().period_ns >= TiltWave::kMinPeriodNs);
  CHECK(model.wave().period_ns <= TiltWave::kMaxPeriodNs);
  constexpr Nanoseconds kMax = std::numeric_limits<Nanoseconds>::max();
  constexpr Nanoseconds kMin = std::numeric_limits<Nanoseconds>::min();
  for (Nanoseconds t : {kMin, Nanoseconds{0}, kMax, kMin, kMax - 1, Nanoseconds{-1}}) {
    model.add_index(t);
    for (Nanoseconds q : {kMin, Nanoseconds{0}, kMax, t}) {
      const auto a = model.angle_at(q);
      if (a) CHECK(std::isfinite(*a));
    }
  }
  CHECK(model.counters().restarts >= 4);
}

TEST_CASE("tilt model: a sweep near the end of the stamp range reads like one at 0") {
  TiltWave p;
  p.min_angle_rad = 0.0;
  p.max_angle_rad = 30.0 * kDeg;
  p.period_ns = 2 * kNsPerS;
  const Nanoseconds base = std::numeric_limits<Nanoseconds>::max() - 100 * kNsPerS;
  TiltModel near_zero(p);
  TiltModel near_max(p);
  for (int k = 0; k < 20; ++k) {
    near_zero.add_index(k * p.period_ns);
    near_max.add_index(base + k * p.period_ns);
  }
  for (Nanoseconds s = 0; s < p.period_ns; s += 37 * kNsPerMs) {
    const auto a = near_zero.angle_at(19 * p.period_ns + s);
    const auto b = near_max.angle_at(base + 19 * p.period_ns + s);
    REQUIRE(a.has_value());
    REQUIRE(b.has_value());
    CHECK(*b == Approx(*a).margin(1e-5));
  }
  // Long after the last event: stale, not an overflowed difference.
  CHECK(near_max.angle_at(std::numeric_limits<Nanoseconds>::max()).error() == Error::stale);
  CHECK(near_max.angle_at(std::numeric_limits<Nanoseconds>::min()).error() == Error::stale);
  // A silence of more than kMaxGapCycles starts afresh and counts the missed cycles.
  near_zero.add_index(19 * p.period_ns + 5000 * p.period_ns);
  CHECK(near_zero.counters().restarts == 1);
  CHECK(near_zero.counters().missed >= 4998);
}
