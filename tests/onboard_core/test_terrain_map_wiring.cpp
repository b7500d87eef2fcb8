// The terrain map inside the on-board pipeline: a tilted laser 0.4 m above flat ground (or
// ground with a kerb ahead) nods over the strip ahead of a standing robot; the shape
// messages on the "bus" (a recording FrameSink) must carry the step, the hazard, free
// ground, unknown where nothing was seen; the map is the same bit for bit on a second
// identical run, and after start the scan path allocates nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/core/clock.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/intensity/model.hpp"
#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/tilt/tilt_model.hpp"

using namespace footing;
using footing::onboard_core::TerrainPipeline;
using footing::onboard_core::TerrainPipelineConfig;

namespace {

constexpr std::uint16_t kBase = loco::kDefaultBaseId;
constexpr float kConcrete = 2000.0F;
constexpr Nanoseconds kScanPeriod = 25 * kNsPerMs;
constexpr Nanoseconds kTiltPeriod = 8 * kNsPerS;  // slow: scan lines ~2 cm apart at 1 m
constexpr float kLaserHeight_m = 0.4F;
constexpr int kSteps = 481;           // over +-kHalfFan_rad
constexpr float kHalfFan_rad = 0.6F;  // wide enough for the zones' 0.25 m half width at 0.15 m ahead

intensity::IntensityModel concrete_model() {
  intensity::IntensityModel m;
  m.range_lo_m = 0.0;
  m.bin_m = 0.1;
  m.bin_count = 50;
  for (const auto& [name, mean] : {std::pair{"concrete", 2000.0}, std::pair{"grass", 500.0}}) {
    intensity::MaterialModel mat;
    mat.name = name;
    mat.terrain = intensity::terrain_for_material_name(name);
    mat.bins.resize(m.bin_count);
    for (auto& b : mat.bins) {
      b.valid = true;
      b.n_own = b.n_fit = 1000;
      b.mean = mean;
      b.stddev = 100.0;
      b.dist = intensity::Distribution{intensity::Family::normal, mean, 100.0};
      b.ks = 0.01;
    }
    m.materials.push_back(mat);
  }
  return m;
}

geometry::CameraModel tiny_camera() {
  geometry::CameraIntrinsics in;
  in.width_px = 32;
  in.height_px = 24;
  in.fx_px = in.fy_px = 10.0;
  in.cx_px = 15.5;
  in.cy_px = 11.5;
  auto cam = geometry::CameraModel::create(in);
  REQUIRE(cam.has_value());
  return *cam;
}

TerrainPipelineConfig map_config() {
  TerrainPipelineConfig c;
  // The tilt base 0.4 m above the robot origin (on the ground); the scan plane pitched
  // down 0.10..1.25 rad: the ground from 0.15 m to 4 m ahead (a 0.25 m kerb's top at
  // 0.95 m is seen only below 0.157 rad).
  c.laser_mount.robot_from_tilt_base = Eigen::Isometry3f::Identity();
  c.laser_mount.robot_from_tilt_base.translation() = Eigen::Vector3f(0.0F, 0.0F, kLaserHeight_m);
  c.tilt.min_angle_rad = 0.10;
  c.tilt.max_angle_rad = 1.25;
  c.tilt.period_ns = kTiltPeriod;
  c.tilt.index_phase = 0.05;
  c.streaming.max_points_per_line = footing::kUtm30lxStepCount;
  c.camera_enabled = false;  // laser-only labels: the map's class evidence with confidences
  c.zones_period_ns = 50 * kNsPerMs;
  c.status_period_ns = 100 * kNsPerMs;
  return c;
}

// The ground: z = 0, and z = kerb_m for x >= kerb_x_m (a kerb across the path).
struct Ground {
  float kerb_x_m = 1.0F;
  float kerb_m = 0.0F;
  bool right_side_blind = false;  // no returns right of the axis (nothing seen there)
};

// Range along a ray from o in direction d (d.z < 0) to the ground; nullopt if it misses.
std::optional<float> cast(const Ground& g, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  if (d.z() >= 0.0F || d.x() <= 0.0F) return std::nullopt;
  const float t0 = -o.z() / d.z();  // the z = 0 plane
  if (o.x() + t0 * d.x() < g.kerb_x_m || g.kerb_m <= 0.0F) return t0;
  const float t_face = (g.kerb_x_m - o.x()) / d.x();
  if (o.z() + t_face * d.z() <= g.kerb_m) return t_face;  // the riser
  return (g.kerb_m - o.z()) / d.z();                      // the kerb's top
}

class RecordingSink final : public onboard_core::FrameSink {
 public:
  RecordingSink() { frames.reserve(1 << 16); }
  Status send(const loco::TxFrame& frame) noexcept override {
    if (frames.size() == frames.capacity()) return fail(Error::capacity_exceeded);
    frames.push_back(frame);
    return ok();
  }
  std::vector<loco::TxFrame> frames;
};

template <typename Msg>
std::optional<Msg> last_of(const RecordingSink& sink, loco::MessageKind kind) {
  const auto id = static_cast<std::uint16_t>(kBase + loco::info(kind).id_offset);
  for (auto it = sink.frames.rbegin(); it != sink.frames.rend(); ++it) {
    if (it->id != id) continue;
    Msg m;
    REQUIRE(loco::decode(it->data, it->len, m) == loco::DecodeStatus::ok);
    return m;
  }
  return std::nullopt;
}

std::optional<loco::TerrainShape> find_shape(const RecordingSink& sink, loco::Band band) {
  const auto id = static_cast<std::uint16_t>(kBase + loco::info(loco::shape_kind(band)).id_offset);
  for (auto it = sink.frames.rbegin(); it != sink.frames.rend(); ++it) {
    if (it->id != id) continue;
    loco::TerrainShape m;
    REQUIRE(loco::decode(it->data, it->len, band, m) == loco::DecodeStatus::ok);
    return m;
  }
  return std::nullopt;
}

loco::TerrainShape last_shape(const RecordingSink& sink, loco::Band band) {
  auto m = find_shape(sink, band);
  REQUIRE(m.has_value());
  CHECK(m->band == band);
  return *m;
}

loco::TerrainHazard last_hazard(const RecordingSink& sink) {
  auto m = last_of<loco::TerrainHazard>(sink, loco::MessageKind::terrain_hazard);
  REQUIRE(m.has_value());
  return *m;
}

// footingd's loop on a simulated clock: an index event once a nod, a scan every 25 ms
// (then the zones at once), a poll every 5 ms.
struct MapRig {
  explicit MapRig(Ground g, TerrainPipelineConfig c = map_config())
      : ground(g),
        config(c),
        model(concrete_model()),
        classifier(model),
        camera(tiny_camera()),
        tilt(c.tilt),
        pipeline(c, camera, classifier, nullptr) {
    scan.steps.reserve(footing::kUtm30lxStepCount);
  }

