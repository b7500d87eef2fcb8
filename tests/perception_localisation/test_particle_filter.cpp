// Monte-Carlo localisation on a saved map (particle_filter.hpp; docs/localisation.md) on
// the synthetic site of synthetic_site.hpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/localisation/particle_filter.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "synthetic_site.hpp"

using namespace footing;
using namespace footing::localisation;
namespace site = footing::localisation::test_site;

namespace {

// The bounds of "converged" (docs/localisation.md): the weighted mean within 0.3 m and
// 0.15 rad of the truth.
constexpr float kPositionBoundM = 0.3F;
constexpr float kYawBoundRad = 0.15F;

float position_error(const LocalisationReport& r, const Pose2& truth) {
  return std::hypot(r.mean.x_m - truth.x_m, r.mean.y_m - truth.y_m);
}
float yaw_error(const LocalisationReport& r, const Pose2& truth) {
  return std::abs(std::remainder(r.mean.yaw_rad - truth.yaw_rad, 2.0F * std::numbers::pi_v<float>));
}

struct Walk {
  std::vector<LocalisationReport> reports;  // after each step's update
  std::vector<float> error_m, error_rad;
  LocalisationReport start;
};

// Walks the site's path with noisy odometry from a start spread 1.5 m (and 0.5 rad) around
// a guess 1.1 m off the truth; one update per step.
// With global, the start is uniform over the whole site, any yaw (global localisation).
Walk walk(const site::Site& s, ParticleFilter& f, std::uint32_t seed = 7, bool global = false) {
  const std::vector<Pose2> truth = site::path();
  std::mt19937 g(seed);
  if (global) {
    f.reset_uniform(0.0F, 0.0F, site::kWidthM, site::kHeightM);
  } else {
    f.reset_gaussian(Pose2{truth[0].x_m + 0.8F, truth[0].y_m - 0.75F, truth[0].yaw_rad + 0.3F}, 1.5F, 0.5F);
  }
  Walk w;
  w.start = f.report();
  std::vector<ObservedCell> obs;
  obs.reserve(256);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    f.predict(site::odometry(truth[k - 1], truth[k], g));
    s.observe(truth[k], g, obs);
    REQUIRE(f.update(obs));
    w.reports.push_back(f.report());
    w.error_m.push_back(position_error(w.reports.back(), truth[k]));
    w.error_rad.push_back(yaw_error(w.reports.back(), truth[k]));
  }
  return w;
}

// The first step from which the filter stays converged to the end; steps() if never.
std::size_t converged_from(const Walk& w) {
  std::size_t from = w.error_m.size();
  for (std::size_t k = w.error_m.size(); k-- > 0;) {
    if (w.error_m[k] > kPositionBoundM || w.error_rad[k] > kYawBoundRad) break;
    from = k;
  }
  return from;
}

ParticleFilter make(const SavedMap& m, float kappa, std::uint32_t seed = 1) {
  ParticleFilterConfig c;
  c.kappa = kappa;
  c.seed = seed;
  auto f = ParticleFilter::create(m, c);
  REQUIRE(f);
  return std::move(*f);
}

}  // namespace

