// The tilt model against scripted sweeps: a servo running a little off its commanded
// period, index events with jitter, bounces and a missed event; and the sysfs tilt unit
// driving a scratch PWM directory from a SimClock with scripted index events.
#include <catch2/catch.hpp>

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "footing/hal/sim/scripted_gpio.hpp"
#include "footing/hal/tilt/sysfs_tilt_unit.hpp"
#include "footing/tilt/tilt_model.hpp"

using namespace footing;
using namespace footing::hal;
using namespace footing::hal::tilt;
using namespace footing::tilt;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The servo as it really moves: its own period and phase.
struct TrueServo {
  TiltWave profile;
  double period_ns;
  double t0_ns;  // time of phase 0
  [[nodiscard]] double angle(double t_ns) const { return profile.angle_at_phase((t_ns - t0_ns) / period_ns); }
  [[nodiscard]] double index_time(int k) const { return t0_ns + (profile.index_phase + k) * period_ns; }
};

}  // namespace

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

TEST_CASE("sysfs tilt unit commands the profile and answers from index events") {
  char tmpl[] = "/tmp/footing-pwm-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  const std::string root = tmpl;
  const std::string chan = root + "/pwmchip0/pwm1";
  REQUIRE(::mkdir((root + "/pwmchip0").c_str(), 0755) == 0);
  REQUIRE(::mkdir(chan.c_str(), 0755) == 0);  // as if exported
  for (const char* f : {"period", "duty_cycle", "enable"}) std::ofstream(chan + "/" + f) << "0\n";
  auto read = [&](const char* f) {
    std::ifstream in(chan + "/" + f);
    long long v = -1;
    in >> v;
    return v;
  };

  SimClock clock(1'000 * kNsPerS);
  sim::ScriptedGpioInput index(clock);
  TiltConfig cfg;
  cfg.pwm_root = root;
  cfg.pwm_channel = 1;
  cfg.profile.period_ns = 1 * kNsPerS;
  cfg.profile.index_phase = 0.1;
  SysfsTiltUnit unit(cfg, index, clock);
  REQUIRE(unit.start().has_value());
  CHECK(read("period") == 20'000'000);
  CHECK(read("enable") == 1);
  CHECK(read("duty_cycle") == cfg.servo.pulse_for(cfg.profile.min_angle_rad));
  CHECK(unit.angle_at(clock.now_ns()).error() == Error::not_connected);

  // The servo lags its command by 30 ms; the index switch sees it with +-0.5 ms jitter.
  const double lag_ns = 30e6;
  const TrueServo servo{cfg.profile, 1e9, static_cast<double>(clock.now_ns()) + lag_ns};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.5e6, 0.5e6);
  for (int k = 0; k < 20; ++k) {
    REQUIRE(index.push({Edge::rising, static_cast<Nanoseconds>(servo.index_time(k) + jitter(rng))}));
    REQUIRE(index.push({Edge::falling, static_cast<Nanoseconds>(servo.index_time(k) + 20e6)}));
  }
  double worst = 0;
  for (int i = 0; i < 4000; ++i) {  // 20 s in 5 ms loop ticks
    clock.advance_ns(5 * kNsPerMs);
    REQUIRE(unit.poll().has_value());
    const double cmd = unit.commanded_angle_rad(clock.now_ns());
    CHECK(std::llabs(read("duty_cycle") - cfg.servo.pulse_for(cmd)) < 1000);
    if (i > 8 * 200 && static_cast<double>(clock.now_ns()) < servo.index_time(19)) {
      const auto a = unit.angle_at(clock.now_ns());
      REQUIRE(a.has_value());
      worst = std::max(worst, std::abs(static_cast<double>(*a) - servo.angle(static_cast<double>(clock.now_ns()))));
    }
  }
  INFO("worst error " << worst / kDeg << " deg");
  CHECK(worst < 0.1 * kDeg);
  CHECK(unit.model().counters().index_events == 20);
  CHECK(unit.counters().pwm_write_errors == 0);
  unit.stop();
  CHECK(read("enable") == 0);
  for (const char* f : {"period", "duty_cycle", "enable"}) ::unlink((chan + "/" + f).c_str());
  ::rmdir(chan.c_str());
  ::rmdir((root + "/pwmchip0").c_str());
  ::rmdir(root.c_str());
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