  void fill_scan(Nanoseconds stamp_ns) {
    scan.host_stamp_ns = stamp_ns;
    scan.step_period_ns = 17'361;
    scan.steps.clear();
    const Nanoseconds t_last = scan.step_stamp_ns(kSteps - 1);
    const auto a0 = tilt.angle_at(stamp_ns), a1 = tilt.angle_at(t_last);
    const Eigen::Vector3f origin(0.0F, 0.0F, kLaserHeight_m);
    for (int i = 0; i < kSteps; ++i) {
      LaserStep s;
      s.step = static_cast<std::uint16_t>(i);
      s.angle_rad = -kHalfFan_rad + 2.0F * kHalfFan_rad * static_cast<float>(i) / (kSteps - 1);
      s.intensity = kConcrete;
      s.range_m = std::numeric_limits<float>::quiet_NaN();
      s.error_code = 1;  // no return unless the ray hits the ground
      if (a0 && a1) {
        // The tilt the pipeline will use: linear between the first and the last step.
        const float f = static_cast<float>(i) / (kSteps - 1);
        const float tilt_rad = *a0 + f * (*a1 - *a0);
        const Eigen::Vector3f d = Eigen::AngleAxisf(tilt_rad, Eigen::Vector3f::UnitY()) *
                                  Eigen::Vector3f(std::cos(s.angle_rad), std::sin(s.angle_rad), 0.0F);
        const bool blind = ground.right_side_blind && d.y() < 0.0F;
        if (const auto r = cast(ground, origin, d); r && !blind && *r < 10.0F) {
          s.range_m = *r;
          s.error_code = 0;
        }
      }
      scan.steps.push_back(s);
    }
    ++scan.scan_index;
  }