TEST_CASE("the weight is kappa w_terrain + (1 - kappa) w_height, each term as paper 003 defines it") {
  // 4 x 1 cells of 1 m: grass, sand, a 0.4 m box on concrete, metal.
  SavedMap m;
  m.cell_m = 1.0F;
  m.resize(4, 1);
  for (std::size_t i = 0; i < 4; ++i) {
    m.flags[i] = kCellObserved | kCellLabelled;
    m.probability[i] = {0.1F, 0.1F, 0.1F, 0.1F};
    m.probability[i][i] = 0.7F;
    m.variance_m2[i] = 1e-4F;
  }
  m.elevation_m[2] = 0.4F;
  ParticleFilterConfig c;
  c.kappa = 0.25F;
  auto f = ParticleFilter::create(m, c);
  REQUIRE(f);
  CHECK(f->map_occupancy(2) == 1.0F);
  CHECK(f->map_occupancy(1) == 0.0F);
  // Two labelled cells (sand one-hot at x + 1, metal one-hot at x + 3), one occupied cell
  // at x + 2 and one unoccupied, unlabelled cell (ignored by both terms).
  std::vector<ObservedCell> obs(4);
  obs[0].x_m = 1.0F;
  obs[0].probability = {0.0F, 1.0F, 0.0F, 0.0F};
  obs[1].x_m = 3.0F;
  obs[1].probability = {0.0F, 0.0F, 0.0F, 2.0F};  // normalised on intake
  obs[2].x_m = 2.0F;
  obs[2].height_m = 0.35F;
  obs[3].x_m = 1.0F;
  obs[3].height_m = 0.02F;
  // At x = 0.5 every label is right and the occupied cell is on the box.
  const WeightTerms right = f->weight_at(Pose2{0.5F, 0.5F, 0.0F}, obs);
  CHECK(right.terrain_cells == 2);
  CHECK(right.occupied_cells == 1);
  CHECK(right.terrain == Approx(0.7F));
  CHECK(right.height == Approx(1.0F));
  CHECK(right.weight == Approx(0.25F * 0.7F + 0.75F * 1.0F));
  // One cell to the left (x = -0.5): sand lands on grass (0.1), metal on the box's
  // concrete (0.1), the occupied cell on sand (free).
  const WeightTerms wrong = f->weight_at(Pose2{-0.5F, 0.5F, 0.0F}, obs);
  CHECK(wrong.terrain == Approx(0.1F));
  CHECK(wrong.height == Approx(0.0F));
  CHECK(wrong.weight == Approx(0.25F * 0.1F));
  // Off the map: no information, uniform 0.25 and unknown occupancy 0.5.
  const WeightTerms off = f->weight_at(Pose2{-20.0F, 0.5F, 0.0F}, obs);
  CHECK(off.terrain == Approx(0.25F));
  CHECK(off.height == Approx(0.5F));
  // Without occupied cells the weight is w_terrain alone (w_height has no cells).
  const std::vector<ObservedCell> labels_only(obs.begin(), obs.begin() + 2);
  CHECK(f->weight_at(Pose2{0.5F, 0.5F, 0.0F}, labels_only).weight == Approx(0.7F));
  // update() weighs particles as weight_at does.
  f->reset_gaussian(Pose2{0.5F, 0.5F, 0.0F}, 0.0F, 0.0F);
  REQUIRE(f->update(obs));
  CHECK(f->counts().updates == 1);
  CHECK(f->weights()[0] == Approx(1.0F / 2000.0F));  // all equal: still uniform after normalising
}

TEST_CASE("from a spread-out start the filter converges to the true pose and stays converged") {
  const site::Site s(true, true);
  const SavedMap m = s.saved_map();
  ParticleFilter f = make(m, 0.5F);
  const Walk w = walk(s, f);
  const std::size_t from = converged_from(w);
  float worst_m = 0.0F, worst_rad = 0.0F;
  for (std::size_t k = from; k < w.error_m.size(); ++k) {
    worst_m = std::max(worst_m, w.error_m[k]);
    worst_rad = std::max(worst_rad, w.error_rad[k]);
  }
  INFO("steps " << w.error_m.size() << ", converged from step " << from << ", worst error after " << worst_m
                << " m " << worst_rad << " rad, final error " << w.error_m.back() << " m "
                << w.error_rad.back() << " rad, final spread " << w.reports.back().std_x_m << " "
                << w.reports.back().std_y_m << " m " << w.reports.back().std_yaw_rad << " rad, ess "
                << w.reports.back().ess << ", resamples " << f.counts().resamples);
  CHECK(w.start.std_x_m > 1.0F);
  // Converged within the first 40 steps (10 m) and stayed so for the rest of the walk.
  CHECK(from < 40);
  CHECK(w.error_m.size() > 150);
  // The spread shrinks with it: the particles sit within a few decimetres.
  const LocalisationReport& end = w.reports.back();
  CHECK(end.std_x_m < 0.25F);
  CHECK(end.std_y_m < 0.25F);
  CHECK(end.std_yaw_rad < 0.15F);
  CHECK(end.std_x_m < 0.2F * w.start.std_x_m);
  CHECK(f.counts().resamples > 0);
  CHECK(f.counts().degenerate == 0);
}

