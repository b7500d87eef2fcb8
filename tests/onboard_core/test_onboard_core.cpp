// The on-board terrain pipeline on its own (platform/onboard_core, the code the HIL bench
// judges and footingd runs): scans, images and tilt index events in on a simulated
// clock, the protected frames it hands its FrameSink decoded and checked. No devices,
// no threads, no composition root.
//
// The world is synthetic and small: an identity laser mount on a tilt unit that nods
// by 0.1 rad (so a point's x changes by at most 0.5 %), scan lines laid out on the
// ground ahead of the robot, and an intensity model of two materials (concrete bright,
// grass dark) that no range confuses. Laser-only segmentation (patches of 7 points)
// labels the lines, so no camera geometry is needed except where the camera's health is
// the point.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/intensity/model.hpp"
#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"

using namespace footing;
using footing::onboard_core::TerrainPipeline;
using footing::onboard_core::TerrainPipelineConfig;

namespace {

constexpr std::uint16_t kBase = loco::kDefaultBaseId;
constexpr float kConcrete = 2000.0F;  // intensities of the two materials
constexpr float kGrass = 500.0F;
constexpr Nanoseconds kScanPeriod = 25 * kNsPerMs;
constexpr Nanoseconds kTiltPeriod = 2 * kNsPerS;

intensity::IntensityModel two_materials() {
  intensity::IntensityModel m;
  m.range_lo_m = 0.0;
  m.bin_m = 0.1;
  m.bin_count = 50;  // 0..5 m
  const struct {
    const char* name;
    double mean;
  } spec[] = {{"concrete", kConcrete}, {"grass", kGrass}};
  for (const auto& s : spec) {
    intensity::MaterialModel mat;
    mat.name = s.name;
    mat.terrain = intensity::terrain_for_material_name(s.name);
    mat.bins.resize(m.bin_count);
    for (auto& b : mat.bins) {
      b.valid = true;
      b.n_own = b.n_fit = 1000;
      b.mean = s.mean;
      b.stddev = 100.0;
      b.dist = intensity::Distribution{intensity::Family::normal, s.mean, 100.0};
      b.ks = 0.01;
    }
    m.materials.push_back(mat);
  }
  return m;
}

geometry::CameraModel small_camera() {
  geometry::CameraIntrinsics in;
  in.width_px = 64;
  in.height_px = 48;
  in.fx_px = in.fy_px = 20.0;  // wide: the whole strip ahead is in view
  in.cx_px = 31.5;
  in.cy_px = 23.5;
  auto cam = geometry::CameraModel::create(in);
  REQUIRE(cam.has_value());
  return *cam;
}

TerrainPipelineConfig test_config(bool camera_enabled) {
  TerrainPipelineConfig c;
  // The camera 0.2 m above the robot origin, looking forward (camera x right, y down,
  // z forward; robot x forward, y left, z up).
  Eigen::Matrix3f r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.camera_from_robot = Eigen::Isometry3f::Identity();
  c.camera_from_robot.linear() = r;
  c.camera_from_robot.translation() = r * Eigen::Vector3f(0.0F, 0.0F, -0.2F);
  c.tilt.min_angle_rad = 0.0;
  c.tilt.max_angle_rad = 0.1;
  c.tilt.period_ns = kTiltPeriod;
  c.tilt.index_phase = 0.05;
  c.streaming.max_points_per_line = footing::kUtm30lxStepCount;
  c.health.laser_timeout_ms = 500;
  c.health.camera_timeout_ms = 500;
  c.camera_enabled = camera_enabled;
  c.zones_period_ns = 50 * kNsPerMs;
  c.status_period_ns = 100 * kNsPerMs;
  return c;
}

// What the gait controller is handed: every frame, as the sink got it.
class RecordingSink final : public onboard_core::FrameSink {
 public:
  RecordingSink() { frames.reserve(1 << 16); }
  Status send(const loco::TxFrame& frame) noexcept override {
    if (refuse) {
      ++refused;
      return fail(Error::not_connected);
    }
    frames.push_back(frame);
    return ok();
  }
  std::vector<loco::TxFrame> frames;
  bool refuse = false;
  std::uint64_t refused = 0;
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

loco::PerceptionStatus last_status(const RecordingSink& sink) {
  auto s = last_of<loco::PerceptionStatus>(sink, loco::MessageKind::perception_status);
  REQUIRE(s.has_value());
  return *s;
}

int count_of(const RecordingSink& sink, loco::MessageKind kind, std::size_t from = 0) {
  const auto id = static_cast<std::uint16_t>(kBase + loco::info(kind).id_offset);
  int n = 0;
  for (std::size_t i = from; i < sink.frames.size(); ++i) n += sink.frames[i].id == id ? 1 : 0;
  return n;
}

// One scan line on the ground ahead: for each point, where it lands (robot x, y) and
// its material's intensity. Steps are generated in that order, so laser-only patches
// of 7 consecutive points stay within one material when each run is a multiple of 7.
struct GroundPoint {
  float x_m, y_m, intensity;
};

void fill_scan(LaserScan& scan, Nanoseconds stamp_ns, const std::vector<GroundPoint>& points) {
  scan.host_stamp_ns = stamp_ns;
  scan.step_period_ns = 17'361;  // 25 ms / 1440 steps, as the UTM-30LX
  scan.steps.clear();
  std::uint16_t step = 0;
  for (const auto& p : points) {
    LaserStep s;
    s.angle_rad = std::atan2(p.y_m, p.x_m);
    s.range_m = std::hypot(p.x_m, p.y_m);
    s.intensity = p.intensity;
    s.step = step++;
    scan.steps.push_back(s);
  }
  ++scan.scan_index;
}

// Rows across the whole strip of zones, 4 cm apart from the hips (x = 0.15 m) to the far
// band's end (1.15 m); in each row 14 points right of the axis, then 14 left, within
// the zones' half width (0.25 m), so every 5 cm cell of every zone is hit.
std::vector<GroundPoint> banded_line(float left_intensity, float right_intensity) {
  std::vector<GroundPoint> pts;
  for (float x = 0.17F; x < 1.15F; x += 0.04F) {
    for (int i = 0; i < 14; ++i)
      pts.push_back({x, -0.005F - 0.0175F * static_cast<float>(i), right_intensity});
    for (int i = 0; i < 14; ++i) pts.push_back({x, 0.005F + 0.0175F * static_cast<float>(i), left_intensity});
  }
  return pts;
}

// Concrete up to x = 0.60 m (0.45 m ahead of the hips), grass beyond, along the axis.
std::vector<GroundPoint> change_line() {
  std::vector<GroundPoint> pts;
  for (int row = 0; row < 28; ++row) {  // x from 0.20 to 1.55 m in 5 cm rows
    const float x = 0.20F + 0.05F * static_cast<float>(row);
    const float intensity = x < 0.60F ? kConcrete : kGrass;
    for (int i = 0; i < 7; ++i) pts.push_back({x, -0.09F + 0.03F * static_cast<float>(i), intensity});
  }
  return pts;
}

// Drives a pipeline on a simulated clock the way footingd's loop does: index events of
// the tilt switch at phase 0.05 of each nod, a scan every 25 ms (then the zones at once),
// camera frames when asked, and a poll every 5 ms.
struct Rig {
  explicit Rig(bool camera_enabled)
      : model(two_materials()),
        classifier(model),
        camera(small_camera()),
        pipeline(test_config(camera_enabled), camera, classifier, nullptr) {
    scan.steps.reserve(footing::kUtm30lxStepCount);
    image.resize(64, 48);
  }