  void run(Nanoseconds duration_ns) {
    const Nanoseconds end = clock.now_ns() + duration_ns;
    while (clock.now_ns() < end) {
      clock.advance_ns(5 * kNsPerMs);
      const Nanoseconds now = clock.now_ns();
      if (now >= next_index_ns) {
        pipeline.on_index_event(now);
        tilt.add_index(now);
        next_index_ns = now + kTiltPeriod;
      }
      if (now >= next_scan_ns) {
        fill_scan(now);
        (void)pipeline.on_scan(scan);
        pipeline.poll(now, sink, /*zones_now=*/true);
        next_scan_ns = now + kScanPeriod;
      }
      pipeline.poll(now, sink);
    }
  }

  Ground ground;
  TerrainPipelineConfig config;
  SimClock clock{10 * kNsPerS};
  intensity::IntensityModel model;
  intensity::Classifier classifier;
  geometry::CameraModel camera;
  tilt::TiltModel tilt;
  TerrainPipeline pipeline;
  RecordingSink sink;
  LaserScan scan;
  Nanoseconds next_index_ns = 0, next_scan_ns = 0;
};

constexpr Nanoseconds kOneNod = kTiltPeriod + kNsPerS;

}  // namespace

TEST_CASE("map: before any scan the shape is unknown and the hazard not searched", "[terrain_map_wiring]") {
  MapRig rig(Ground{});
  RecordingSink sink;
  rig.pipeline.poll(rig.clock.now_ns(), sink, /*zones_now=*/true);
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) {
    const auto s = last_shape(sink, static_cast<loco::Band>(b));
    for (const auto& z : s.zone) {
      CHECK(z.negotiability == loco::Negotiability::unknown);
      CHECK(z.step_up_mm == loco::kStepUnknown_mm);
      CHECK(z.step_down_mm == loco::kStepUnknown_mm);
      CHECK(z.slope_deg == loco::kSlopeUnknown_deg);
    }
  }
  CHECK(last_hazard(sink).kind == loco::HazardKind::unknown);
}

TEST_CASE("map: flat ground is free with no step and no hazard within the searched range",
          "[terrain_map_wiring]") {
  MapRig rig(Ground{});
  rig.run(kOneNod);
  const auto& c = rig.pipeline.counters();
  CHECK(c.map_scans > 300);
  CHECK(c.map_updates > 80);         // every 100 ms of the 9 s
  CHECK(c.map_spatial_steps >= 17);  // every 500 ms
  CHECK(c.map_spatial_steps <= 19);
  CHECK(c.messages_rejected == 0);
  CHECK(rig.pipeline.terrain_map().counts().fused > 1000);
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) {
    const auto s = last_shape(rig.sink, static_cast<loco::Band>(b));
    for (const auto& z : s.zone) {
      INFO("band " << int(b));
      CHECK(z.negotiability == loco::Negotiability::free);
      CHECK(z.step_up_mm <= 30);
      CHECK(z.step_down_mm <= 30);
      CHECK(z.slope_deg <= 3);
    }
  }
  const auto h = last_hazard(rig.sink);
  CHECK(h.kind == loco::HazardKind::none);
  CHECK(h.distance_mm == loco::kHazardNoDistance_mm);
  CHECK(h.search_range_mm >= 600);  // the selector's lookahead is known: no crawl
}

TEST_CASE("map: a climbable kerb ahead is a step in its band, flat ground before it",
          "[terrain_map_wiring]") {
  // 0.10 m kerb at x = 0.95 m: 0.80 m ahead of the front hips (x = 0.15), the far band.
  MapRig rig(Ground{0.95F, 0.10F});
  rig.run(kOneNod);
  const auto near = last_shape(rig.sink, loco::Band::near);
  for (const auto& z : near.zone) {
    CHECK(z.negotiability == loco::Negotiability::free);
    CHECK(z.step_up_mm <= 30);
  }
  const auto far = last_shape(rig.sink, loco::Band::far);
  for (const auto& z : far.zone) {
    CHECK(z.step_up_mm >= 80);  // the kerb's 100 mm, to the map's resolution
    CHECK(z.step_up_mm <= 120);
    CHECK(z.step_down_mm <= 30);
    // 0.10 m: above the free score's 8 cm, below the 0.16 m the high step climbs.
    CHECK(z.negotiability == loco::Negotiability::rough);
  }
  // Not an obstacle: no hazard up to where the map has seen.
  const auto h = last_hazard(rig.sink);
  CHECK(h.kind == loco::HazardKind::none);
}

