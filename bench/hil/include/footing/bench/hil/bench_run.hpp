// One HIL bench run of a scenario: the on-board pipeline (platform/onboard_core, the same
// code footingd runs) driven through the simulated HAL on simulated time, and the
// paper's evaluation (every segmenter x classifier on each tilt sweep, batch Algorithm 1)
// scored against the world's ground truth.
//
//   world (sim/world) --ray cast--> SimScipSensor --SCIP bytes--> HokuyoScanner (real)
//   world --render--> SimCamera --YUYV/MJPEG--> V4L2 decode code (real)
//   world tilt profile --index events--> tilt model (hal/tilt, real)
//   TerrainPipeline --E2E frames--> SimCanBus --> TerrainReceiver + GaitSelector
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "footing/bench/hil/localisation_capture.hpp"
#include "footing/bench/hil/map_metrics.hpp"
#include "footing/bench/hil/object_evaluation.hpp"
#include "footing/bench/hil/obstacle_metrics.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/hal/pixel_format/pixel_convert.hpp"
#include "footing/intensity/model.hpp"
#include "footing/pipeline/batch.hpp"
#include "footing/sim/world/scene.hpp"

namespace footing::bench::hil {

namespace world = sim::world;  // the simulator (sim/world)

// A classifier of the bench's table: simple is per point (Algorithm 2, no segments);
// the others label whole segments.
enum class BenchClassifier : std::uint8_t { simple, majority, probability_vote, likelihood };
const char* to_string(BenchClassifier c) noexcept;
const char* to_string(pipeline::SegmenterKind k) noexcept;

// A fault to inject at a simulated time (seconds from the start of the run).
enum class FaultKind : std::uint8_t {
  corrupt_bytes,
  bad_checksum,
  drop_scans,
  unplug,
  camera_stall,
  bus_off
};
const char* to_string(FaultKind k) noexcept;
struct FaultSpec {
  FaultKind kind = FaultKind::bad_checksum;
  double at_s = 0.0;
  double duration_s = 0.0;  // unplug, camera_stall, bus_off
  int count = 1;            // corrupt_bytes, bad_checksum, drop_scans: scans affected
};
// "kind@seconds[:duration_or_count],..." e.g. "checksum@2,unplug@3:0.5,camera-stall@4:1".
// Kinds: corrupt, checksum, drop, unplug, camera-stall, bus-off. Empty: no faults.
// The error names the item: "--faults: 'x@1': unknown kind ...".
Detailed<std::vector<FaultSpec>> parse_faults(const std::string& spec);

struct BenchOptions {
  std::vector<pipeline::SegmenterKind> segmenters = {
      pipeline::SegmenterKind::laser, pipeline::SegmenterKind::intensity, pipeline::SegmenterKind::cloud,
      pipeline::SegmenterKind::color};
  std::vector<BenchClassifier> classifiers = {BenchClassifier::simple, BenchClassifier::majority,
                                              BenchClassifier::probability_vote, BenchClassifier::likelihood};
  std::vector<FaultSpec> faults;
  std::uint64_t seed = 1;
  double duration_s = 0.0;  // 0: warm-up plus one tilt period (two sweeps)
  std::uint64_t training_per_material = 150'000;
  double camera_fps = 5.0;  // rendered frames per simulated second
  hal::PixelFormat camera_format = hal::PixelFormat::yuyv;
  int half_window_steps = 128;  // scan window: AFRT +- 32 degrees, the camera's view
  // The Intensity segmenter: delta in natural-log units of range-normalised intensity,
  // smoothing, min_size, linkage (point_segmenters.hpp; docs/segmentation.md for the sweep
  // that chose the defaults). normalise = false: no range normalisation (for the sweep).
  segmentation::IntensityRegionParams intensity{};
  bool intensity_normalise = true;
  // Felzenszwalb's perception.segment_scale (1 or 0.5), for the Color segmenter of the
  // sweep table and the streaming pipeline alike.
  float segment_scale = 1.0F;
  bool progress = false;  // a progress line on stderr
  // Keep one SegmentRecord per Color segment classified by likelihood in each sweep
  // (footing-bench --segments; segments_<s>.csv, docs/file-formats.md).
  bool segment_records = false;
  // Issue 15 (obstacle_metrics.hpp): where the obstacle points' features go, one row each
  // (--obstacle-features; null: not computed). Scenes with vegetation or obstacles only.
  std::ostream* obstacle_features = nullptr;
  // Issue 15: the soft/hard classifier's model (--obstacle-model; null: none, the
  // classifier columns of obstacle_metrics.csv stay empty). Must outlive the run.
  const obstacles::ObstacleModel* obstacle_model = nullptr;
  // Issue 19 (object_evaluation.hpp): where the object clusters' feature rows go
  // (--object-features; null: none). Scenes with vegetation or obstacles only. The stream
  // must already hold object_features_preamble().
  std::ostream* object_features = nullptr;
  // Issue 19's route protocol (localisation_capture.hpp): the route map and the filter's
  // observations, captured as the run goes (null: none). Must outlive the run.
  LocalisationCapture* localisation = nullptr;
};

// One Color segment of a sweep as the likelihood classifier saw it (the per-class
// diagnosis of docs/bench.md, "Why a class is over- or under-called").
struct SegmentRecord {
  std::uint32_t sweep = 0;    // evaluated sweep, from 0
  std::uint32_t segment = 0;  // Felzenszwalb id in that sweep's image
  std::uint32_t points = 0;   // the segment's points (all given to the classifier)
  std::array<std::uint32_t, kTerrainClassCount> truth{};  // its points by true class (index = TerrainClass)
  TerrainClass label = TerrainClass::unknown;  // the classifier's answer
  TerrainClass best = TerrainClass::unknown;   // its top class even when rejected by the margin
  float margin_nats = 0.0F;
  // The same classifier on the segment's majority-truth points only (what a pure segment
  // of the same points would get).
  TerrainClass pure_label = TerrainClass::unknown;
  float mean_range_m = 0.0F, min_range_m = 0.0F, max_range_m = 0.0F;
  // Per class (index = TerrainClass of the model's material): the segment's mean per-point
  // log density, capped as the classifier caps it; -inf where the class has no material.
  std::array<float, kTerrainClassCount> mean_log_density{};
};

struct ClassCounts {
  std::uint64_t true_positive = 0, false_positive = 0, false_negative = 0;
};

struct ComboResult {
  pipeline::SegmenterKind segmenter{};
  BenchClassifier classifier{};
  std::uint64_t points = 0;  // scored points (ground truth known)
  std::uint64_t correct = 0;
  std::uint64_t unknown = 0;  // labelled unknown (counted as wrong)
  std::array<ClassCounts, kTerrainClassCount> per_class{};
  // confusion[truth][label] (index = TerrainClass; label unknown = 0).
  std::array<std::array<std::uint64_t, kTerrainClassCount>, kTerrainClassCount> confusion{};
  // Batch segmenters: every segment's size in points (all the sweep's points, scored or
  // not), over every evaluated sweep; and the sweeps.
  std::vector<std::uint32_t> segment_sizes{};
  std::uint32_t sweeps = 0;
  [[nodiscard]] double accuracy() const noexcept {
    return points ? static_cast<double>(correct) / static_cast<double>(points) : 0.0;
  }
};

// One class's quality in a ComboResult. `present`: the class is in the truth or in the
// labels (TP + FN + FP > 0); an absent class has no figures and is left out of the
// macro average. Precision is 0 when the class was never labelled, recall 0 when it is
// not in the truth (so a class called but absent scores F1 = 0).
struct ClassQuality {
  bool present = false;
  double precision = 0.0, recall = 0.0, f1 = 0.0;
};

inline ClassQuality class_quality(const ComboResult& r, TerrainClass c) noexcept {
  const ClassCounts& k = r.per_class[static_cast<std::size_t>(c)];
  ClassQuality q;
  q.present = k.true_positive + k.false_negative + k.false_positive > 0;
  if (!q.present) return q;
  const auto tp = static_cast<double>(k.true_positive);
  if (k.true_positive + k.false_positive > 0) q.precision = tp / static_cast<double>(k.true_positive + k.false_positive);
  if (k.true_positive + k.false_negative > 0) q.recall = tp / static_cast<double>(k.true_positive + k.false_negative);
  if (q.precision + q.recall > 0.0) q.f1 = 2.0 * q.precision * q.recall / (q.precision + q.recall);
  return q;
}

// The mean F1 over the present classes (0 when none is).
inline double macro_f1(const ComboResult& r) noexcept {
  double sum = 0.0;
  int n = 0;
  for (const TerrainClass c : kMaterials) {
    const ClassQuality q = class_quality(r, c);
    if (!q.present) continue;
    sum += q.f1;
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

// A combination's segments over its sweeps: how many per sweep, the median segment size
// and the size of the segment the median point is in (points weighted); zeros without any.
struct SegmentSizeSummary {
  double per_sweep = 0.0, median = 0.0, point_median = 0.0;
};
SegmentSizeSummary segment_size_summary(const ComboResult& r);

// The present class with the lowest F1 (the first of equals), or nullopt.
inline std::optional<TerrainClass> weakest_class(const ComboResult& r) noexcept {
  std::optional<TerrainClass> worst;
  double worst_f1 = 2.0;
  for (const TerrainClass c : kMaterials) {
    const ClassQuality q = class_quality(r, c);
    if (q.present && q.f1 < worst_f1) {
      worst_f1 = q.f1;
      worst = c;
    }
  }
  return worst;
}

struct FaultOutcome {
  FaultSpec spec;
  bool counted = false;     // the fault shows up in the component's counters
  double detect_s = -1.0;   // injection to the first non-ok heartbeat (-1: never)
  double recover_s = -1.0;  // fault end to the first ok heartbeat again (-1: never)
  bool passed = false;
  std::string note;
};

struct OverlayPoint {
  float u = 0.0F, v = 0.0F;
  TerrainClass label = TerrainClass::unknown;
  TerrainClass truth = TerrainClass::unknown;
};

// The bird's-eye view at the end of a run (birdseye.cpp): the terrain map and the truth.
// Robot frame, seen from above with the robot walking up the picture: row 0 is farthest
// ahead, column 0 farthest left. Cell (x, y) is centred at forward_min_m + (height - 1 -
// y) * cell_m ahead of the robot and left_max_m - x * cell_m to its left.
struct BirdseyeLayers {
  int width = 0, height = 0;
  double cell_m = 0.0;
  double forward_min_m = 0.0;            // centre of the bottom row
  double left_max_m = 0.0;               // centre of the leftmost column
  std::vector<TerrainClass> map, truth;  // row-major, width x height
  [[nodiscard]] bool empty() const noexcept { return map.empty(); }
};

struct ScenarioResult {
  std::string scenario;
  std::vector<ComboResult> combos;
  // Streaming (the on-board pipeline as it runs): per-point accuracy at scan rate.
  ComboResult streaming;
  std::vector<double> latency_ms;  // wall-clock processing, scan in to CAN frames queued
  std::uint64_t scans = 0, sweeps = 0, frames = 0, can_frames = 0;
  std::uint64_t points_outside_view = 0;   // sweep points outside the camera image (not scored)
  std::uint64_t corrupted_scans_used = 0;  // scans built from corrupted bytes (must be 0)
  std::uint64_t scans_dropped = 0, bad_checksums = 0, reconnects = 0, camera_stalls = 0, bus_offs = 0;
  std::vector<FaultOutcome> faults;
  ImageRgb8 overlay_image;                   // the last evaluated sweep's camera image
  std::vector<OverlayPoint> overlay_points;  // its points with Color + likelihood labels
  BirdseyeLayers birdseye;                   // the terrain map and the truth around the robot
  intensity::IntensityModel model;           // trained for the scene (the report's Fig. 2 curves)
  std::vector<std::string> can_trace;        // candump log lines
  std::vector<std::string> gait_log;         // "t_s gait class reason"
  // The terrain map against the ground truth (map_metrics.hpp; docs/bench.md) and its
  // bird's-eye mosaic: each observed cell's last state while in the map's window.
  MapMetrics map;
  std::vector<MapMosaicCell> map_mosaic;
  std::vector<SegmentRecord> segments;  // with BenchOptions::segment_records
  // With segment_records, every point of those segments: (record index, truth, the per-class
  // log densities at its reading, -inf where the class has no valid bin).
  struct SegmentPoint {
    std::uint32_t record = 0;
    TerrainClass truth = TerrainClass::unknown;
    float range_m = 0.0F;
    std::array<float, kTerrainClassCount> log_density{};
  };
  std::vector<SegmentPoint> segment_points;
  // The ground estimator against the per-return truth (scenes with vegetation or obstacles).
  ObstacleMetrics obstacles;
  // The object clusters (with --object-features).
  ObjectMetrics objects;
  double simulated_s = 0.0;
  double wall_s = 0.0;
};

// The scenario's result for one segmenter x classifier, or null when it was not run.
inline const ComboResult* find_combo(const ScenarioResult& r, pipeline::SegmenterKind s, BenchClassifier c) noexcept {
  for (const auto& k : r.combos) {
    if (k.segmenter == s && k.classifier == c) return &k;
  }
  return nullptr;
}

// Runs one scenario. Errors: training failed, the driver did not start, and so on, with
// a message.
Detailed<ScenarioResult> run_scenario(const world::Scene& scene, const BenchOptions& options);

}  // namespace footing::bench::hil
