// The on-board terrain pipeline, as one object the daemon's loop (or the bench) drives:
//
//   on_index_event(t)   tilt index switch  -> tilt model (perception/tilt)
//   on_image(img)       camera frame       -> Felzenszwalb segments of the latest image
//   on_scan(scan)       laser scan         -> 3D points (tilt model, mounting, pose)
//                                          -> each point's segment gets its evidence and is
//                                             classified again (streaming Algorithm 1)
//                                          -> labels written into the terrain grid
//                                          -> points, labels and the pose fused into the
//                                             terrain map (height, class evidence); its
//                                             derived layers every map_update_period_ns
//                                             and its CRF every map_spatial_period_ns
//                                             of scan time
//   poll(now, sink)     at fixed rates     -> TerrainZones, TerrainChange, PerceptionStatus
//                                             and (map enabled) TerrainShapeNear/Mid/Far and
//                                             TerrainHazard frames (E2E-protected) handed
//                                             to a FrameSink
//
// The one producer of what the gait controller is told: footingd and the bench send
// only what this class builds. Degraded modes (health from platform/health): camera
// stale -> laser-only segmentation (7-step patches of each scan line, classified
// together) and state degraded; laser or tilt stale -> every zone unknown and state
// fault; the heartbeat is always sent. The rules for each field of PerceptionStatus are
// in docs/can-contract.md ("What the heartbeat says") and in build_messages().
//
// Real-time contract: the constructor allocates everything; every other call allocates
// nothing, throws nothing and never blocks. Not thread-safe: one owner thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/geometry/tilted_laser.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/locomotion_if/transmitter.hpp"
#include "footing/mapping/map_readout.hpp"
#include "footing/mapping/terrain_grid.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/pipeline/intensity_classifier.hpp"
#include "footing/pipeline/streaming.hpp"
#include "footing/platform/health.hpp"
#include "footing/tilt/tilt_model.hpp"

namespace footing::onboard_core {

struct TerrainPipelineConfig {
  Eigen::Isometry3f camera_from_robot = Eigen::Isometry3f::Identity();
  geometry::TiltedLaserMount laser_mount;
  tilt::TiltWave tilt;
  pipeline::StreamingConfig streaming;
  intensity::Method method = intensity::Method::likelihood;
  mapping::TerrainGridConfig grid;
  mapping::ZoneLayout zones;
  platform::HealthConfig health;
  bool camera_enabled = true;
  std::uint16_t can_base_id = loco::kDefaultBaseId;
  Nanoseconds zones_period_ns = 100 * kNsPerMs;
  Nanoseconds status_period_ns = 100 * kNsPerMs;
  Nanoseconds can_quiet_ns = 1 * kNsPerS;  // CAN healthy again after this long without errors or refusals
  int laser_only_patch_steps = 7;          // the paper's Laser segmenter patch, along one line
  float confidence_full_nats = 20.0F;      // likelihood margin that maps to 100 % confidence