  // Runs for `duration_ns` with the given sensors.
  void run(Nanoseconds duration_ns, bool laser, bool camera_frames, bool tilt,
           const std::vector<GroundPoint>& line) {
    const Nanoseconds end = clock.now_ns() + duration_ns;
    while (clock.now_ns() < end) {
      clock.advance_ns(5 * kNsPerMs);
      const Nanoseconds now = clock.now_ns();
      if (tilt && now >= next_index_ns) {  // from the first step that has the switch, once a nod
        pipeline.on_index_event(now);
        next_index_ns = now + kTiltPeriod;
      }
      if (camera_frames && now >= next_frame_ns) {
        image.stamp_ns = now;
        pipeline.on_image(image);
        next_frame_ns = now + 100 * kNsPerMs;
      }
      if (laser && now >= next_scan_ns) {
        fill_scan(scan, now, line);
        (void)pipeline.on_scan(scan);
        pipeline.poll(now, sink, /*zones_now=*/true);
        next_scan_ns = now + kScanPeriod;
      }
      pipeline.poll(now, sink);
    }
  }

  SimClock clock{10 * kNsPerS};
  intensity::IntensityModel model;
  intensity::Classifier classifier;
  geometry::CameraModel camera;
  TerrainPipeline pipeline;
  RecordingSink sink;
  LaserScan scan;
  ImageRgb8 image;
  Nanoseconds next_index_ns = 0, next_scan_ns = 0, next_frame_ns = 0;
};

}  // namespace

TEST_CASE("the zones carry the labels of the ground ahead, left and right", "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/false);
  rig.run(1 * kNsPerS, true, false, true, banded_line(kConcrete, kGrass));
  const auto zones = last_of<loco::TerrainZones>(rig.sink, loco::MessageKind::terrain_zones);
  REQUIRE(zones.has_value());
  for (const auto band : {loco::Band::near, loco::Band::mid, loco::Band::far}) {
    CHECK(zones->at(band, loco::Side::left).terrain_class == loco::TerrainClass::concrete);
    CHECK(zones->at(band, loco::Side::right).terrain_class == loco::TerrainClass::grass);
    CHECK(zones->at(band, loco::Side::left).confidence_pct == 100);
    CHECK(zones->at(band, loco::Side::right).confidence_pct == 100);
  }
  CHECK(rig.pipeline.counters().laser_only_lines > 0);
  CHECK(rig.pipeline.counters().frames_failed == 0);
  CHECK(rig.pipeline.counters().messages_rejected == 0);
  CHECK(rig.pipeline.counters().frames_sent == rig.sink.frames.size());
}

TEST_CASE("the change message announces the next class and how far ahead it starts", "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/false);
  rig.run(1 * kNsPerS, true, false, true, change_line());
  const auto ch = last_of<loco::TerrainChange>(rig.sink, loco::MessageKind::terrain_change);
  REQUIRE(ch.has_value());
  CHECK(ch->current_class == loco::TerrainClass::concrete);
  CHECK(ch->next_class == loco::TerrainClass::grass);
  CHECK(ch->distance_mm >= 400);  // the boundary is 0.45 m ahead of the hips
  CHECK(ch->distance_mm <= 500);
  CHECK(ch->distance_sigma_mm == 50);  // two change steps of 5 cm, as a two-sigma width
}

TEST_CASE(
    "zones go out after every scan and at their period; the heartbeat at its own, whatever the sensors do",
    "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/false);
  rig.run(100 * kNsPerMs, false, false, false, {});  // the first messages
  const std::size_t start = rig.sink.frames.size();
  const std::uint64_t built = rig.pipeline.counters().status_built;
  rig.run(1 * kNsPerS, false, false, false, {});  // nothing at all
  CHECK(count_of(rig.sink, loco::MessageKind::perception_status, start) == 10);
  CHECK(count_of(rig.sink, loco::MessageKind::terrain_zones, start) == 20);
  CHECK(count_of(rig.sink, loco::MessageKind::terrain_change, start) == 20);
  const std::size_t mark = rig.sink.frames.size();
  rig.run(1 * kNsPerS, true, false, true, banded_line(kConcrete, kGrass));
  CHECK(count_of(rig.sink, loco::MessageKind::perception_status, mark) == 10);
  // 40 scans each send the zones at once, and the period adds its own.
  CHECK(count_of(rig.sink, loco::MessageKind::terrain_zones, mark) >= 40);
  CHECK(rig.pipeline.counters().status_built == built + 20);
}

TEST_CASE(
    "status: starting until the first labels, ok, then fault when the laser or the tilt switch goes silent "
    "past its horizon, and ok again",
    "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/false);
  const auto line = banded_line(kConcrete, kGrass);

  rig.run(500 * kNsPerMs, false, false, false, line);  // nothing yet
  auto st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::starting);
  CHECK(st.laser == loco::Health::fault);    // configured, silent
  CHECK(st.camera == loco::Health::absent);  // not used (laser-only segmentation)
  CHECK(st.tilt == loco::Health::fault);
  CHECK(st.can == loco::Health::ok);

