#include "footing/bench/hil/bench_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <unordered_map>

#include "footing/bench/hil/report.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"
#include "footing/hal/sim_camera/simulated_camera.hpp"
#include "footing/hal/sim_can/simulated_can_bus.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/receiver.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/pipeline/intensity_classifier.hpp"
#include "footing/platform/candump_log.hpp"
#include "footing/sim/devices/scene_setup.hpp"
#include "footing/sim/devices/sim_link_transport.hpp"
#include "footing/sim/devices/world_range_source.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::bench::hil {

// The simulator's device adapters (sim/devices).
using sim::scene_geometry;
using sim::SceneGeometry;
using sim::SimLinkTransport;
using sim::train_scene_model;
using sim::WorldRangeSource;

const char* to_string(BenchClassifier c) noexcept {
  switch (c) {
    case BenchClassifier::simple: return "simple";
    case BenchClassifier::majority: return "majority";
    case BenchClassifier::probability_vote: return "probability-vote";
    case BenchClassifier::likelihood: return "likelihood";
  }
  return "?";
}

const char* to_string(pipeline::SegmenterKind k) noexcept {
  switch (k) {
    case pipeline::SegmenterKind::laser: return "laser";
    case pipeline::SegmenterKind::intensity: return "intensity";
    case pipeline::SegmenterKind::cloud: return "cloud";
    case pipeline::SegmenterKind::color: return "color";
  }
  return "?";
}

const char* to_string(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::corrupt_bytes: return "corrupt";
    case FaultKind::bad_checksum: return "checksum";
    case FaultKind::drop_scans: return "drop";
    case FaultKind::unplug: return "unplug";
    case FaultKind::camera_stall: return "camera-stall";
    case FaultKind::bus_off: return "bus-off";
  }
  return "?";
}

Result<std::vector<FaultSpec>> parse_faults(const std::string& spec, std::string* error) {
  std::vector<FaultSpec> out;
  std::size_t pos = 0;
  while (pos < spec.size()) {
    const std::size_t comma = std::min(spec.find(',', pos), spec.size());
    const std::string item = spec.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const std::size_t at = item.find('@');
    auto bad = [&](const std::string& why) {
      if (error != nullptr) *error = "--faults: '" + item + "': " + why;
      return fail(Error::parse_error);
    };
    if (at == std::string::npos) return bad("expected KIND@SECONDS[:ARG]");
    const std::string kind = item.substr(0, at);
    FaultSpec f;
    if (kind == "corrupt") f.kind = FaultKind::corrupt_bytes;
    else if (kind == "checksum") f.kind = FaultKind::bad_checksum;
    else if (kind == "drop") f.kind = FaultKind::drop_scans;
    else if (kind == "unplug") f.kind = FaultKind::unplug;
    else if (kind == "camera-stall") f.kind = FaultKind::camera_stall;
    else if (kind == "bus-off") f.kind = FaultKind::bus_off;
    else return bad("unknown kind (corrupt, checksum, drop, unplug, camera-stall, bus-off)");
    const std::string rest = item.substr(at + 1);
    const std::size_t colon = rest.find(':');
    char* end = nullptr;
    const std::string when = rest.substr(0, colon);
    f.at_s = std::strtod(when.c_str(), &end);
    if (when.empty() || *end != '\0' || !(f.at_s >= 0.0)) return bad("time must be seconds >= 0");
    const bool timed = f.kind == FaultKind::unplug || f.kind == FaultKind::camera_stall || f.kind == FaultKind::bus_off;
    f.duration_s = timed ? 0.5 : 0.0;
    if (colon != std::string::npos) {
      const std::string arg = rest.substr(colon + 1);
      const double v = std::strtod(arg.c_str(), &end);
      if (arg.empty() || *end != '\0' || !(v > 0.0)) return bad("argument must be a positive number");
      if (timed) f.duration_s = v;
      else f.count = static_cast<int>(std::lround(v));
    }
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FaultSpec& a, const FaultSpec& b) { return a.at_s < b.at_s; });
  return out;
}

namespace {

using Clock = std::chrono::steady_clock;

// The robot's true pose from the world, as odometry would give it.
class WorldPoses final : public geometry::PoseSource {
 public:
  WorldPoses(const world::World& w, Nanoseconds t0) : world_(w), t0_(t0) {}
  [[nodiscard]] std::optional<Eigen::Isometry3f> world_from_robot(Nanoseconds stamp_ns) const noexcept override {
    return world_.robot_pose(stamp_ns - t0_).cast<float>();
  }