  // The terrain map (issue 14; docs/terrain-map.md). Disabled: no map is kept (a 16 x 16
  // placeholder) and no shape message is sent, so the bus carries footing-terrain-1 only.
  bool map_enabled = true;
  mapping::TerrainMapConfig map;
  mapping::MapReadoutConfig map_readout;
  // The map's derived layers (slope, roughness, step, negotiability) and its CRF are
  // recomputed after a scan when at least this much scan time has passed since the last
  // time (the first scan always): they cost about as much as ten scans' fusion, and the
  // shape they feed leaves at the TerrainZones rate. Scan time, not the wall clock, so a
  // replay gives the same map. 0: after every scan.
  Nanoseconds map_update_period_ns = 100 * kNsPerMs;
  // The CRF (spatial_step) on its own, slower cadence, and never after the same scan as
  // the derived layers, so no scan pays for both (each costs a few ms on a full window).
  // Its labels feed ShapeZone::terrain only, which no CAN message carries (TerrainZones
  // comes from the grid). 0: whenever the derived layers are not due.
  Nanoseconds map_spatial_period_ns = 500 * kNsPerMs;
};

struct TerrainPipelineCounters {
  std::uint64_t scans = 0;
  std::uint64_t scans_without_tilt = 0;  // the tilt model could not place the scan
  std::uint64_t images = 0;
  std::uint64_t images_rejected = 0;   // wrong size
  std::uint64_t points = 0;            // 3D points made
  std::uint64_t points_labelled = 0;   // of those, given a class
  std::uint64_t points_dropped = 0;    // steps not turned into points (error code, range, ...)
  std::uint64_t laser_only_lines = 0;  // lines classified without the camera
  std::uint64_t frames_sent = 0;
  std::uint64_t status_built = 0;       // PerceptionStatus (heartbeat) frames made
  std::uint64_t frames_failed = 0;      // the sink refused the frame (CAN trouble in the heartbeat)
  std::uint64_t messages_rejected = 0;  // the transmitter refused a value (a bug if > 0)
  std::uint64_t map_scans = 0;          // scans fused into the terrain map
  std::uint64_t map_updates = 0;        // derived layers recomputed
  std::uint64_t map_spatial_steps = 0;  // CRF solved
  std::uint64_t shape_frames = 0;       // TerrainShape + TerrainHazard frames made
  std::uint64_t shape_saturated = 0;    // shape signals sent at a saturation limit (a step > 0.63 m, ...)
};

// The labels of the last scan's points (parallel arrays), for scoring and overlays.
struct LineResult {
  const PointCloud* points = nullptr;  // robot frame at the reference time
  std::span<const TerrainClass> labels;
  Nanoseconds reference_ns = 0;  // the image time the points are expressed at
  bool laser_only = false;
};

class TerrainPipeline {
 public:
  // `classifier` must outlive the pipeline. `odometry` may be null (a standing robot or
  // no odometry: poses are taken as identity).
  TerrainPipeline(const TerrainPipelineConfig& config, const geometry::CameraModel& camera,
                  const intensity::Classifier& classifier, const geometry::PoseSource* odometry);

  void on_index_event(Nanoseconds stamp_ns) noexcept;
  // `segments`: the image's Felzenszwalb segments when the caller made them (with the
  // configured parameters) on another thread; null: segmented here.
  void on_image(const ImageRgb8& image, const segmentation::SegmentLabels* segments = nullptr) noexcept;
  [[nodiscard]] const TerrainPipelineConfig& config() const noexcept { return config_; }
  LineResult on_scan(const LaserScan& scan) noexcept;
  // Bus health for the heartbeat (the backend's cumulative counters and its state).
  void on_can(const hal::CanCounters& counters, hal::CanBusState state) noexcept;
  // Processing latency to report (measured by the caller: scan arrival to frame queued).
  void set_latency_ms(std::uint16_t latency_ms) noexcept { latency_ms_ = latency_ms; }
  void set_dropped_totals(std::uint64_t laser_scans, std::uint64_t camera_frames) noexcept {
    dropped_scans_ = laser_scans;
    dropped_frames_ = camera_frames;
  }
  // Hands every message that is due at now_ns to `sink` (a refused frame is counted in
  // frames_failed and makes CAN degraded in the next heartbeat). zones_now: send
  // TerrainZones and TerrainChange now (footingd does after each scan, so a scan's
  // effect is on the bus at once), whatever their period says.
  void poll(Nanoseconds now_ns, FrameSink& sink, bool zones_now = false) noexcept;

