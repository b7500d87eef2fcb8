// One HIL bench run (bench_run.hpp): the rig (rig.hpp) driven on simulated time, one
// driver read per step, with the sweep evaluation (sweep_evaluation.hpp), the faults
// (fault_schedule.hpp) and the gait controller's side of the bus (gait_side.hpp)
// alongside, and the bird's-eye view (birdseye.hpp) at the end.
#include "footing/bench/hil/bench_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "birdseye.hpp"
#include "fault_schedule.hpp"
#include "footing/bench/hil/map_scoring.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/sim/devices/scene_setup.hpp"
#include "footing/sim/world/random.hpp"
#include "gait_side.hpp"
#include "footing/bench/hil/obstacle_evaluation.hpp"
#include "rig.hpp"
#include "scoring.hpp"
#include "sweep_evaluation.hpp"
#include "tilt_check.hpp"

namespace footing::bench::hil {

namespace {

using WallClock = std::chrono::steady_clock;

constexpr Nanoseconds kReadTimeoutNs = 50 * kNsPerMs;
constexpr Nanoseconds kReconnectStepNs = 10 * kNsPerMs;
// The terrain map's scores (map_scoring.hpp): features (first reports, step heights) as
// often as the pipeline updates the map's derived layers, the whole window less often (it
// reads every cell).
constexpr Nanoseconds kFeaturePeriodNs = 100 * kNsPerMs;
constexpr Nanoseconds kCellPeriodNs = 500 * kNsPerMs;

// The tilt unit's index switch: at phase 0.05 of each nod (sim::kSimIndexPhase), with
// 1 ms of jitter, straight into the pipeline.
class IndexSwitch {
 public:
  IndexSwitch(std::uint64_t seed, Nanoseconds t0_ns, Nanoseconds period_ns)
      : jitter_(seed, 0x1D3EULL),
        period_ns_(period_ns),
        next_ns_(t0_ns + static_cast<Nanoseconds>(sim::kSimIndexPhase * static_cast<double>(period_ns))) {}

  void fire_due(Nanoseconds now_ns, onboard_core::TerrainPipeline& pipeline) {
    while (next_ns_ <= now_ns) {
      const double j = (jitter_.uniform() - 0.5) * 2e6;
      pipeline.on_index_event(next_ns_ + static_cast<Nanoseconds>(j));
      next_ns_ += period_ns_;
    }
  }

 private:
  world::Rng jitter_;
  Nanoseconds period_ns_;
  Nanoseconds next_ns_;
};

// Scans the sensor corrupted on purpose must never come out of the driver. Only the
// sensor's newly sent scans are looked at each time (its list only grows).
class CorruptionWatch {
 public:
  // How many corrupted scans carried this scan's stamp (anything but 0 is a failure).
  std::uint64_t matches(const LaserScan& scan, const hal::sim::SimScipSensor& sensor) {
    const auto& sent = sensor.sent();
    for (; checked_ < sent.size(); ++checked_) {
      if (sent[checked_].corrupted) corrupted_stamps_.push_back(sent[checked_].stamp_ms);
    }
    const auto stamp24 = static_cast<std::uint32_t>(scan.sensor_stamp_ms) & 0xFFFFFFU;
    return static_cast<std::uint64_t>(
        std::count(corrupted_stamps_.begin(), corrupted_stamps_.end(), stamp24));
  }