TEST_CASE("a terrain map saved to bytes and read back localises the next run") {
  // The first run: the site mapped by the terrain map (5 cm cells, a 16 m window), its
  // points from above in 0.5 m blocks, each cell's material as one unit of class evidence.
  const site::Site s(true, true);
  mapping::TerrainMapConfig cfg;
  cfg.cell_m = 0.05F;
  cfg.cells = 320;
  mapping::TerrainMap tm(cfg);
  tm.move_to(Eigen::Vector3f(8.0F, 5.0F, 0.0F));
  PointCloud cloud;
  cloud.reserve(100);
  for (int bx = 0; bx < 32; ++bx) {
    for (int by = 0; by < 20; ++by) {
      cloud.clear();
      for (int i = 0; i < 10; ++i) {
        for (int j = 0; j < 10; ++j) {
          Point p{};
          p.x_m = (float(bx * 10 + i) + 0.5F) * 0.05F;
          p.y_m = (float(by * 10 + j) + 0.5F) * 0.05F;
          p.z_m = s.elevation_at(p.x_m, p.y_m);
          p.range_m = 0.8F;
          REQUIRE(cloud.push_back(p));
          std::array<float, 4> onehot{};
          onehot[std::size_t(s.material_at(p.x_m, p.y_m))] = 1.0F;
          tm.add_class_evidence(p.x_m, p.y_m, onehot, 1.0F, 0);
        }
      }
      mapping::ScanInput in;
      in.cloud = &cloud;
      in.sensor_origin_robot_m = Eigen::Vector3f(0.25F + 0.5F * float(bx), 0.25F + 0.5F * float(by), 0.8F);
      in.tilt_pivot_robot_m = in.sensor_origin_robot_m;  // the tilt's lever arm is the range
      tm.add_scan(in);
    }
  }
  const SavedMap saved = saved_map_from_terrain_map(tm, 0);
  const auto read = decode_saved_map(encode_saved_map(saved));
  REQUIRE(read);
  // The second run localises on what was read.
  ParticleFilter f = make(*read, 0.5F);
  // Every cell of the site observed; the filter's occupied cells are exactly the boxes'.
  std::size_t occupied = 0, observed = 0, truth = 0;
  for (std::size_t i = 0; i < read->cells(); ++i) {
    occupied += f.map_occupancy(i) == 1.0F ? 1U : 0U;
    observed += (read->flags[i] & kCellObserved) != 0 ? 1U : 0U;
  }
  const SavedMap direct = s.saved_map();
  for (std::size_t i = 0; i < direct.cells(); ++i) truth += direct.elevation_m[i] > 0.15F ? 1U : 0U;
  CHECK(observed == direct.cells());
  CHECK(truth > 1000);
  CHECK(occupied == truth);
  const Walk w = walk(s, f);
  INFO("converged from step " << converged_from(w) << " of " << w.error_m.size());
  CHECK(converged_from(w) < 40);
}

TEST_CASE("kappa 1 uses only the terrain, kappa 0 only the height") {
  SECTION("terrain alone disambiguates (flat site with patches)") {
    const site::Site s(true, false);
    const SavedMap m = s.saved_map();
    ParticleFilter terrain = make(m, 1.0F);
    const Walk wt = walk(s, terrain);
    INFO("kappa 1: converged from " << converged_from(wt) << " of " << wt.error_m.size());
    CHECK(converged_from(wt) < 60);
    ParticleFilter height = make(m, 0.0F);
    const Walk wh = walk(s, height);
    // No occupied cell is ever seen: no observation says anything, the cloud only spreads.
    CHECK(height.counts().no_information == wh.error_m.size());
    CHECK(height.counts().updates == 0);
    CHECK(converged_from(wh) == wh.error_m.size());
    CHECK(wh.reports.back().std_x_m > wh.start.std_x_m);
  }
  SECTION("height alone disambiguates (all grass with boxes)") {
    const site::Site s(false, true);
    const SavedMap m = s.saved_map();
    ParticleFilter height = make(m, 0.0F);
    const Walk wh = walk(s, height);
    INFO("kappa 0: converged from " << converged_from(wh) << " of " << wh.error_m.size());
    CHECK(converged_from(wh) < 100);
    ParticleFilter terrain = make(m, 1.0F);
    const Walk wt = walk(s, terrain);
    // Grass everywhere: the labels tell nothing, the boxes are not looked at.
    CHECK(converged_from(wt) == wt.error_m.size());
    CHECK(wt.reports.back().std_x_m + wt.reports.back().std_y_m > 0.5F);
  }
}

TEST_CASE("ESS is N after a reset and a resample, and falls with an informative update") {
  const site::Site s(true, true);
  ParticleFilter f = make(s.saved_map(), 0.5F);
  f.reset_uniform(1.0F, 1.0F, 15.0F, 9.0F);
  const LocalisationReport r0 = f.report();
  CHECK(r0.ess == Approx(2000.0F).epsilon(1e-3));
  CHECK(r0.ess_fraction == Approx(1.0F).epsilon(1e-3));
  CHECK(r0.std_x_m > 3.0F);
  std::mt19937 g(3);
  std::vector<ObservedCell> obs;
  s.observe(site::path()[10], g, obs);
  ParticleFilterConfig c;
  c.resample_ess_fraction = 0.0F;  // never resample: see the ESS the update left
  auto keep = ParticleFilter::create(s.saved_map(), c);
  REQUIRE(keep);
  keep->reset_uniform(1.0F, 1.0F, 15.0F, 9.0F);
  REQUIRE(keep->update(obs));
  const LocalisationReport r1 = keep->report();
  CHECK(r1.ess < 0.99F * 2000.0F);
  CHECK(r1.max_weight > 1.0F / 2000.0F);
  CHECK(keep->counts().resamples == 0);
  keep->resample();
  CHECK(keep->report().ess == Approx(2000.0F).epsilon(1e-3));
  CHECK(keep->counts().resamples == 1);
}