  rig.run(500 * kNsPerMs, true, false, false, line);  // scans, but the tilt model cannot place them
  st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::starting);
  CHECK(st.laser == loco::Health::ok);
  CHECK(st.tilt == loco::Health::fault);
  CHECK(rig.pipeline.counters().scans_without_tilt > 0);
  CHECK(rig.pipeline.counters().points_labelled == 0);

  rig.run(1 * kNsPerS, true, false, true, line);
  st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::ok);
  CHECK(st.laser == loco::Health::ok);
  CHECK(st.tilt == loco::Health::ok);

  // The laser stops: at the laser timeout (500 ms) it is a fault and every zone unknown.
  rig.run(400 * kNsPerMs, false, false, true, line);
  CHECK(last_status(rig.sink).state == loco::PerceptionState::ok);
  rig.run(300 * kNsPerMs, false, false, true, line);
  st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::fault);
  CHECK(st.laser == loco::Health::fault);
  // The zones built now are blind. (Not read off the sink: after a run of scans the
  // zones' schedule is ahead of time and the periodic zones pause; docs/daemon.md, "Not done".)
  const auto& blind = rig.pipeline.last_zones();
  CHECK(blind.at(loco::Band::near, loco::Side::left).terrain_class == loco::TerrainClass::unknown);
  CHECK(blind.at(loco::Band::near, loco::Side::left).confidence_pct == 0);
  CHECK(rig.pipeline.last_change().current_class == loco::TerrainClass::unknown);
  CHECK(rig.pipeline.health().laser_losses == 1);

  rig.run(200 * kNsPerMs, true, false, true, line);  // back
  st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::ok);
  CHECK(rig.pipeline.health().laser_recoveries == 1);

  // The tilt switch stops: two nods (4 s) after the last index event the tilt model may
  // not place a scan any more.
  rig.run(4 * kNsPerS, true, false, false, line);
  st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::fault);
  CHECK(st.tilt == loco::Health::fault);
  CHECK(st.laser == loco::Health::ok);
  rig.run(3 * kNsPerS, true, false, true, line);
  CHECK(last_status(rig.sink).state == loco::PerceptionState::ok);
}