 private:
  std::size_t checked_ = 0;
  std::vector<std::uint32_t> corrupted_stamps_;
};

// "\r  scenario [####    ]  42%" on stderr, redrawn when the percentage changes.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  void show(const std::string& scenario, Nanoseconds done_ns, Nanoseconds total_ns) {
    if (!enabled_) return;
    const int pct = static_cast<int>(100 * done_ns / total_ns);
    if (pct == last_) return;
    std::fprintf(stderr, "\r  %-10s [%-40.*s] %3d%%", scenario.c_str(), pct * 40 / 100,
                 "########################################", pct);
    last_ = pct;
  }
  void end() const {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  int last_ = -1;
};

// The truth of a point of the scan `truth` describes (unknown past its values).
TerrainClass truth_of(const sim::ScanTruth& truth, const PointCloud& points, std::size_t i) noexcept {
  const std::size_t v = static_cast<std::size_t>(points.step_index[i] - truth.first_step) / truth.cluster;
  return v < truth.steps.size() ? truth.steps[v].truth : TerrainClass::unknown;
}

// Where the laser's beams start in the robot frame (features' f19): the scanner's offset
// from the tilt axis, untilted.
Eigen::Vector3f beam_origin(const Rig& rig) {
  const geometry::TiltedLaserMount& m = rig.pipeline_config.laser_mount;
  return m.robot_from_tilt_base * m.tilted_from_scanner.translation();
}

// One run: the loop's state, each step of it a method.
class ScenarioRun {
 public:
  ScenarioRun(Rig& rig, const world::Scene& scene, const intensity::Classifier& classifier,
              const BenchOptions& o, ScenarioResult& result)
      : rig_(rig),
        res_(result),
        sweeps_(*rig.camera_model, rig.pipeline_config.camera_from_robot, classifier, o, result),
        faults_(o.faults, rig.t0_ns),
        index_(scene.seed, rig.t0_ns, rig.pipeline_config.tilt.period_ns),
        gait_(rig.t0_ns),
        progress_(o.progress),
        truth_(*rig.world),
        cellwise_(rig.onboard->terrain_map().config().cell_m),
        map_scorer_(truth_, rig.pipeline_config.zones, rig.onboard->terrain_map().config().cells),
        options_(o) {
    const double duration_s = o.duration_s > 0.0 ? o.duration_s : 0.3 + scene.tilt.period_s;
    end_ns_ = rig.t0_ns + static_cast<Nanoseconds>(duration_s * 1e9);
    scan_.steps.reserve(kUtm30lxStepCount);
    if (!scene.vegetation.empty() || !scene.obstacles.empty()) {
      obstacles_ = std::make_unique<ObstacleEvaluation>(scene.name, *rig.camera_model,
                                                        rig.pipeline_config.camera_from_robot, beam_origin(rig),
                                                        o.obstacle_features, result.obstacles, o.obstacle_model,
                                                        o.object_features, &result.objects);
    }
  }

  void run() {
    while (rig_.clock.now_ns() < end_ns_) step();
    finish();
  }

 private:
  void step() {
    faults_.inject_due(rig_);
    index_.fire_due(rig_.clock.now_ns(), *rig_.onboard);
    auto got = rig_.scanner->read_scan(scan_, kReadTimeoutNs);  // moves simulated time
    take_frames();
    if (!got) {
      rig_.clock.advance_ns(kReconnectStepNs);  // reconnecting: the driver waits out its backoff on our clock
      send();                                   // the heartbeat goes on without the laser
    } else if (*got) {
      on_scan();
    } else {
      send();
    }
    faults_.judge(rig_);  // on what the heartbeat says
    gait_.receive(*rig_.rx, res_);
    if (const loco::GaitDecision* d = gait_.decide(rig_.clock.now_ns(), res_)) {
      map_scorer_.gait_decision(*d, world_pose());
    }
    progress_.show(res_.scenario, rig_.clock.now_ns() - rig_.t0_ns, end_ns_ - rig_.t0_ns);
  }

  // Every frame the camera has ready, into the pipeline.
  void take_frames() {
    for (;;) {
      auto fr = rig_.camera->read_frame(latest_image_, 0);
      if (!fr || !*fr) break;
      have_latest_ = true;
      ++res_.frames;
      rig_.onboard->on_image(latest_image_);
    }
  }

  // The pipeline's CAN state and whatever frames are due.
  void send() {
    rig_.onboard->on_can(rig_.can.bus->counters(), rig_.can.bus->state());
    rig_.onboard->poll(rig_.clock.now_ns(), *rig_.tx_sink);
  }

  void on_scan() {
    ++res_.scans;
    const auto* truth = rig_.source->truth_for_stamp(static_cast<std::uint32_t>(scan_.sensor_stamp_ms));
    res_.corrupted_scans_used += corruption_.matches(scan_, *rig_.sensor);
    // A sweep is half a tilt period (min -> max or back).
    const auto period_ns = static_cast<double>(rig_.pipeline_config.tilt.period_ns);
    const auto si = static_cast<std::int64_t>(
        std::floor(2.0 * static_cast<double>(scan_.host_stamp_ns - rig_.t0_ns) / period_ns));
    sweeps_.on_sweep(si, have_latest_ ? &latest_image_ : nullptr);
    if (obstacles_) obstacles_->on_sweep(si, have_latest_ ? &latest_image_ : nullptr);
    const onboard_core::LineResult line = feed_pipeline();
    if (obstacles_) obstacles_->add_line(line, truth, *rig_.poses);
    if (line.points != nullptr && truth != nullptr) {
      score_streaming(line, *truth);
      tilt_check_.add(*line.points, *truth);
      collect_for_sweep(line, *truth);
    }
    score_map(line);
    capture_localisation(false);
  }

