#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <algorithm>
#include <vector>

#include "footing/sim/world/laser_model.hpp"
#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;

namespace {

struct Moments {
  double mean = 0, cv = 0, skew = 0;
};

Moments moments(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double m2 = 0, m3 = 0;
  for (double x : v) {
    m2 += (x - m) * (x - m);
    m3 += (x - m) * (x - m) * (x - m);
  }
  m2 /= static_cast<double>(v.size());
  m3 /= static_cast<double>(v.size());
  return {m, std::sqrt(m2) / m, m3 / std::pow(m2, 1.5)};
}

}  // namespace

TEST_CASE("intensity statistics follow the configured model per material", "[world][laser]") {
  const LaserModel model = default_laser_model();
  for (TerrainClass c : footing::kMaterials) {
    for (const auto& [r, inc] : {std::pair{1.0, 0.0}, std::pair{0.5, 0.6}, std::pair{3.0, 1.44}}) {
      Rng rng(99, static_cast<std::uint64_t>(c));
      std::vector<double> intensity;
      for (int i = 0; i < 40000; ++i) {
        const auto s = sample_return(model, c, r, inc, rng);
        intensity.push_back(s.intensity);
      }
      const Moments m = moments(intensity);
      const double expected = mean_intensity(model, c, r, inc);
      INFO(to_string(c) << " at " << r << " m, incidence " << inc);
      CHECK(m.mean == Approx(expected).epsilon(0.01));
      CHECK(m.cv == Approx(model.of(c).noise_cv).epsilon(0.05));
    }
  }
  // At 1 m and normal incidence the mean is the configured intensity_at_1m.
  CHECK(mean_intensity(model, TerrainClass::metal, 1.0, 0.0) == Approx(model.of(TerrainClass::metal).intensity_at_1m));
}

TEST_CASE("noise families differ in shape", "[world][laser]") {
  // Same cv, four families: the skewness tells them apart (normal 0 before clipping at
  // zero, gamma 2 cv = 1, lognormal 3 cv + cv^3 = 1.625, Weibull (shape 2.10) 0.566).
  auto skew_of = [](NoiseFamily f) {
    MaterialLaserModel mm;
    mm.noise = f;
    mm.noise_cv = 0.5;
    Rng rng(3);
    std::vector<double> v;
    for (int i = 0; i < 200000; ++i) v.push_back(sample_noise_factor(mm, rng));
    const Moments m = moments(v);
    CHECK(m.mean == Approx(1.0).epsilon(0.01));
    CHECK(m.cv == Approx(0.5).epsilon(0.05));
    return m.skew;
  };
  CHECK(skew_of(NoiseFamily::normal) == Approx(0.0).margin(0.2));  // clipping adds ~0.13
  CHECK(skew_of(NoiseFamily::gamma) == Approx(1.0).margin(0.1));
  CHECK(skew_of(NoiseFamily::lognormal) == Approx(1.625).margin(0.25));
  CHECK(skew_of(NoiseFamily::weibull) == Approx(0.566).margin(0.08));
}

TEST_CASE("the mean curve flattens below 1 m and falls beyond", "[world][laser]") {
  const LaserModel m = default_laser_model();
  CHECK(range_factor(m, 1.0) == Approx(1.0));
  // Far field close to r^-p, near field much flatter than 1/r^2.
  CHECK(range_factor(m, 8.0) / range_factor(m, 4.0) == Approx(std::pow(0.5, m.range_exponent)).epsilon(0.03));
  CHECK(range_factor(m, 0.2) / range_factor(m, 0.4) < 1.3);  // 1/r^2 would give 4
  // Materials overlap: at 1 m on the robot's geometry grass and metal are within one sigma.
  const double inc = std::acos(0.38 / 0.6);
  const double g = mean_intensity(m, TerrainClass::grass, 0.6, inc);
  const double me = mean_intensity(m, TerrainClass::metal, 0.6, inc);
  CHECK(std::abs(g - me) < m.of(TerrainClass::grass).noise_cv * g);
}

