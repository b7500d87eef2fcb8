#include <catch2/catch.hpp>

#include <cmath>

#include "alloc_counter.hpp"
#include "footing/mapping/map_readout.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "map_fixture.hpp"

using namespace footing;
using namespace footing::mapping;
using namespace footing::mapping::test;

namespace {

constexpr Nanoseconds kScan_ns = 25 * kNsPerMs;  // UTM-30LX: 40 scans a second

float kerb(float x, float) {
  return x >= 1.5F ? 0.12F : 0.0F;
}

// Scans the rectangle `scans` times (one scan each), the robot standing at the origin.
void survey(TerrainMap& map, SurfaceScanner& s, const std::function<float(float, float)>& f, float x0,
            float x1, float y0, float y1, int scans, float spacing_m = 0.01F) {
  for (int k = 0; k < scans; ++k) {
    s.scan(map.config(), f, x0, x1, y0, y1, spacing_m, k * kScan_ns);
    map.add_scan(s.input());
  }
}

}  // namespace

TEST_CASE("the noise model: sensor, tilt and pose terms") {
  const LaserNoiseModel noise;
  PointGeometry g;
  g.sensor_origin_m = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  g.tilt_axis = Eigen::Vector3f::UnitY();
  g.tilt_pivot_m = g.sensor_origin_m;
  g.robot_origin_m = Eigen::Vector3f::Zero();
  // Straight down: only the beam sigma (the tilt lever arm is vertical: no z change).
  g.point_m = Eigen::Vector3f(0.0F, 0.0F, 0.0F);
  CHECK(point_height_variance(noise, {}, g) == Approx(0.018 * 0.018).epsilon(1e-4));
  // Level beam at 2 m: only the lateral sigma 0.0015 + 0.0006 * 2, plus the tilt's
  // 2 m lever arm.
  g.point_m = Eigen::Vector3f(2.0F, 0.0F, 1.0F);
  const double lat = 0.0015 + 0.0006 * 2.0;
  const double tilt = 2.0 * 0.0035;
  CHECK(point_height_variance(noise, {}, g) == Approx(lat * lat + tilt * tilt).epsilon(1e-4));
  // A pitch sigma of 0.01 rad adds (0.01 * x)^2.
  Eigen::Matrix<float, 6, 6> c6 = Eigen::Matrix<float, 6, 6>::Zero();
  c6(4, 4) = 1e-4F;
  CHECK(point_height_variance(noise, PoseHeightCovariance::from_6x6(c6), g) ==
        Approx(lat * lat + tilt * tilt + 4e-4).epsilon(1e-4));
}

TEST_CASE("height fusion on a noisy flat plane converges with the Kalman variance") {
  TerrainMapConfig cfg;
  cfg.min_variance_m2 = 1e-12F;  // the default 1 mm floor would hide the Kalman variance
  TerrainMap map(cfg);
  SurfaceScanner s;
  map.move_to(Eigen::Vector3f::Zero());
  const int scans = 8;
  survey(map, s, flat, 1.0F, 1.2F, -0.1F, 0.1F, scans);
  CHECK(map.counts().rejected_above + map.counts().rejected_below + map.counts().replaced_above == 0);
  // Every cell: variance = 1 / sum(1 / sigma_i^2) of the points it got, and the height
  // within 3 of its sigmas of the truth.
  int cells = 0;
  for (int ix = 0; ix < 4; ++ix) {
    for (int iy = 0; iy < 4; ++iy) {
      const float x = 1.02F + 0.04F * float(ix), y = -0.06F + 0.04F * float(iy);  // cell centres
      const CellView c = map.at(x, y, 0);
      REQUIRE(c.observed);
      const float sig = s.sigma(map.config(), x, y, 0.0F);
      // 4 x 4 points a scan in a 4 cm cell at 1 cm spacing, of nearly equal sigma.
      const double expected = double(sig) * double(sig) / double(c.observations);
      CHECK(c.observations == 16U * scans);
      CHECK(c.variance_m2 == Approx(expected).epsilon(0.05));
      CHECK(std::abs(c.elevation_m) <= 3.0F * std::sqrt(c.variance_m2));
      ++cells;
    }
  }
  CHECK(cells == 16);
}