TEST_CASE("low-variance resampling copies each particle floor or ceil of N times its weight") {
  const site::Site s(true, true);
  ParticleFilterConfig c;
  c.resample_ess_fraction = 0.0F;  // resample only when asked
  c.particles = 500;
  auto f = ParticleFilter::create(s.saved_map(), c);
  REQUIRE(f);
  const Pose2 truth = site::path()[20];
  f->reset_gaussian(truth, 0.5F, 0.3F);
  std::mt19937 g(5);
  std::vector<ObservedCell> obs;
  s.observe(truth, g, obs);
  REQUIRE(f->update(obs));
  REQUIRE(f->update(obs));  // uneven weights
  const std::vector<float> x(f->x_m().begin(), f->x_m().end()), y(f->y_m().begin(), f->y_m().end());
  const std::vector<float> w(f->weights().begin(), f->weights().end());
  f->resample();
  const double n = double(f->size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::size_t copies = 0;
    for (std::size_t k = 0; k < f->size(); ++k)
      copies += f->x_m()[k] == x[i] && f->y_m()[k] == y[i] ? 1U : 0U;
    // Systematic resampling's property: floor(N w) or ceil(N w) copies (1e-3 for rounding).
    const double expected = n * double(w[i]);
    INFO("particle " << i << ": weight " << w[i] << ", " << copies << " copies");
    REQUIRE(double(copies) > std::floor(expected - 1e-3) - 0.5);
    REQUIRE(double(copies) < std::ceil(expected + 1e-3) + 0.5);
    kept += copies > 0 ? 1U : 0U;
  }
  CHECK(kept < x.size());  // the update made some weights small enough to drop
  CHECK(kept > 10);
  for (const float v : f->weights()) REQUIRE(v == Approx(1.0F / 500.0F));
}

TEST_CASE("the same seed gives the same particles; another seed other ones") {
  const site::Site s(true, true);
  const SavedMap m = s.saved_map();
  ParticleFilter a = make(m, 0.5F, 11), b = make(m, 0.5F, 11), c = make(m, 0.5F, 12);
  const Walk wa = walk(s, a), wb = walk(s, b), wc = walk(s, c);
  REQUIRE(a.size() == b.size());
  bool same = true, differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = same && a.x_m()[i] == b.x_m()[i] && a.y_m()[i] == b.y_m()[i] && a.yaw_rad()[i] == b.yaw_rad()[i] &&
           a.weights()[i] == b.weights()[i];
    differ = differ || a.x_m()[i] != c.x_m()[i];
  }
  CHECK(same);
  CHECK(differ);
  CHECK(wa.reports.back().mean.x_m == wb.reports.back().mean.x_m);
}

TEST_CASE("predict, update, resample, the resets and report allocate nothing") {
  const site::Site s(true, true);
  ParticleFilter f = make(s.saved_map(), 0.5F);
  std::mt19937 g(9);
  std::vector<ObservedCell> obs;
  obs.reserve(256);
  const auto truth = site::path();
  s.observe(truth[1], g, obs);
  const OdometryIncrement u = site::odometry(truth[0], truth[1], g);
  test::AllocationCounter counter;
  f.reset_gaussian(truth[0], 1.0F, 0.3F);
  f.reset_uniform(0.0F, 0.0F, 16.0F, 10.0F);
  for (int k = 0; k < 5; ++k) {
    f.predict(u);
    REQUIRE(f.update(obs));
    f.resample();
    (void)f.report();
    (void)f.weight_at(truth[1], obs);
  }
  CHECK(counter.allocations() == 0);
}

