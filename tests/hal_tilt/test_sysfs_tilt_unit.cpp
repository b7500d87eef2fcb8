// The sysfs tilt unit (hal/tilt) driving a scratch PWM directory from a SimClock with
// scripted index events.
#include <catch2/catch.hpp>

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "footing/hal/sim/scripted_gpio.hpp"
#include "footing/hal/tilt/sysfs_tilt_unit.hpp"
#include "true_servo.hpp"

using namespace footing;
using namespace footing::hal;
using namespace footing::hal::tilt;
using footing::test::kDeg;
using footing::test::TrueServo;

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