TEST_CASE("the gate: outliers are counted and do not move a settled cell") {
  TerrainMap map;
  SurfaceScanner s;
  map.move_to(Eigen::Vector3f::Zero());
  survey(map, s, flat, 1.0F, 1.2F, -0.1F, 0.1F, 4);
  const float before = map.at(1.1F, 0.0F, 0).elevation_m;
  const float var_before = map.at(1.1F, 0.0F, 0).variance_m2;

  auto one_point_scan = [&](std::initializer_list<std::array<float, 3>> pts) {
    s.cloud.clear();
    for (const auto& p : pts) {
      Point q;
      q.x_m = p[0];
      q.y_m = p[1];
      q.z_m = p[2];
      s.cloud.push_back(q);
    }
    s.labels.clear();
    s.confidence.clear();
    map.add_scan(s.input());
  };
  one_point_scan({{1.1F, 0.0F, 0.5F}});  // a spike far above an older estimate
  CHECK(map.counts().rejected_above == 1);
  CHECK(map.at(1.1F, 0.0F, 0).elevation_m == before);
  CHECK(map.at(1.1F, 0.0F, 0).variance_m2 > var_before);  // less sure: a real change gets in
  one_point_scan({{1.1F, 0.0F, -0.5F}});
  CHECK(map.counts().rejected_below == 1);
  CHECK(map.at(1.1F, 0.0F, 0).elevation_m == before);

  // Within one scan, an empty cell hit low then high then low: the top wins.
  one_point_scan({{2.0F, 0.0F, 0.0F}, {2.0F, 0.0F, 0.3F}, {2.0F, 0.0F, 0.0F}});
  CHECK(map.counts().replaced_above == 1);
  CHECK(map.counts().ignored_below == 1);
  CHECK(map.at(2.0F, 0.0F, 0).elevation_m == Approx(0.3F));

  // A label outside TerrainClass (a corrupt input) is counted; the height still counts.
  s.cloud.clear();
  Point q;
  q.x_m = 2.5F;
  s.cloud.push_back(q);
  s.labels.assign(1, static_cast<TerrainClass>(9));
  s.confidence.assign(1, 1.0F);
  map.add_scan(s.input());
  CHECK(map.counts().invalid_label == 1);
  CHECK(map.at(2.5F, 0.0F, 0).observed);
  CHECK(map.at(2.5F, 0.0F, 0).evidence == std::array<float, 4>{});

  const auto nan = std::numeric_limits<float>::quiet_NaN();
  one_point_scan({{nan, 0.0F, 0.0F}, {50.0F, 0.0F, 0.0F}});
  CHECK(map.counts().invalid == 1);
  CHECK(map.counts().out_of_window == 1);
}

TEST_CASE("a persistent change gets through the gate after a few points") {
  TerrainMap map;
  SurfaceScanner s;
  map.move_to(Eigen::Vector3f::Zero());
  survey(map, s, flat, 1.0F, 1.2F, -0.1F, 0.1F, 4);
  // A 10 cm box put down on the patch: within a few scans the cells read its top.
  survey(
      map, s, [](float, float) { return 0.10F; }, 1.0F, 1.2F, -0.1F, 0.1F, 6);
  CHECK(map.at(1.1F, 0.0F, 0).elevation_m == Approx(0.10F).margin(0.01F));
  CHECK(map.counts().rejected_above > 0);
}