TEST_CASE("range noise and error codes", "[world][laser]") {
  const LaserModel model = default_laser_model();
  Rng rng(11);
  std::vector<double> err;
  for (int i = 0; i < 20000; ++i) {
    const auto s = sample_return(model, TerrainClass::concrete, 2.0, 0.3, rng);
    REQUIRE(s.valid());
    err.push_back(static_cast<double>(s.range_mm_or_code) - 2000.0);
  }
  double mean = 0, var = 0;
  for (double e : err) mean += e;
  mean /= static_cast<double>(err.size());
  for (double e : err) var += (e - mean) * (e - mean);
  const double sigma_mm = std::sqrt(var / static_cast<double>(err.size()));
  CHECK(std::abs(mean) < 0.3);
  CHECK(sigma_mm == Approx(10.0).epsilon(0.05));
  std::size_t outside = 0;
  for (double e : err) outside += std::abs(e) > 30.0 ? 1U : 0U;
  CHECK(outside < err.size() / 100);  // +-30 mm holds for > 99 %
  // Grass: the beam enters the sward, ranges are longer on average.
  double grass = 0;
  for (int i = 0; i < 20000; ++i)
    grass += static_cast<double>(sample_return(model, TerrainClass::grass, 2.0, 0.3, rng).range_mm_or_code);
  CHECK(grass / 20000.0 - 2000.0 == Approx(model.of(TerrainClass::grass).penetration_m * 1000.0).margin(1.0));

  CHECK(sample_return(model, TerrainClass::grass, 0.05, 0.0, rng).range_mm_or_code == kScipNotMeasurable);
  CHECK(sample_return(model, TerrainClass::grass, 31.0, 0.0, rng).range_mm_or_code == kScipNoObject);
  // Concrete far away at grazing incidence is too weak to measure.
  const auto weak = sample_return(model, TerrainClass::concrete, 25.0, 1.55, rng);
  CHECK(weak.range_mm_or_code == kScipWeakEcho);
}

TEST_CASE("a scan sees the ground ahead, nothing above, and repeats with the seed", "[world][laser]") {
  const Scene scene = test::parse_or_die(test::flat_yaml());
  const World w(scene);
  const ScanGeometry g;
  REQUIRE(g.step_count() == 1081);
  CHECK(g.step_angle_rad(540) == 0.0);
  CHECK(g.step_angle_rad(0) == Approx(-135.0 * std::numbers::pi / 180.0));
  std::vector<SimReturn> a(g.step_count()), b(g.step_count());
  const float tilt = 0.3F;  // nose down
  REQUIRE(w.scan(0, tilt, a, g));
  // The front step hits the ground at 0.38 / sin(tilt), straight ahead.
  const auto& front = a[540];
  CHECK(front.truth == TerrainClass::concrete);
  CHECK(front.true_range_m == Approx(0.38 / std::sin(0.3)).epsilon(1e-5));
  CHECK(std::abs(static_cast<double>(front.range_mm_or_code) - 0.38 / std::sin(0.3) * 1000.0) < 50.0);
  CHECK(front.x_m > 1.0F);
  CHECK(std::abs(front.y_m) < 1e-4F);
  // Steps looking sideways and backwards (the scan plane rises above the horizon there).
  CHECK(a[0].range_mm_or_code == kScipNoObject);
  CHECK(a[0].truth == TerrainClass::unknown);
  CHECK(std::isnan(a[0].true_range_m));
  // Same seed and time: identical; another time or seed: different noise.
  REQUIRE(w.scan(0, tilt, b, g));
  bool same = true;
  for (std::size_t i = 0; i < a.size(); ++i)
    same = same && a[i].range_mm_or_code == b[i].range_mm_or_code && a[i].intensity == b[i].intensity;
  CHECK(same);
  REQUIRE(w.scan(25'000'000, tilt, b, g));
  CHECK(a[540].intensity != b[540].intensity);
  Scene other = scene;
  other.seed = 8;
  REQUIRE(World(other).scan(0, tilt, b, g));
  CHECK(a[540].intensity != b[540].intensity);
  // A moving tilt: step i sees tilt + rate * (i * step period).
  ScanGeometry moving = g;
  moving.tilt_rate_radps = 1.0;
  REQUIRE(w.scan(0, tilt, b, moving));
  const double t540_s = static_cast<double>(540 * moving.step_period_ns()) * 1e-9;
  CHECK(b[540].true_range_m == Approx(0.38 / std::sin(0.3 + t540_s)).epsilon(1e-5));
  // Wrong buffer size is refused.
  std::vector<SimReturn> small(10);
  CHECK(w.scan(0, tilt, small, g).error() == footing::Error::invalid_argument);
}

// Speed is a benchmark's business, not a unit test's (a loaded machine would fail a timed
// check): footing-world-scan prints the real-time factor of this same loop.
TEST_CASE("the simulated laser scans one second of a sweep, scan after scan", "[world][laser]") {
  const auto scene = load_scenario("outdoor1");
  REQUIRE(scene);
  const World w(*scene);
  const ScanGeometry g;
  std::vector<SimReturn> out(g.step_count());
  for (int k = 0; k < 40; ++k) {
    const footing::Nanoseconds t = k * g.scan_period_ns;
    REQUIRE(w.scan(t, static_cast<float>(w.tilt_at_rad(t)), out, g));
    // Every scan of the nod sees terrain ahead (outdoor1 is ground all round).
    const auto on_terrain = std::count_if(
        out.begin(), out.end(), [](const SimReturn& r) { return r.truth != TerrainClass::unknown; });
    INFO("scan " << k);
    CHECK(on_terrain > 100);
  }
}