TEST_CASE("bad configurations and oversized observations are refused") {
  const site::Site s(true, false);
  const SavedMap m = s.saved_map();
  ParticleFilterConfig c;
  c.kappa = 1.5F;
  auto bad = ParticleFilter::create(m, c);
  REQUIRE_FALSE(bad);
  CHECK(bad.error().message.find("kappa") != std::string::npos);
  c = {};
  c.particles = 0;
  CHECK_FALSE(ParticleFilter::create(m, c));
  SavedMap broken = m;
  broken.variance_m2[0] = -1.0F;
  const auto nomap = ParticleFilter::create(broken, {});
  REQUIRE_FALSE(nomap);
  CHECK(nomap.error().message.find("saved map") != std::string::npos);

  c = {};
  c.max_observation_cells = 10;
  auto f = ParticleFilter::create(m, c);
  REQUIRE(f);
  const std::vector<ObservedCell> many(11);
  const auto r = f->update(many);
  REQUIRE_FALSE(r);
  CHECK(r.error() == Error::capacity_exceeded);
  CHECK(f->counts().too_large == 1);
  // Cells without a label or height carry no information: nothing changes.
  const std::vector<ObservedCell> empty(5);
  REQUIRE(f->update(empty));
  CHECK(f->counts().no_information == 1);
  CHECK(f->counts().updates == 0);
}

TEST_CASE("an odometry increment from two poses is the motion in the first pose's frame") {
  Eigen::Isometry3f a = Eigen::Isometry3f::Identity(), b = Eigen::Isometry3f::Identity();
  a.translate(Eigen::Vector3f(1.0F, 2.0F, 0.3F));
  a.rotate(Eigen::AngleAxisf(std::numbers::pi_v<float> / 2.0F, Eigen::Vector3f::UnitZ()));
  b = a;
  b.translate(Eigen::Vector3f(0.5F, 0.1F, 0.0F));
  b.rotate(Eigen::AngleAxisf(0.2F, Eigen::Vector3f::UnitZ()));
  const OdometryIncrement u = OdometryIncrement::between(a, b);
  CHECK(u.dx_m == Approx(0.5F));
  CHECK(u.dy_m == Approx(0.1F));
  CHECK(u.dyaw_rad == Approx(0.2F));
}

TEST_CASE("convergence over 20 seeds of odometry, classifier noise and particles", "[.][robustness]") {
  const site::Site s(true, true);
  const SavedMap m = s.saved_map();
  int converged = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    ParticleFilter f = make(m, 0.5F, seed);
    const Walk w = walk(s, f, 100 + seed);
    const std::size_t from = converged_from(w);
    WARN("seed " << seed << ": converged from step " << from << " of " << w.error_m.size());
    converged += from < 40 ? 1 : 0;
  }
  WARN(converged << " of 20 converged within 40 steps and stayed so");
  CHECK(converged >= 18);
  int global = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    ParticleFilter f = make(m, 0.5F, seed);
    const Walk w = walk(s, f, 100 + seed, true);
    const std::size_t from = converged_from(w);
    WARN("global, seed " << seed << ": converged from step " << from << " of " << w.error_m.size());
    global += from < w.error_m.size() ? 1 : 0;
  }
  WARN(global << " of 20 global starts converged (at any step) and stayed so");
}

TEST_CASE("a weight exponent k weighs an observation in as k updates with it would") {
  const site::Site s(true, true);
  std::mt19937 g(11);
  std::vector<ObservedCell> obs;
  const auto truth = site::path();
  s.observe(truth[3], g, obs);
  ParticleFilterConfig c;
  c.resample_ess_fraction = 0.0F;  // never resample: compare the weights themselves
  ParticleFilterConfig c3 = c;
  c3.weight_exponent = 3.0F;
  auto once = ParticleFilter::create(s.saved_map(), c3);
  auto thrice = ParticleFilter::create(s.saved_map(), c);
  REQUIRE(once);
  REQUIRE(thrice);
  once->reset_gaussian(truth[3], 1.0F, 0.3F);
  thrice->reset_gaussian(truth[3], 1.0F, 0.3F);  // the same seed: the same particles
  REQUIRE(once->update(obs));
  for (int k = 0; k < 3; ++k) REQUIRE(thrice->update(obs));
  float largest = 0.0F;
  for (std::size_t i = 0; i < once->size(); ++i) {
    REQUIRE(once->x_m()[i] == thrice->x_m()[i]);
    largest = std::max(largest, std::abs(once->weights()[i] - thrice->weights()[i]) / thrice->weights()[i]);
  }
  CHECK(largest < 1e-3F);
  CHECK(once->report().ess < 0.9F * float(once->size()));  // the observation did tell particles apart

  for (const float bad : {0.0F, -1.0F, 2000.0F, std::numeric_limits<float>::quiet_NaN()}) {
    ParticleFilterConfig b;
    b.weight_exponent = bad;
    const auto f = ParticleFilter::create(s.saved_map(), b);
    REQUIRE_FALSE(f);
    CHECK(f.error().message.find("weight_exponent") != std::string::npos);
  }
}