TEST_CASE("a 12 cm kerb gives a 12 cm step: rough or obstacle by the robot's ability") {
  for (const float max_step_m : {0.15F, 0.10F}) {
    TerrainMapConfig cfg;
    cfg.ability.max_step_m = max_step_m;
    TerrainMap map(cfg);
    SurfaceScanner s;
    map.move_to(Eigen::Vector3f::Zero());
    survey(map, s, kerb, 0.6F, 2.4F, -0.5F, 0.5F, 3);
    map.update_geometry();
    const CellView edge = map.at(1.49F, 0.0F, 0);
    CHECK(edge.step_m == Approx(0.12F).margin(0.02F));
    const Negotiability expected = max_step_m > 0.12F ? Negotiability::rough : Negotiability::obstacle;
    CHECK(edge.negotiability == expected);
    CHECK(map.at(1.51F, 0.0F, 0).negotiability == expected);
    // Away from the edge both levels are free.
    CHECK(map.at(1.0F, 0.0F, 0).negotiability == Negotiability::free);
    CHECK(map.at(2.0F, 0.0F, 0).negotiability == Negotiability::free);
    CHECK(map.at(2.0F, 0.0F, 0).slope_rad < 0.05F);

    // Read-outs: the robot at x = 0.6 (hips at 0.75): the kerb 0.75 m ahead of the hips,
    // in the far band [0.6, 1.0).
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.translation() = Eigen::Vector3f(0.6F, 0.0F, 0.0F);
    const ZoneLayout layout;
    const ShapeZones z = shape_zones(map, pose, layout, {}, 0);
    CHECK(z.zone[2][0].step_up_m == Approx(0.12F).margin(0.02F));
    CHECK(z.zone[2][1].step_up_m == Approx(0.12F).margin(0.02F));
    CHECK(z.zone[2][0].negotiability == expected);
    CHECK(z.zone[0][0].step_up_m < 0.02F);
    CHECK(z.zone[0][0].negotiability == Negotiability::free);
    const HazardAhead h = nearest_hazard(map, pose, layout, {});
    if (expected == Negotiability::obstacle) {
      REQUIRE(h.found);
      CHECK(h.kind == Negotiability::obstacle);
      CHECK(h.distance_m == Approx(0.75F - cfg.shape_radius_m).margin(0.06F));
    } else {
      CHECK_FALSE(h.found);
    }
  }
}

TEST_CASE("a hole makes a gap, seen bottom or not; a narrow slot does not") {
  struct Case {
    float width_m;
    float bottom_m;  // kNoReturn: the laser never sees the bottom
    bool gap;
  };
  for (const Case c :
       {Case{0.20F, kNoReturn, true}, Case{0.20F, -0.30F, true}, Case{0.06F, kNoReturn, false}}) {
    // The mechanism at a 0.10 m gap limit (the robot's default, 0.25 m, would make the
    // 0.20 m hole a stepped-across one): wider closed holes are gaps, narrower are not.
    TerrainMapConfig config;
    config.ability.max_gap_m = 0.10F;
    TerrainMap map(config);
    SurfaceScanner s;
    map.move_to(Eigen::Vector3f::Zero());
    auto hole = [&](float x, float y) {
      return (x >= 1.5F && x < 1.5F + c.width_m && std::abs(y) < 0.2F) ? c.bottom_m : 0.0F;
    };
    survey(map, s, hole, 0.6F, 2.4F, -0.5F, 0.5F, 3);
    map.update_geometry();
    const Negotiability mid = map.negotiability_at(1.5F + c.width_m / 2, 0.0F);
    if (c.gap) {
      CHECK(mid == Negotiability::gap);
      Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
      pose.translation() = Eigen::Vector3f(0.6F, 0.0F, 0.0F);
      const HazardAhead h = nearest_hazard(map, pose, ZoneLayout{}, {});
      REQUIRE(h.found);
      CHECK(h.distance_m < 0.8F);
    } else {
      CHECK(mid != Negotiability::gap);
      CHECK(mid != Negotiability::free);  // unknown: never free
    }
    CHECK(map.negotiability_at(1.0F, 0.0F) == Negotiability::free);
  }
}