TEST_CASE("map: a kerb the robot cannot climb is an obstacle in the hazard message at its distance",
          "[terrain_map_wiring]") {
  // 0.25 m at x = 0.95 m: 0.80 m ahead of the hips.
  MapRig rig(Ground{0.95F, 0.25F});
  rig.run(kOneNod);
  const auto h = last_hazard(rig.sink);
  for (float x = 0.6F; x < 1.3F; x += 0.04F) {
    const auto c = rig.pipeline.terrain_map().at(x, 0.0F, rig.clock.now_ns());
    UNSCOPED_INFO("x " << x << " obs " << c.observed << " z " << c.elevation_m << " var " << c.variance_m2
                       << " step " << c.step_m << " neg " << int(c.negotiability));
  }
  UNSCOPED_INFO("dist " << h.distance_mm << " searched " << h.search_range_mm);
  REQUIRE(h.kind == loco::HazardKind::obstacle);
  // The step's neighbourhood (0.10 m) marks cells before the edge as obstacles too.
  CHECK(h.distance_mm >= 600);
  CHECK(h.distance_mm <= 820);
  const auto far = last_shape(rig.sink, loco::Band::far);
  for (const auto& z : far.zone) {
    CHECK(z.negotiability == loco::Negotiability::obstacle);
    CHECK(z.step_up_mm >= 200);
  }
  CHECK(rig.pipeline.hazard_ahead().found);
}

TEST_CASE("map: where nothing was seen the shape is unknown, never free", "[terrain_map_wiring]") {
  Ground g;
  g.right_side_blind = true;
  MapRig rig(g);
  rig.run(kOneNod);
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) {
    const auto s = last_shape(rig.sink, static_cast<loco::Band>(b));
    const auto& left = s.at(loco::Side::left);
    const auto& right = s.at(loco::Side::right);
    INFO("band " << int(b));
    CHECK(left.negotiability == loco::Negotiability::free);
    CHECK(right.negotiability == loco::Negotiability::unknown);
    CHECK(right.step_up_mm == loco::kStepUnknown_mm);
    CHECK(right.slope_deg == loco::kSlopeUnknown_deg);
  }
  // Half the strip unknown: the hazard search has seen nothing it can vouch for.
  const auto h = last_hazard(rig.sink);
  CHECK(h.kind == loco::HazardKind::none);
  CHECK(h.search_range_mm == 0);
}

TEST_CASE("map: disabled, the bus carries footing-terrain-1 only", "[terrain_map_wiring]") {
  TerrainPipelineConfig c = map_config();
  c.map_enabled = false;
  MapRig rig(Ground{}, c);
  rig.run(kNsPerS);
  CHECK_FALSE(find_shape(rig.sink, loco::Band::near).has_value());
  CHECK_FALSE(last_of<loco::TerrainHazard>(rig.sink, loco::MessageKind::terrain_hazard).has_value());
  CHECK(last_of<loco::TerrainZones>(rig.sink, loco::MessageKind::terrain_zones).has_value());
  CHECK(rig.pipeline.counters().map_scans == 0);
}

TEST_CASE("map: two identical runs give the same map and the same frames, bit for bit",
          "[terrain_map_wiring]") {
  MapRig a(Ground{0.95F, 0.10F}), b(Ground{0.95F, 0.10F});
  a.run(kOneNod);
  b.run(kOneNod);
  CHECK(a.pipeline.terrain_map().fingerprint() == b.pipeline.terrain_map().fingerprint());
  REQUIRE(a.sink.frames.size() == b.sink.frames.size());
  bool same = true;
  for (std::size_t i = 0; i < a.sink.frames.size(); ++i) {
    const auto &fa = a.sink.frames[i], &fb = b.sink.frames[i];
    same = same && fa.id == fb.id && fa.len == fb.len && std::equal(fa.data, fa.data + fa.len, fb.data);
  }
  CHECK(same);
  // And a different world gives a different map (the fingerprint sees the kerb).
  MapRig flat(Ground{});
  flat.run(kOneNod);
  CHECK(flat.pipeline.terrain_map().fingerprint() != a.pipeline.terrain_map().fingerprint());
}

TEST_CASE("map: after start the scan path (fusion, geometry, CRF, shape frames) allocates nothing",
          "[terrain_map_wiring]") {
  MapRig rig(Ground{0.95F, 0.10F});
  rig.run(kNsPerS);  // warm-up: the first scans and polls
  const auto updates_before = rig.pipeline.counters().map_updates;
  test::AllocationCounter counter;
  rig.run(2 * kNsPerS);
  const auto allocations = counter.allocations();
  CHECK(allocations == 0);
  CHECK(rig.pipeline.counters().map_updates > updates_before + 10);  // the work was done
}