  [[nodiscard]] const TerrainPipelineCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const mapping::TerrainGrid& grid() const noexcept { return grid_; }
  // The terrain map (a placeholder without data when config().map_enabled is false), and
  // its read-outs as of the last poll that sent TerrainZones.
  [[nodiscard]] const mapping::TerrainMap& terrain_map() const noexcept { return map_; }
  [[nodiscard]] const mapping::ShapeZones& shape_zones() const noexcept { return shape_zones_; }
  [[nodiscard]] const mapping::HazardAhead& hazard_ahead() const noexcept { return hazard_; }
  // How far ahead of the front hips the map was known (the hazard search range sent).
  [[nodiscard]] float hazard_searched_m() const noexcept { return searched_m_; }
  [[nodiscard]] const loco::TerrainShape& last_shape(loco::Band band) const noexcept {
    return shape_msg_[static_cast<std::uint8_t>(band)];
  }
  [[nodiscard]] const loco::TerrainHazard& last_hazard() const noexcept { return hazard_msg_; }
  [[nodiscard]] const platform::HealthStatus& health() const noexcept { return health_; }
  [[nodiscard]] const loco::PerceptionStatus& last_status() const noexcept { return status_; }
  [[nodiscard]] const loco::TerrainZones& last_zones() const noexcept { return zones_msg_; }
  [[nodiscard]] const loco::TerrainChange& last_change() const noexcept { return change_msg_; }
  [[nodiscard]] const pipeline::StreamingTerrainClassifier& streaming() const noexcept { return streaming_; }
  [[nodiscard]] Eigen::Isometry3f odom_from_robot(Nanoseconds t_ns) const noexcept;

 private:
  void classify_laser_only(std::size_t n) noexcept;
  std::uint8_t to_pct(float confidence) const noexcept;
  void build_messages(Nanoseconds now_ns) noexcept;
  void build_shape_messages(Nanoseconds now_ns, const Eigen::Isometry3f& pose) noexcept;
  void add_to_map(const std::span<const TerrainClass> labels, bool laser_only, float tilt_rad,
                  Nanoseconds reference_ns, Nanoseconds scan_ns) noexcept;
  [[nodiscard]] float known_ahead_m(const Eigen::Isometry3f& pose) const noexcept;

  TerrainPipelineConfig config_;
  const intensity::Classifier& classifier_;
  const geometry::PoseSource* odometry_;
  tilt::TiltModel tilt_model_;
  geometry::TiltHistory tilt_samples_;
  pipeline::StreamingTerrainClassifier streaming_;
  pipeline::IntensitySegmentClassifier segment_classifier_;
  mapping::TerrainGrid grid_;
  platform::HealthMonitor health_monitor_;
  platform::HealthStatus health_{};
  loco::TerrainTransmitter transmitter_;
  PointCloud line_;
  std::vector<TerrainClass> laser_only_labels_;
  std::vector<float> laser_only_confidence_;  // 0..1, for the map's class evidence
  mapping::TerrainMap map_;
  bool map_updated_ = false;
  Nanoseconds last_map_update_ns_ = 0;
  bool map_stepped_ = false;
  Nanoseconds last_spatial_ns_ = 0;
  mapping::ShapeZones shape_zones_{};
  mapping::HazardAhead hazard_{};
  float searched_m_ = 0.0F;
  loco::TerrainShape shape_msg_[loco::kBandCount]{};
  loco::TerrainHazard hazard_msg_{};
  std::vector<float> patch_range_, patch_intensity_;
  Nanoseconds image_stamp_ns_ = 0;
  bool have_image_ = false;
  bool have_labels_ = false;
  Nanoseconds next_zones_ns_ = 0;
  Nanoseconds next_status_ns_ = 0;
  std::uint16_t latency_ms_ = 0;
  std::uint64_t dropped_scans_ = 0, dropped_frames_ = 0;
  hal::CanBusState can_state_ = hal::CanBusState::error_active;
  std::uint64_t can_errors_seen_ = 0;
  Nanoseconds last_can_error_ns_ = 0;
  loco::TerrainZones zones_msg_{};
  loco::TerrainChange change_msg_{};
  loco::PerceptionStatus status_{};
  TerrainPipelineCounters counters_{};
};

}  // namespace footing::onboard_core