TEST_CASE("camera-guided: the points of one colour segment share its label", "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/true);
  std::fill(rig.image.data.begin(), rig.image.data.end(), std::uint8_t{128});  // one uniform segment
  rig.run(1 * kNsPerS, true, true, true, banded_line(kConcrete, kConcrete));
  CHECK(rig.pipeline.health().mode == platform::PerceptionMode::normal);
  CHECK(rig.pipeline.counters().laser_only_lines == 0);
  CHECK(rig.pipeline.counters().points_labelled > 0);
  const auto zones = last_of<loco::TerrainZones>(rig.sink, loco::MessageKind::terrain_zones);
  REQUIRE(zones.has_value());
  CHECK(zones->at(loco::Band::mid, loco::Side::left).terrain_class == loco::TerrainClass::concrete);
  CHECK(zones->at(loco::Band::mid, loco::Side::right).terrain_class == loco::TerrainClass::concrete);
  const auto st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::ok);
  CHECK(st.camera == loco::Health::ok);
}

TEST_CASE("status: a camera that goes silent past its timeout degrades, laser-only, and recovers",
          "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/true);
  const auto line = banded_line(kConcrete, kGrass);

  rig.run(1 * kNsPerS, true, true, true, line);
  auto st = last_status(rig.sink);
  CHECK(st.camera == loco::Health::ok);
  CHECK(rig.pipeline.health().mode == platform::PerceptionMode::normal);
  CHECK(rig.pipeline.counters().images >= 9);

  rig.run(1 * kNsPerS, true, false, true, line);  // no frames for 1 s, timeout 500 ms
  st = last_status(rig.sink);
  CHECK(st.state == loco::PerceptionState::degraded);
  CHECK(st.camera == loco::Health::fault);
  CHECK(st.laser == loco::Health::ok);
  CHECK(rig.pipeline.health().mode == platform::PerceptionMode::laser_only);
  // Laser-only segmentation still labels the ground: the zones are not blind.
  const auto zones = last_of<loco::TerrainZones>(rig.sink, loco::MessageKind::terrain_zones);
  REQUIRE(zones.has_value());
  CHECK(zones->at(loco::Band::mid, loco::Side::left).terrain_class == loco::TerrainClass::concrete);
  CHECK(zones->at(loco::Band::mid, loco::Side::right).terrain_class == loco::TerrainClass::grass);

  rig.run(300 * kNsPerMs, true, true, true, line);
  st = last_status(rig.sink);
  CHECK(st.camera == loco::Health::ok);
  CHECK(st.state == loco::PerceptionState::ok);  // labels were made before (laser-only)
  CHECK(rig.pipeline.health().camera_losses == 1);
}