  [[nodiscard]] Eigen::Isometry3d world_pose() const {
    return rig_.world->robot_pose(rig_.clock.now_ns() - rig_.t0_ns);
  }

  // The terrain map against the truth (map_scoring.hpp), on the scan's clock.
  void score_map(const onboard_core::LineResult& line) {
    if (line.points != nullptr) {
      const auto pose = rig_.poses->world_from_robot(line.reference_ns);
      if (pose) cellwise_.add_scan(*line.points, line.labels, *pose);
    }
    const Nanoseconds now = rig_.clock.now_ns();
    const mapping::TerrainMap& map = rig_.onboard->terrain_map();
    if (now >= next_feature_ns_) {
      map_scorer_.check_features(map, world_pose(), static_cast<double>(now - rig_.t0_ns) / 1e9);
      next_feature_ns_ = now + kFeaturePeriodNs;
    }
    if (now >= next_cells_ns_) {
      map_scorer_.score_cells(map, cellwise_, now);
      next_cells_ns_ = now + kCellPeriodNs;
    }
  }

  // Issue 19's route protocol (localisation_capture.hpp): the window into the route map
  // and an observation of the live map, each when due (and the window once more at the end).
  void capture_localisation(bool last) {
    LocalisationCapture* cap = options_.localisation;
    if (cap == nullptr) return;
    const Nanoseconds now = rig_.clock.now_ns();
    const mapping::TerrainMap& map = rig_.onboard->terrain_map();
    if (!map.placed()) return;
    if (last || now >= next_paste_ns_) {
      const localisation::PasteCounts c = localisation::paste_terrain_window(map, now, cap->route_map);
      cap->cells_outside_route += c.outside;
      next_paste_ns_ = now + static_cast<Nanoseconds>(cap->paste_period_s * 1e9);
    }
    if (!last && now >= next_observation_ns_) {
      next_observation_ns_ = now + static_cast<Nanoseconds>(cap->observation_period_s * 1e9);
      const auto pose = rig_.poses->world_from_robot(now);
      if (!pose) return;
      observation_buffer_.resize(cap->grid.points());
      const localisation::ObservationCounts c =
          localisation::observe_terrain_map(map, *pose, now, cap->grid, observation_buffer_);
      cap->truncated_cells += c.truncated;
      if (c.cells == 0) {
        ++cap->empty_observations;
        return;
      }
      CapturedObservation o;
      o.t_s = static_cast<double>(now - rig_.t0_ns) / 1e9;
      o.world_from_robot = *pose;
      o.cells.assign(observation_buffer_.begin(), observation_buffer_.begin() + static_cast<std::ptrdiff_t>(c.cells));
      cap->observations.push_back(std::move(o));
    }
  }

  // The scan through the on-board pipeline to its CAN frames, timed on the wall clock.
  onboard_core::LineResult feed_pipeline() {
    onboard_core::TerrainPipeline& onboard = *rig_.onboard;
    const auto wall_a = WallClock::now();
    const auto line = onboard.on_scan(scan_);
    onboard.on_can(rig_.can.bus->counters(), rig_.can.bus->state());
    const auto cam = rig_.camera->counters();
    onboard.set_dropped_totals(rig_.scanner->counters().scans_dropped,
                               cam.frames_dropped + cam.decode_errors);
    onboard.poll(rig_.clock.now_ns(), *rig_.tx_sink);
    const auto wall_b = WallClock::now();
    res_.latency_ms.push_back(std::chrono::duration<double, std::milli>(wall_b - wall_a).count());
    return line;
  }

  // The streaming score: the pipeline's labels of the points the camera sees.
  void score_streaming(const onboard_core::LineResult& line, const sim::ScanTruth& truth) {
    const PointCloud& pts = *line.points;
    const geometry::CameraModel& cam = *rig_.camera_model;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto px = cam.project(rig_.pipeline_config.camera_from_robot *
                                  Eigen::Vector3f(pts.x_m[i], pts.y_m[i], pts.z_m[i]));
      if (px.has_value() && cam.in_image(*px)) {
        score(res_.streaming, i < line.labels.size() ? line.labels[i] : TerrainClass::unknown,
              truth_of(truth, pts, i));
      }
    }
  }