TEST_CASE("unknown cells are never free, and walking makes old cells unknown") {
  TerrainMap map;
  SurfaceScanner s;
  map.move_to(Eigen::Vector3f::Zero());
  map.update_geometry();
  CHECK(map.negotiability_at(1.0F, 0.0F) == Negotiability::unknown);
  survey(map, s, flat, 1.0F, 1.4F, -0.2F, 0.2F, 2);
  map.update_geometry();
  int free = 0;
  for (float x = -3.9F; x < 3.9F; x += 0.04F)
    for (float y = -3.9F; y < 3.9F; y += 0.04F) {
      const CellView c = map.at(x, y, 0);
      if (c.negotiability == Negotiability::free) {
        ++free;
        CHECK(c.observed);
      }
    }
  CHECK(free > 0);
  CHECK(map.negotiability_at(1.2F, 0.0F) == Negotiability::free);
  // 10 m of walking back and forth inside the window: the cells' variance grows by
  // 1e-4 m^2 a metre, past max_sigma 0.03 m, so they are no longer known.
  for (int k = 0; k < 20; ++k) map.move_to(Eigen::Vector3f(k % 2 == 0 ? 0.5F : 0.0F, 0.0F, 0.0F));
  CHECK(map.at(1.2F, 0.0F, 0).variance_m2 > 9e-4F);
  map.update_geometry();
  CHECK(map.negotiability_at(1.2F, 0.0F) == Negotiability::unknown);
}

TEST_CASE("the window rolls: cells that stay keep their layers, cells that leave are forgotten") {
  TerrainMap map;  // 200 x 4 cm: the window spans the robot +- 4 m
  SurfaceScanner s;
  map.move_to(Eigen::Vector3f::Zero());
  survey(map, s, flat, 0.6F, 1.0F, -0.2F, 0.2F, 2);
  const CellView before = map.at(0.8F, 0.0F, 0);
  REQUIRE(before.observed);
  map.move_to(Eigen::Vector3f(2.0F, 1.0F, 0.0F));  // still inside
  const CellView kept = map.at(0.8F, 0.0F, 0);
  CHECK(kept.observed);
  CHECK(kept.elevation_m == before.elevation_m);
  CHECK(kept.observations == before.observations);
  CHECK(map.counts().window_moves == 1);
  map.move_to(Eigen::Vector3f(5.5F, 1.0F, 0.0F));  // the patch left the window
  CHECK_FALSE(map.at(0.8F, 0.0F, 0).in_window);
  map.move_to(Eigen::Vector3f(0.0F, 0.0F, 0.0F));  // back: the cells are there again, empty
  CHECK(map.at(0.8F, 0.0F, 0).in_window);
  CHECK_FALSE(map.at(0.8F, 0.0F, 0).observed);
}

TEST_CASE("scans, geometry and the CRF allocate nothing after construction") {
  TerrainMap map;
  SurfaceScanner s;
  map.move_to(Eigen::Vector3f::Zero());
  s.scan(map.config(), kerb, 0.6F, 2.4F, -0.5F, 0.5F, 0.02F, 0,
         [](float x, float) { return x < 1.5F ? TerrainClass::concrete : TerrainClass::grass; });
  const ScanInput in = s.input();
  footing::test::AllocationCounter counter;
  map.add_scan(in);
  map.move_to(Eigen::Vector3f(0.3F, 0.1F, 0.0F));
  map.update_geometry();
  (void)map.spatial_step(kScan_ns);
  (void)shape_zones(map, Eigen::Isometry3f::Identity(), ZoneLayout{}, {}, kScan_ns);
  (void)nearest_hazard(map, Eigen::Isometry3f::Identity(), ZoneLayout{}, {});
  CHECK(counter.allocations() == 0);
}

TEST_CASE("the memory of a 200 x 200 map is within 8 MB") {
  const TerrainMap map;
  CHECK(map.memory_bytes() <= 8U * 1024U * 1024U);
  CHECK(map.memory_bytes() > 200U * 200U * 40U);  // every layer is counted
}