TEST_CASE("status: CAN degraded while frames are refused and for can_quiet_ns after, fault at bus-off",
          "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/false);
  const auto line = banded_line(kConcrete, kGrass);
  rig.run(1 * kNsPerS, true, false, true, line);
  REQUIRE(last_status(rig.sink).state == loco::PerceptionState::ok);

  // The sink refuses everything for 300 ms: each refusal is counted, none is lost silently.
  rig.sink.refuse = true;
  rig.run(300 * kNsPerMs, true, false, true, line);
  rig.sink.refuse = false;
  CHECK(rig.sink.refused > 0);
  CHECK(rig.pipeline.counters().frames_failed == rig.sink.refused);
  rig.run(200 * kNsPerMs, true, false, true, line);
  auto st = last_status(rig.sink);
  CHECK(st.can == loco::Health::degraded);
  CHECK(st.state == loco::PerceptionState::degraded);
  rig.run(1 * kNsPerS, true, false, true, line);  // quiet for more than can_quiet_ns (1 s)
  st = last_status(rig.sink);
  CHECK(st.can == loco::Health::ok);
  CHECK(st.state == loco::PerceptionState::ok);

  // The bus reports its own trouble: errors counted by the backend degrade, bus-off is a fault.
  hal::CanCounters bus;
  bus.error_frames = 3;
  rig.pipeline.on_can(bus, hal::CanBusState::error_active);
  rig.run(200 * kNsPerMs, true, false, true, line);
  CHECK(last_status(rig.sink).can == loco::Health::degraded);
  bus.bus_off = 1;
  rig.pipeline.on_can(bus, hal::CanBusState::bus_off);
  rig.run(200 * kNsPerMs, true, false, true, line);
  st = last_status(rig.sink);
  CHECK(st.can == loco::Health::fault);
  CHECK(st.state == loco::PerceptionState::degraded);
  rig.pipeline.on_can(bus, hal::CanBusState::error_active);
  rig.run(1200 * kNsPerMs, true, false, true, line);
  CHECK(last_status(rig.sink).can == loco::Health::ok);
}

TEST_CASE("the heartbeat reports latency (saturated) and the dropped totals modulo 4096",
          "[terrain_pipeline]") {
  Rig rig(/*camera_enabled=*/false);
  rig.pipeline.set_latency_ms(5000);
  rig.pipeline.set_dropped_totals(4096 + 7, 12);
  rig.run(200 * kNsPerMs, false, false, false, {});
  const auto st = last_status(rig.sink);
  CHECK(st.processing_latency_ms == loco::kMaxLatency_ms);
  CHECK(st.dropped_laser_scans_total == 7);
  CHECK(st.dropped_camera_frames_total == 12);
}
