// The simulated sensor's scans: the tilt servo keeps moving while the mirror turns, so each
// step's ray lies in the laser plane of the tilt at its own time (issue 14: a held tilt put
// up and down sweeps' far points ±2-3 cm off the pipeline's, which places each step at its
// own time).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "footing/sim/devices/world_range_source.hpp"

using namespace footing;
namespace fw = footing::sim::world;

TEST_CASE("each simulated step is cast at the tilt of its own time", "[sim][laser][tilt]") {
  const auto scene = fw::load_scenario("kerb_road");
  REQUIRE(scene);
  const fw::World world(*scene);
  sim::WorldRangeSource source(world, 4);
  std::vector<std::uint32_t> range(kUtm30lxStepCount), intensity(kUtm30lxStepCount);
  source.fill_scan(0, 0, 1, range, intensity);  // no sensor attached: the scan at t = 0
  const fw::ScanGeometry geom;
  const auto* truth = source.truth_for_stamp(0);
  REQUIRE(truth != nullptr);
  REQUIRE(truth->steps.size() == kUtm30lxStepCount);
  std::size_t checked = 0;
  double worst_m = 0.0;
  for (std::size_t i = 0; i < truth->steps.size(); ++i) {
    const fw::SimReturn& r = truth->steps[i];
    if (!std::isfinite(r.true_range_m) || r.true_range_m < 0.5F) continue;
    const Nanoseconds t_ns = static_cast<Nanoseconds>(i) * geom.step_period_ns();
    const Eigen::Isometry3d laser = world.laser_pose(t_ns, world.tilt_at_rad(t_ns));
    const Eigen::Vector3d hit(r.x_m, r.y_m, r.z_m);
    // Distance of the hit from the laser plane of that instant (the scanner's z = 0).
    worst_m = std::max(worst_m, std::abs((laser.inverse() * hit).z()));
    ++checked;
  }
  CHECK(checked > 200);
  CHECK(worst_m < 1e-3);  // a held tilt: ~1.3 cm at the last steps that hit the ground
}

TEST_CASE("the tilt rate follows the nod's direction", "[sim][tilt]") {
  const auto scene = fw::load_scenario("kerb_road");
  REQUIRE(scene);
  const fw::World world(*scene);
  const double span_rad = scene->tilt.max_rad - scene->tilt.min_rad;
  const double half_period_s = scene->tilt.period_s / 2.0;
  CHECK(sim::tilt_rate_radps(world, 100 * kNsPerMs) == Approx(span_rad / half_period_s).epsilon(1e-6));
  const auto down_ns = static_cast<Nanoseconds>(0.75 * scene->tilt.period_s * 1e9);
  CHECK(sim::tilt_rate_radps(world, down_ns) == Approx(-span_rad / half_period_s).epsilon(1e-6));
}