  // The line's points, moved to the robot frame at the sweep image's time.
  void collect_for_sweep(const onboard_core::LineResult& line, const sim::ScanTruth& truth) {
    if (!sweeps_.collecting()) return;
    const PointCloud& pts = *line.points;
    const geometry::PoseSource& poses = *rig_.poses;
    const Eigen::Isometry3f to_sweep = poses.world_from_robot(sweeps_.image_stamp_ns())->inverse() *
                                       *poses.world_from_robot(line.reference_ns);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Point p = pts.at(i);
      const Eigen::Vector3f q = to_sweep * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
      p.x_m = q.x();
      p.y_m = q.y();
      p.z_m = q.z();
      sweeps_.add(p, truth_of(truth, pts, i));
    }
  }

  void finish() {
    sweeps_.evaluate();
    if (obstacles_) obstacles_->evaluate();
    progress_.end();
    rig_.scanner->stop();
    const auto lc = rig_.scanner->counters();
    res_.scans_dropped = lc.scans_dropped;
    res_.bad_checksums = lc.bad_checksums;
    res_.reconnects = lc.reconnects;
    res_.camera_stalls = rig_.camera->counters().stalls;
    res_.bus_offs = rig_.can.bus->counters().bus_off;
    res_.faults = faults_.outcomes(rig_, res_.corrupted_scans_used);
    res_.birdseye = birdseye(*rig_.world, rig_.onboard->grid(), rig_.clock.now_ns(), rig_.t0_ns);
    res_.simulated_s = static_cast<double>(rig_.clock.now_ns() - rig_.t0_ns) / 1e9;
    map_scorer_.score_cells(rig_.onboard->terrain_map(), cellwise_, rig_.clock.now_ns());
    capture_localisation(true);
    res_.map = map_scorer_.metrics();
    res_.map_mosaic = map_scorer_.mosaic();
    std::printf("%-10s %s\n", res_.scenario.c_str(), tilt_check_.summary().c_str());
  }

  Rig& rig_;
  ScenarioResult& res_;
  SweepEvaluation sweeps_;
  FaultSchedule faults_;
  IndexSwitch index_;
  GaitSide gait_;
  ProgressLine progress_;
  CorruptionWatch corruption_;
  Nanoseconds end_ns_ = 0;
  LaserScan scan_;
  ImageRgb8 latest_image_;
  bool have_latest_ = false;
  world::GroundTruth truth_;
  CellwiseLayer cellwise_;
  MapScorer map_scorer_;
  TiltCheck tilt_check_{*rig_.world, rig_.t0_ns, world::ScanGeometry{}.step_period_ns()};
  Nanoseconds next_feature_ns_ = 0, next_cells_ns_ = 0;
  const BenchOptions& options_;
  Nanoseconds next_paste_ns_ = 0, next_observation_ns_ = 0;
  std::vector<localisation::ObservedCell> observation_buffer_;
  std::unique_ptr<ObstacleEvaluation> obstacles_;  // scenes with vegetation or obstacles
};

}  // namespace

Detailed<ScenarioResult> run_scenario(const world::Scene& scene_in, const BenchOptions& o) {
  const auto wall_start = WallClock::now();
  world::Scene scene = scene_in;
  scene.seed = scene_in.seed ^ (o.seed * 0x9E3779B97F4A7C15ULL);
  ScenarioResult res;
  res.scenario = scene.name;

  auto model = sim::train_scene_model(scene, o.training_per_material, o.seed);
  if (!model) return std::unexpected(std::move(model.error()));
  const intensity::Classifier classifier(*model);
  res.model = *model;
  auto rig = Rig::create(scene, o, classifier);
  if (!rig) return std::unexpected(std::move(rig.error()));

  ScenarioRun run(**rig, scene, classifier, o, res);
  if (auto st = (*rig)->start(); !st) return std::unexpected(std::move(st.error()));
  run.run();
  res.wall_s = std::chrono::duration<double>(WallClock::now() - wall_start).count();
  return res;
}

}  // namespace footing::bench::hil