 private:
  const world::World& world_;
  Nanoseconds t0_;
};

// Segment classifier of the bench table for a BenchClassifier (simple has none).
intensity::Method method_of(BenchClassifier c) noexcept {
  switch (c) {
    case BenchClassifier::simple: return intensity::Method::simple;
    case BenchClassifier::majority: return intensity::Method::majority;
    case BenchClassifier::probability_vote: return intensity::Method::probability_vote;
    case BenchClassifier::likelihood: return intensity::Method::likelihood;
  }
  return intensity::Method::likelihood;
}

void score(ComboResult& r, TerrainClass label, TerrainClass truth) noexcept {
  if (truth == TerrainClass::unknown) return;
  ++r.points;
  const auto t = static_cast<std::size_t>(truth);
  const auto l = static_cast<std::size_t>(label);
  if (label == truth) {
    ++r.correct;
    ++r.per_class[t].true_positive;
  } else {
    ++r.per_class[t].false_negative;
    if (label == TerrainClass::unknown) ++r.unknown;
    else ++r.per_class[l].false_positive;
  }
}

}  // namespace

Result<ScenarioResult> run_scenario(const world::Scene& scene_in, const BenchOptions& o, std::string* error) {
  const auto wall_start = Clock::now();
  world::Scene scene = scene_in;
  scene.seed = scene_in.seed ^ (o.seed * 0x9E3779B97F4A7C15ULL);
  const world::World world(scene);
  ScenarioResult res;
  res.scenario = scene.name;

  auto model = train_scene_model(scene, o.training_per_material, o.seed, error);
  if (!model) return fail(model.error());
  const intensity::Classifier classifier(*model);

  // --- the simulated HAL
  SimulatedClock clock(1'000 * kNsPerS);
  const Nanoseconds t0 = clock.now_ns();
  WorldRangeSource source(world, 512);
  hal::sim::SimSensorModel sensor_model;
  hal::sim::SimScipSensor sensor(sensor_model, source);
  source.attach(sensor, sensor_model.initial_stamp_ms);
  auto link_owner = std::make_unique<SimLinkTransport>(sensor, clock, t0);
  SimLinkTransport& link = *link_owner;
  hal::hokuyo::HokuyoConfig hcfg;
  hcfg.first_step = static_cast<std::uint16_t>(540 - o.half_window_steps);
  hcfg.last_step = static_cast<std::uint16_t>(540 + o.half_window_steps);
  hal::hokuyo::HokuyoScanner scanner(std::move(link_owner), clock, hcfg);

  const world::CameraMount& cm = scene.sensor.camera;
  hal::SimulatedCamera camera(clock, {.width = cm.width_px, .height = cm.height_px, .fps = o.camera_fps,
                                      .format = o.camera_format},
                              [&](Nanoseconds stamp_ns, ImageRgb8& img) { world.render(stamp_ns - t0, img); });
  hal::SimulatedCanWire wire(clock);
  hal::SimulatedCanBus tx(wire, 16), rx(wire, 1024);
  (void)tx.open();
  (void)rx.open();
  onboard_core::CanBusFrameSink tx_sink(tx);  // the pipeline's frames onto the bus, as in footingd
  loco::TerrainReceiver receiver;
  loco::GaitSelector selector;

  // --- the on-board pipeline
  const SceneGeometry geometry = scene_geometry(world);
  auto cam_model = geometry::CameraModel::create(geometry.intrinsics);
  if (!cam_model) {
    if (error) *error = "camera intrinsics invalid";
    return fail(cam_model.error());
  }
  const WorldPoses poses(world, t0);
  onboard_core::TerrainPipelineConfig pc;
  pc.camera_from_robot = geometry.camera_from_robot;
  pc.laser_mount = geometry.laser_mount;
  pc.tilt = geometry.tilt;
  pc.streaming.max_points_per_line = 1081;
  pc.method = intensity::Method::likelihood;
  if (o.classifiers.size() == 1 && o.classifiers[0] != BenchClassifier::simple) pc.method = method_of(o.classifiers[0]);
  onboard_core::TerrainPipeline onboard(pc, *cam_model, classifier, &poses);

  // --- the paper's evaluation: batch Algorithm 1 per sweep, every segmenter x classifier
  pipeline::BatchConfig bc;
  bc.max_points = 40'000;
  std::vector<std::unique_ptr<pipeline::BatchTerrainClassifier>> batch;
  for (const auto kind : o.segmenters) {
    pipeline::BatchConfig c = bc;
    c.segmenter.kind = kind;
    c.segmenter.intensity_delta = o.intensity_delta;
    batch.push_back(std::make_unique<pipeline::BatchTerrainClassifier>(*cam_model, c));
    for (const auto cl : o.classifiers) res.combos.push_back(ComboResult{kind, cl});
  }
  std::vector<std::unique_ptr<pipeline::IntensitySegmentClassifier>> adapters;
  for (const auto cl : o.classifiers) {
    adapters.push_back(std::make_unique<pipeline::IntensitySegmentClassifier>(classifier, method_of(cl)));
  }
  PointCloud sweep_cloud;
  sweep_cloud.reserve(bc.max_points);
  std::vector<TerrainClass> sweep_truth;
  sweep_truth.reserve(bc.max_points);
  std::vector<intensity::PointLabel> simple_labels(bc.max_points);
  ImageRgb8 latest_image, sweep_image;
  bool have_latest = false, have_sweep_image = false;
  std::int64_t sweep_index = -1;

  std::vector<std::uint8_t> visible(bc.max_points, 0);
  auto evaluate_sweep = [&]() {
    if (!have_sweep_image || sweep_cloud.size() < 500) return;
    ++res.sweeps;
    const Eigen::Isometry3f cam_from_robot = pc.camera_from_robot;
    // Only points the camera sees are scored, for every segmenter alike: outside the
    // image a camera-based segmenter has nothing to say (counted in points_outside_view).
    for (std::size_t i = 0; i < sweep_cloud.size(); ++i) {
      const auto px = cam_model->project(cam_from_robot * Eigen::Vector3f(sweep_cloud.x_m[i], sweep_cloud.y_m[i],
                                                                            sweep_cloud.z_m[i]));
      visible[i] = px.has_value() && cam_model->in_image(*px) ? 1 : 0;
      if (visible[i] == 0 && sweep_truth[i] != TerrainClass::unknown) ++res.points_outside_view;
    }
    std::size_t combo = 0;
    for (std::size_t s = 0; s < batch.size(); ++s) {
      for (std::size_t c = 0; c < o.classifiers.size(); ++c, ++combo) {
        auto& r = res.combos[combo];
        if (o.classifiers[c] == BenchClassifier::simple) {
          classifier.classify_points(sweep_cloud.range_m, sweep_cloud.intensity, intensity::Method::simple,
                                     simple_labels);
          for (std::size_t i = 0; i < sweep_cloud.size(); ++i) {
            if (visible[i] != 0) score(r, classifier.terrain_of(simple_labels[i].material), sweep_truth[i]);
          }
          continue;
        }
        auto summary = batch[s]->run(sweep_image, sweep_cloud, cam_from_robot, *adapters[c]);
        if (!summary) continue;
        const auto labels = batch[s]->point_labels();
        for (std::size_t i = 0; i < sweep_cloud.size(); ++i) {
          if (visible[i] != 0) score(r, labels[i], sweep_truth[i]);
        }
        if (o.segmenters[s] == pipeline::SegmenterKind::color && c + 1 == o.classifiers.size()) {
          res.overlay_image = sweep_image;
          res.overlay_points.clear();
          const auto pix = batch[s]->point_pixels();
          for (std::size_t i = 0; i < sweep_cloud.size(); ++i) {
            if (pix[i] < 0) continue;
            res.overlay_points.push_back({static_cast<float>(pix[i] % sweep_image.width),
                                          static_cast<float>(pix[i] / sweep_image.width), labels[i], sweep_truth[i]});
          }
        }
      }
    }
  };

  // --- faults
  struct ActiveFault {
    FaultOutcome outcome;
    Nanoseconds at_ns, end_ns;
    bool injected = false, detected = false, recovered = false;
    std::uint64_t base_counter = 0;
    std::uint16_t base_dropped = 0;
  };
  std::vector<ActiveFault> faults;
  for (const auto& f : o.faults) {
    ActiveFault a;
    a.outcome.spec = f;
    a.at_ns = t0 + static_cast<Nanoseconds>(f.at_s * 1e9);
    a.end_ns = a.at_ns + static_cast<Nanoseconds>(f.duration_s * 1e9);
    faults.push_back(a);
  }
  auto fault_counter = [&](FaultKind k) -> std::uint64_t {
    const auto lc = scanner.counters();
    switch (k) {
      case FaultKind::corrupt_bytes:
      case FaultKind::bad_checksum:
      case FaultKind::drop_scans: return lc.bad_checksums + lc.truncated_lines;
      case FaultKind::unplug: return lc.reconnects;
      case FaultKind::camera_stall: return camera.counters().stalls;
      case FaultKind::bus_off: return tx.counters().bus_off;
    }
    return 0;
  };

  const double duration_s = o.duration_s > 0.0 ? o.duration_s : 0.3 + scene.tilt.period_s;
  const Nanoseconds end_ns = t0 + static_cast<Nanoseconds>(duration_s * 1e9);
  const Nanoseconds period_ns = pc.tilt.period_ns;
  // The index switch fires at phase 0.05 of each cycle, with 1 ms of jitter.
  world::Rng jitter(scene.seed, 0x1D3EULL);
  Nanoseconds next_index_ns = t0 + static_cast<Nanoseconds>(0.05 * static_cast<double>(period_ns));

  if (auto st = scanner.start(); !st) {
    if (error) *error = std::string("laser driver did not start: ") + std::string(to_string(st.error()));
    return fail(st.error());
  }
  (void)camera.start();

  LaserScan scan;
  scan.steps.reserve(1081);
  std::size_t sent_checked = 0;
  std::vector<std::uint32_t> corrupted_stamps;
  hal::CanFrame frame;
  Nanoseconds next_decision_ns = t0;
  loco::DecisionReason last_reason = loco::DecisionReason::no_heartbeat;
  loco::TerrainClass last_active = loco::TerrainClass::unknown;
  int last_progress = -1;

  while (clock.now_ns() < end_ns) {
    // Faults due now.
    for (auto& f : faults) {
      if (f.injected || clock.now_ns() < f.at_ns) continue;
      f.injected = true;
      f.base_counter = fault_counter(f.outcome.spec.kind);
      f.base_dropped = onboard.last_status().dropped_laser_scans_total;
      const auto dur = f.end_ns - f.at_ns;
      switch (f.outcome.spec.kind) {
        case FaultKind::corrupt_bytes:
          for (int i = 0; i < f.outcome.spec.count; ++i) sensor.inject(hal::sim::SimFault::flip_data_byte);
          break;
        case FaultKind::bad_checksum:
          for (int i = 0; i < f.outcome.spec.count; ++i) sensor.inject(hal::sim::SimFault::bad_checksum);
          break;
        case FaultKind::drop_scans:
          for (int i = 0; i < f.outcome.spec.count; ++i) sensor.inject(hal::sim::SimFault::truncate_line);
          break;
        case FaultKind::unplug: link.unplug(dur); break;
        case FaultKind::camera_stall: camera.inject_stall(dur); break;
        case FaultKind::bus_off: wire.inject_bus_off(dur); break;
      }
    }
    while (next_index_ns <= clock.now_ns()) {
      const double j = (jitter.uniform() - 0.5) * 2e6;
      onboard.on_index_event(next_index_ns + static_cast<Nanoseconds>(j));
      next_index_ns += period_ns;
    }

    auto got = scanner.read_scan(scan, 50 * kNsPerMs);  // moves simulated time
    for (;;) {
      auto fr = camera.read_frame(latest_image, 0);
      if (!fr || !*fr) break;
      have_latest = true;
      ++res.frames;
      onboard.on_image(latest_image);
    }
    if (!got) {
      clock.advance_ns(10 * kNsPerMs);  // reconnecting: the driver waits out its backoff on our clock
      onboard.on_can(tx.counters(), tx.state());
      onboard.poll(clock.now_ns(), tx_sink);  // the heartbeat goes on without the laser
    } else if (*got) {
      ++res.scans;
      const auto* truth = source.truth_for_stamp(static_cast<std::uint32_t>(scan.sensor_stamp_ms));
      // Scans the sensor corrupted on purpose must never come out of the driver. Only the
      // sensor's newly sent scans are looked at each time (its list only grows).
      const auto& sent = sensor.sent();
      for (; sent_checked < sent.size(); ++sent_checked) {
        if (sent[sent_checked].corrupted) corrupted_stamps.push_back(sent[sent_checked].stamp_ms);
      }
      const auto stamp24 = static_cast<std::uint32_t>(scan.sensor_stamp_ms) & 0xFFFFFFU;
      res.corrupted_scans_used += static_cast<std::uint64_t>(
          std::count(corrupted_stamps.begin(), corrupted_stamps.end(), stamp24));
      // Sweep bookkeeping: a sweep is half a tilt period (min -> max or back).
      const auto si = static_cast<std::int64_t>(std::floor(2.0 * static_cast<double>(scan.host_stamp_ns - t0) /
                                                           static_cast<double>(period_ns)));
      if (si != sweep_index) {
        evaluate_sweep();
        sweep_cloud.clear();
        sweep_truth.clear();
        sweep_index = si;
        have_sweep_image = have_latest;
        if (have_latest) sweep_image = latest_image;
      }

      const auto wall_a = Clock::now();
      const auto line = onboard.on_scan(scan);
      onboard.on_can(tx.counters(), tx.state());
      onboard.set_dropped_totals(scanner.counters().scans_dropped,
                                 camera.counters().frames_dropped + camera.counters().decode_errors);
      onboard.poll(clock.now_ns(), tx_sink);
      const auto wall_b = Clock::now();
      res.latency_ms.push_back(std::chrono::duration<double, std::milli>(wall_b - wall_a).count());

      if (line.points != nullptr && truth != nullptr) {
        const PointCloud& pts = *line.points;
        const Eigen::Isometry3f to_sweep =
            (poses.world_from_robot(sweep_image.stamp_ns)->inverse() * *poses.world_from_robot(line.reference_ns));
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const std::size_t v = static_cast<std::size_t>(pts.step_index[i] - truth->first_step) / truth->cluster;
          const TerrainClass t = v < truth->steps.size() ? truth->steps[v].truth : TerrainClass::unknown;
          const auto px = cam_model->project(pc.camera_from_robot * Eigen::Vector3f(pts.x_m[i], pts.y_m[i], pts.z_m[i]));
          if (px.has_value() && cam_model->in_image(*px)) {
            score(res.streaming, i < line.labels.size() ? line.labels[i] : TerrainClass::unknown, t);
          }
          if (have_sweep_image && sweep_cloud.size() < bc.max_points) {
            Point p = pts.at(i);
            const Eigen::Vector3f q = to_sweep * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
            p.x_m = q.x();
            p.y_m = q.y();
            p.z_m = q.z();
            sweep_cloud.push_back(p);
            sweep_truth.push_back(t);
          }
        }
      }
    } else {
      onboard.on_can(tx.counters(), tx.state());
      onboard.poll(clock.now_ns(), tx_sink);
    }

    // Fault reactions, judged on what the heartbeat says.
    for (auto& f : faults) {
      if (!f.injected) continue;
      const auto& st = onboard.last_status();
      const bool scan_fault = f.outcome.spec.kind == FaultKind::corrupt_bytes ||
                              f.outcome.spec.kind == FaultKind::bad_checksum ||
                              f.outcome.spec.kind == FaultKind::drop_scans;
      const bool not_ok = scan_fault ? st.dropped_laser_scans_total != f.base_dropped
                                     : st.state != loco::PerceptionState::ok;
      if (!f.detected && not_ok) {
        f.detected = true;
        f.outcome.detect_s = static_cast<double>(clock.now_ns() - f.at_ns) / 1e9;
      }
      if (f.detected && !f.recovered && clock.now_ns() >= f.end_ns && st.state == loco::PerceptionState::ok) {
        f.recovered = true;
        f.outcome.recover_s = static_cast<double>(clock.now_ns() - f.end_ns) / 1e9;
      }
    }

    // The receiving side: frames off the bus into the receiver, a gait decision every 20 ms.
    while (true) {
      auto r = rx.receive(frame, 0);
      if (!r || !*r) break;
      ++res.can_frames;
      res.can_trace.push_back(platform::format_candump_line(frame, "vcan0", frame.stamp_ns - t0));
      (void)receiver.on_frame(frame.id, frame.extended, frame.data.data(), frame.len,
                              static_cast<std::uint32_t>((frame.stamp_ns - t0) / kNsPerMs));
    }
    if (clock.now_ns() >= next_decision_ns) {
      const auto now_ms = static_cast<std::uint32_t>((clock.now_ns() - t0) / kNsPerMs);
      receiver.poll(now_ms);
      const auto d = selector.update(receiver, now_ms);
      if (d.reason != last_reason || d.active_class != last_active) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%.3f %s %s %s", static_cast<double>(now_ms) / 1000.0,
                      loco::to_string(d.params.gait), loco::to_string(d.active_class), loco::to_string(d.reason));
        res.gait_log.emplace_back(buf);
        last_reason = d.reason;
        last_active = d.active_class;
      }
      next_decision_ns += 20 * kNsPerMs;
    }
    if (o.progress) {
      const int pct = static_cast<int>(100 * (clock.now_ns() - t0) / (end_ns - t0));
      if (pct != last_progress) {
        std::fprintf(stderr, "\r  %-10s [%-40.*s] %3d%%", res.scenario.c_str(), pct * 40 / 100,
                     "########################################", pct);
        last_progress = pct;
      }
    }
  }
  evaluate_sweep();
  if (o.progress) std::fprintf(stderr, "\n");
  scanner.stop();

  const auto lc = scanner.counters();
  res.scans_dropped = lc.scans_dropped;
  res.bad_checksums = lc.bad_checksums;
  res.reconnects = lc.reconnects;
  res.camera_stalls = camera.counters().stalls;
  res.bus_offs = tx.counters().bus_off;
  for (auto& f : faults) {
    FaultOutcome& out = f.outcome;
    out.counted = fault_counter(out.spec.kind) > f.base_counter;
    // Stated limits: a lost sensor is noticed within its health timeout plus one heartbeat
    // period; a dropped scan shows in the next heartbeat's total; recovery within 2.5 s
    // (the driver's reconnect backoff, and for the bus 1 s without errors).
    double detect_limit = 0.15;
    if (out.spec.kind == FaultKind::unplug) detect_limit = pc.health.laser_timeout_ms / 1000.0 + 0.15;
    if (out.spec.kind == FaultKind::camera_stall) detect_limit = pc.health.camera_timeout_ms / 1000.0 + 0.25;
    const bool scan_fault = out.spec.kind == FaultKind::corrupt_bytes || out.spec.kind == FaultKind::bad_checksum ||
                            out.spec.kind == FaultKind::drop_scans;
    const bool detected_ok = out.detect_s >= 0.0 && out.detect_s <= detect_limit;
    const bool recovered_ok = scan_fault || (out.recover_s >= 0.0 && out.recover_s <= 2.5);
    out.passed = out.counted && detected_ok && recovered_ok && res.corrupted_scans_used == 0;
    char note[200];
    std::snprintf(note, sizeof note, "detect limit %.2f s%s", detect_limit, scan_fault ? "" : ", recover limit 2.50 s");
    out.note = note;
    res.faults.push_back(out);
  }

  // Bird's-eye view: the terrain map the pipeline built (left) and the world's truth (right).
  {
    const double px_m = 0.02;
    const int w = 250, h = 250;
    const Eigen::Isometry3d pose = world.robot_pose(clock.now_ns() - t0);
    res.birdseye.resize(2 * w + 4, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        // Robot frame: forward up the image, left to the left.
        const double fx = (static_cast<double>(h - 1 - y)) * px_m - 0.5;
        const double fy = (static_cast<double>(w / 2 - x)) * px_m;
        const Eigen::Vector3d p = pose * Eigen::Vector3d(fx, fy, 0.0);
        const auto label = onboard.grid().read(static_cast<float>(p.x()), static_cast<float>(p.y()), clock.now_ns());
        const auto truth = world.ground_material(p.x(), p.y());
        const auto cl = class_colour(label, {60, 60, 60});
        const auto ct = class_colour(truth, {60, 60, 60});
        std::copy(cl.begin(), cl.end(), res.birdseye.pixel(x, y));
        std::copy(ct.begin(), ct.end(), res.birdseye.pixel(w + 4 + x, y));
      }
    }
  }
  res.simulated_s = static_cast<double>(clock.now_ns() - t0) / 1e9;
  res.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return res;
}

}  // namespace footing::bench::hil
