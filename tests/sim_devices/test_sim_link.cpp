// The real Hokuyo driver against the simulated sensor fed by the simulated world, on
// simulated time.
#include <catch2/catch.hpp>

#include <cmath>

#include "footing/core/laser_scan.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/sim/devices/sim_link_transport.hpp"
#include "footing/sim/devices/world_range_source.hpp"

using namespace footing;
using namespace footing::sim;

namespace {
struct Rig {
  world::World world{world::load_scenario("sidewalk1").value()};
  WorldRangeSource source{world};
  hal::sim::SimScipSensor sensor{hal::sim::SimSensorModel{}, source};
  SimClock clock{1'000 * kNsPerS};
  SimLinkTransport* link = nullptr;
  std::unique_ptr<hal::hokuyo::HokuyoScanner> scanner;

  Rig() {
    source.attach(sensor, 0);
    auto t = std::make_unique<SimLinkTransport>(sensor, clock, clock.now_ns());
    link = t.get();
    hal::hokuyo::HokuyoConfig cfg;
    cfg.first_step = 300;
    cfg.last_step = 780;
    scanner = std::make_unique<hal::hokuyo::HokuyoScanner>(std::move(t), clock, cfg);
  }
};
}  // namespace

TEST_CASE("world scans reach the real driver through SCIP bytes on simulated time") {
  Rig rig;
  REQUIRE(rig.scanner->start());
  LaserScan scan;
  scan.steps.reserve(footing::kUtm30lxStepCount);
  int good = 0;
  const Nanoseconds t0 = rig.clock.now_ns();
  while (good < 8) {
    auto r = rig.scanner->read_scan(scan, 100 * kNsPerMs);
    REQUIRE(r.has_value());
    if (!*r) continue;
    ++good;
    REQUIRE(scan.steps.size() == 481);
    const auto* truth = rig.source.truth_for_stamp(static_cast<std::uint32_t>(scan.sensor_stamp_ms));
    REQUIRE(truth != nullptr);
    int compared = 0;
    for (std::size_t i = 0; i < scan.steps.size(); ++i) {
      const auto& s = scan.steps[i];
      const auto& t = truth->steps[i];
      CHECK(s.step == 300 + i);
      if (s.valid()) {
        CHECK(std::abs(s.range_m - static_cast<float>(t.range_mm_or_code) / 1000.0F) < 1e-3F);
        CHECK(s.intensity == static_cast<float>(t.intensity));
        ++compared;
      }
    }
    CHECK(compared > 400);  // looking at the ground in front: nearly every step returns
  }
  // 8 scans at 25 ms each took about 200 ms of simulated time, not of real time.
  CHECK(rig.clock.now_ns() - t0 < 400 * kNsPerMs);
}

TEST_CASE("a corrupted line drops one scan, an unplug is recovered, both counted") {
  Rig rig;
  REQUIRE(rig.scanner->start());
  LaserScan scan;
  scan.steps.reserve(footing::kUtm30lxStepCount);
  auto read_good = [&](int n) {
    int got = 0;
    for (int tries = 0; got < n && tries < 400; ++tries) {
      auto r = rig.scanner->read_scan(scan, 100 * kNsPerMs);
      if (r && *r) ++got;
      // While reconnecting the driver returns at once (it waits out its backoff on the
      // clock); on simulated time the bench is the one that lets time pass.
      if (!r) rig.clock.advance_ns(10 * kNsPerMs);
    }
    return got;
  };
  REQUIRE(read_good(2) == 2);
  rig.sensor.inject(hal::sim::SimFault::bad_checksum);
  REQUIRE(read_good(3) == 3);
  CHECK(rig.scanner->counters().bad_checksums == 1);
  CHECK(rig.scanner->counters().scans_dropped >= 1);

  rig.link->unplug(300 * kNsPerMs);
  REQUIRE(read_good(3) == 3);
  CHECK(rig.scanner->counters().reconnects == 1);
  CHECK(rig.link->counters().refused_opens >= 1);
}
