// footing-bench: runs the on-board pipeline through the simulated HAL on built-in or
// custom scenarios and writes the accuracy tables, overlays, CAN traces and fault report.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/bench/hil/obstacle_metrics.hpp"
#include "footing/bench/hil/report.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/platform/read_file.hpp"
#include "footing/sim/world/scene.hpp"
#include "footing/tool/run_tool.hpp"

using namespace footing;
using namespace footing::bench;
namespace world = footing::sim::world;

namespace {

struct Options {
  std::vector<std::string> scenarios, segmenters, classifiers;
  std::string report_dir, faults, camera, obstacle_features, obstacle_model, object_features;
  bool no_figures = false;
  std::vector<int> intensity_smooth;
  std::string intensity_linkage;
  bool intensity_raw = false;
  hil::BenchOptions bench;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option(
         "--scenario", o.scenarios,
         "a built-in scenario, a scene file, 'all' (the five paper scenarios sidewalk1 sidewalk2 "
         "outdoor1 outdoor2 outdoor3, then the three geometry scenarios kerb_road park_ditch step_ramp) "
         "or 'obstacles' (issue 15's park_edge hedge_path meadow_posts, not in 'all') or 'objects' "
         "(issue 19's object_park object_street, not in 'all'); repeatable")
      ->type_name("NAME|FILE.yaml|all|obstacles|objects")
      ->allow_extra_args(false)
      ->required();
  app.add_option("--segmenter", o.segmenters, "repeatable; default: every segmenter")
      ->type_name("laser|intensity|cloud|color")
      ->allow_extra_args(false)
      ->check(tool::one_of({"laser", "intensity", "cloud", "color"}));
  app.add_option("--classifier", o.classifiers, "repeatable; default: every classifier")
      ->type_name("simple|majority|probability-vote|likelihood")
      ->allow_extra_args(false)
      ->check(tool::one_of({"simple", "majority", "probability-vote", "likelihood"}));
  app.add_option(
         "--faults", o.faults,
         "comma-separated KIND@SECONDS[:ARG], KIND one of corrupt, checksum, drop (ARG: scans affected), "
         "unplug, camera-stall, bus-off (ARG: duration in s, default 0.5)")
      ->type_name("SPEC");
  app.add_option("--seed", o.bench.seed, "random seed")->type_name("N")->capture_default_str();
  app.add_option("--scan-half-window", o.bench.half_window_steps,
                 "the laser's scan window, in steps either side of the front step (0.25 deg each; default 128: "
                 "+-32 deg, the camera's view; 540: the whole 270 deg). Objects beside the path need a wider "
                 "window (e.g. 360: +-90 deg)")
      ->type_name("STEPS")
      ->check(CLI::Range(16, 540))
      ->capture_default_str();
  app.add_option("--duration", o.bench.duration_s, "simulated seconds per scenario")
      ->type_name("S")
      ->capture_default_str();
  app.add_option("--segment-scale", o.bench.segment_scale,
                 "Felzenszwalb on a half-size copy of each image (0.5) or the image itself (1), as "
                 "perception.segment_scale")
      ->type_name("1|0.5")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& v) -> std::string {
            return v == "1" || v == "1.0" || v == "0.5" ? std::string() : std::string("must be 1 or 0.5");
          },
          "1|0.5"));
  app.add_option("--intensity-delta", o.bench.intensity.delta,
                 "Intensity segmenter: regions join when their mean range-normalised log intensities differ "
                 "by at most this (natural-log units: 0.1 = about 10 % in remission; docs/segmentation.md)")
      ->type_name("LN")
      ->capture_default_str()
      ->check(CLI::Range(0.0F, 10.0F));
  app.add_option("--intensity-smooth", o.intensity_smooth,
                 "Intensity segmenter: median window half-widths in scan lines and steps (default 1,2: 3 lines x 5 "
                 "steps; 0,0: none)")
      ->type_name("LINES,STEPS")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Range(0, segmentation::kMaxIntensitySmoothRadius));
  app.add_option("--intensity-min-size", o.bench.intensity.min_size,
                 "Intensity segmenter: smaller regions join their most similar neighbour (0: never)")
      ->type_name("POINTS")
      ->capture_default_str();
  app.add_option("--intensity-linkage", o.intensity_linkage,
                 "Intensity segmenter: join regions by their mean (region-mean) or by any two neighbouring "
                 "points within delta (points: the paper's rule)")
      ->type_name("region-mean|points")
      ->check(tool::one_of({"region-mean", "points"}));
  app.add_flag("--intensity-raw", o.intensity_raw,
               "Intensity segmenter: no range normalisation (ln of the raw intensity), for comparison");
  app.add_option("--camera", o.camera, "the simulated camera's pixel format")
      ->type_name("yuyv|mjpeg")
      ->check(tool::one_of({"yuyv", "mjpeg"}));
  app.add_option("--report", o.report_dir, "where the tables, overlays, CAN traces and fault report go")
      ->type_name("DIR")
      ->required();
  app.add_flag("--segments", o.bench.segment_records,
               "also write segments_<s>.csv: every Color segment of every sweep as the likelihood classifier saw "
               "it (points by true class, label, margin, mean log density per class; docs/file-formats.md)");
  app.add_option("--obstacle-features", o.obstacle_features,
                 "write paper 001's features f1..f23 of every return the ground estimator calls obstacle, "
                 "with its true kind and object, for scenes with vegetation or obstacles (docs/file-formats.md, "
                 "\"Obstacle features CSV\")")
      ->type_name("FILE.csv");
  app.add_option("--object-features", o.object_features,
                 "write one row per object cluster of every sweep (perception/objects' clusters of the ground "
                 "estimator's obstacle points, their features and true class), for scenes with vegetation or "
                 "obstacles: footing_train_objects.py's table (docs/file-formats.md, \"Object features CSV\")")
      ->type_name("FILE.csv");
  app.add_option("--obstacle-model", o.obstacle_model,
                 "the soft/hard obstacle classifier's model (footing-train-obstacles; docs/file-formats.md, "
                 "\"Obstacle model file\"): fills obstacle_metrics.csv's accuracy, recall_soft, recall_hard and "
                 "hard_as_soft_near. Train it on another run (seed, duration or scenarios) than the one it scores")
      ->type_name("MODEL.fobs");
  app.add_flag("--no-figures", o.no_figures,
               "do not run bench/hil/tools/report_figures.py (matplotlib) at the end: the report keeps the "
               "bench's own quick-look PNGs and the figures' data files");
}

int run_bench(const Options& o) {
  std::vector<std::string> scenarios;
  for (const std::string& s : o.scenarios) {
    if (s == "all") {
      for (const auto n : world::kBuiltinScenarios) scenarios.emplace_back(n);
      for (const auto n : world::kGeometryScenarios) scenarios.emplace_back(n);
    } else if (s == "obstacles") {
      for (const auto n : world::kObstacleScenarios) scenarios.emplace_back(n);
    } else if (s == "objects") {
      for (const auto n : world::kObjectScenarios) scenarios.emplace_back(n);
    } else {
      scenarios.push_back(s);
    }
  }
  const std::string& report_dir = o.report_dir;
  const std::string& faults = o.faults;
  hil::BenchOptions opt = o.bench;
  if (!o.segmenters.empty()) opt.segmenters.clear();
  for (const std::string& s : o.segmenters) {
    if (s == "laser") opt.segmenters.push_back(pipeline::SegmenterKind::laser);
    if (s == "intensity") opt.segmenters.push_back(pipeline::SegmenterKind::intensity);
    if (s == "cloud") opt.segmenters.push_back(pipeline::SegmenterKind::cloud);
    if (s == "color") opt.segmenters.push_back(pipeline::SegmenterKind::color);
  }
  if (!o.classifiers.empty()) opt.classifiers.clear();
  for (const std::string& s : o.classifiers) {
    if (s == "simple") opt.classifiers.push_back(hil::BenchClassifier::simple);
    if (s == "majority") opt.classifiers.push_back(hil::BenchClassifier::majority);
    if (s == "probability-vote") opt.classifiers.push_back(hil::BenchClassifier::probability_vote);
    if (s == "likelihood") opt.classifiers.push_back(hil::BenchClassifier::likelihood);
  }
  if (o.intensity_smooth.size() == 2) {
    opt.intensity.smooth_lines = o.intensity_smooth[0];
    opt.intensity.smooth_steps = o.intensity_smooth[1];
  }
  if (o.intensity_linkage == "points") opt.intensity.linkage = segmentation::IntensityLinkage::points;
  if (o.intensity_linkage == "region-mean") opt.intensity.linkage = segmentation::IntensityLinkage::region_mean;
  opt.intensity_normalise = !o.intensity_raw;
  if (o.camera == "yuyv") opt.camera_format = hal::PixelFormat::yuyv;
  if (o.camera == "mjpeg") opt.camera_format = hal::PixelFormat::mjpeg;
  auto parsed = hil::parse_faults(faults);
  if (!parsed) throw tool::UsageError(parsed.error().message);
  opt.faults = *parsed;
  opt.progress = isatty(STDERR_FILENO) != 0;
  std::ofstream features;
  if (!o.obstacle_features.empty()) {
    features.open(o.obstacle_features);
    features << hil::obstacle_features_preamble();
    if (!features) {
      std::fprintf(stderr, "footing-bench: %s: cannot write\n", o.obstacle_features.c_str());
      return 1;
    }
    opt.obstacle_features = &features;
  }

  std::ofstream object_features;
  if (!o.object_features.empty()) {
    object_features.open(o.object_features);
    object_features << hil::object_features_preamble(!o.obstacle_model.empty());
    if (!object_features) {
      std::fprintf(stderr, "footing-bench: %s: cannot write\n", o.object_features.c_str());
      return 1;
    }
    opt.object_features = &object_features;
  }

  obstacles::ObstacleModel obstacle_model;
  if (!o.obstacle_model.empty()) {
    auto bytes = platform::read_file(o.obstacle_model, 64U << 20U);
    if (!bytes) {
      std::fprintf(stderr, "footing-bench: %s\n", bytes.error().message.c_str());
      return 1;
    }
    auto model = obstacles::decode_obstacle_model(platform::as_bytes(*bytes));
    if (!model) {
      std::fprintf(stderr, "footing-bench: %s: %s\n", o.obstacle_model.c_str(), model.error().message.c_str());
      return 1;
    }
    obstacle_model = std::move(*model);
    opt.obstacle_model = &obstacle_model;
  }

  std::vector<hil::ScenarioResult> results;
  for (const auto& name : scenarios) {
    auto scene = world::load_scenario(name);
    if (!scene) {
      std::fprintf(stderr, "footing-bench: %s\n", scene.error().message.c_str());
      return 2;
    }
    auto r = hil::run_scenario(*scene, opt);
    if (!r) {
      std::fprintf(stderr, "footing-bench: %s: %s\n", name.c_str(), r.error().message.c_str());
      return 1;
    }
    double best = 0.0;
    std::string best_name;
    for (const auto& c : r->combos) {
      if (c.accuracy() > best) {
        best = c.accuracy();
        best_name = std::string(hil::to_string(c.segmenter)) + "+" + hil::to_string(c.classifier);
      }
    }
    std::printf(
        "%-10s best %-28s %5.1f %%  streaming %5.1f %%  latency p99 %.2f ms  (%.1f s simulated, %.1f s)\n",
        r->scenario.c_str(), best_name.c_str(), 100.0 * best, 100.0 * r->streaming.accuracy(),
        hil::percentile(r->latency_ms, 99), r->simulated_s, r->wall_s);
    // The weakest class (lowest F1) of Color + likelihood and of the streaming labels.
    for (const hil::ComboResult* c : {hil::find_combo(*r, pipeline::SegmenterKind::color, hil::BenchClassifier::likelihood),
                                      static_cast<const hil::ComboResult*>(&r->streaming)}) {
      if (c == nullptr) continue;
      const auto w = hil::weakest_class(*c);
      const hil::ClassQuality q = w ? hil::class_quality(*c, *w) : hil::ClassQuality{};
      std::printf("%-10s   %-22s macro-F1 %.3f  weakest %-8s precision %.2f recall %.2f\n", "",
                  c == &r->streaming ? "streaming" : "color+likelihood", hil::macro_f1(*c),
                  w ? std::string(to_string(*w)).c_str() : "none", q.precision, q.recall);
    }
    if (r->obstacles.evaluated) {
      const auto& m = r->obstacles;
      std::printf(
          "%-10s ground kept %.4f (%llu)  obstacles rejected %.4f (soft %llu, hard %llu)  sweeps %llu refused "
          "%llu  dropped: no truth %llu, no point %llu/%llu/%llu\n",
          r->scenario.c_str(), m.ground_inlier_kept(), static_cast<unsigned long long>(m.ground),
          m.obstacle_rejected(), static_cast<unsigned long long>(m.soft), static_cast<unsigned long long>(m.hard),
          static_cast<unsigned long long>(m.sweeps), static_cast<unsigned long long>(m.refused),
          static_cast<unsigned long long>(m.no_truth), static_cast<unsigned long long>(m.no_point_ground),
          static_cast<unsigned long long>(m.no_point_soft), static_cast<unsigned long long>(m.no_point_hard));
      if (m.classified_run) {
        std::printf(
            "%-10s soft/hard accuracy %.4f  soft recall %.4f precision %.4f  hard recall %.4f precision %.4f  "
            "near-zone hard %llu, reported soft or free %llu\n",
            r->scenario.c_str(), m.soft_hard_accuracy(), m.recall(1), m.precision(1), m.recall(2), m.precision(2),
            static_cast<unsigned long long>(m.hard_near), static_cast<unsigned long long>(m.hard_near_soft_or_free));
      }
      if (opt.obstacle_features != nullptr) {
        std::printf("%-10s obstacle features: %llu rows, %llu obstacle points without truth left out\n",
                    r->scenario.c_str(), static_cast<unsigned long long>(m.feature_rows),
                    static_cast<unsigned long long>(m.feature_no_truth));
      }
    }
    if (const auto& m = r->objects; m.evaluated) {
      std::string by_class;
      for (const ObjectClass c : kObjectClasses) {
        by_class += " " + std::string(to_string(c)) + " " + std::to_string(m.clusters_by_class[static_cast<std::size_t>(c)]);
      }
      std::printf(
          "%-10s objects: %llu sweeps, %llu clusters (unknown %llu%s), purity %.4f, %llu rows; dropped: %llu small "
          "clusters (%llu points), %llu large, %llu overflow, %llu non-finite points, %llu refused sweeps, %llu "
          "feature failures, %llu rows with a non-finite feature\n",
          r->scenario.c_str(), static_cast<unsigned long long>(m.sweeps), static_cast<unsigned long long>(m.clusters),
          static_cast<unsigned long long>(m.clusters_by_class[0]), by_class.c_str(),
          m.members ? static_cast<double>(m.pure_members) / static_cast<double>(m.members) : 0.0,
          static_cast<unsigned long long>(m.rows), static_cast<unsigned long long>(m.small_clusters),
          static_cast<unsigned long long>(m.small_points), static_cast<unsigned long long>(m.large_clusters),
          static_cast<unsigned long long>(m.overflow_clusters), static_cast<unsigned long long>(m.invalid_points),
          static_cast<unsigned long long>(m.refused_sweeps), static_cast<unsigned long long>(m.feature_failures),
          static_cast<unsigned long long>(m.rows_not_finite));
    }
    results.push_back(std::move(*r));
  }
  if (auto w = hil::write_report(report_dir, results, opt); !w) {
    std::fprintf(stderr, "footing-bench: %s\n", w.error().message.c_str());
    return 1;
  }
  if (auto w = hil::write_obstacle_metrics(report_dir, results); !w) {
    std::fprintf(stderr, "footing-bench: %s\n", w.error().message.c_str());
    return 1;
  }
  if (object_features.is_open()) {
    object_features.close();
    if (!object_features) {
      std::fprintf(stderr, "footing-bench: %s: write failed\n", o.object_features.c_str());
      return 1;
    }
    // The object classifier's scores per scenario (cross-validated, held out against the
    // run's other scenarios): DIR/object_metrics.csv, by sklearn in a child process.
    const std::string python = "/usr/bin/python3", script = hil::default_object_metrics_script();
    const std::string later = python + " " + script + " --features-csv " + o.object_features + " --out " + report_dir;
    if (::access(python.c_str(), X_OK) != 0) {
      std::printf("object metrics: skipped (no %s); score them later with: %s\n", python.c_str(), later.c_str());
    } else {
      std::fflush(stdout);
      int status = 0;
      const std::string e =
          hil::run_python(python, {script, "--features-csv", o.object_features, "--out", report_dir}, status);
      if (!e.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "footing-bench: object metrics: %s failed (%s); rerun: %s\n", script.c_str(),
                     e.empty() ? hil::exit_description(status).c_str() : e.c_str(), later.c_str());
        return 1;
      }
    }
  }
  if (features.is_open()) {
    features.flush();
    if (!features) {
      std::fprintf(stderr, "footing-bench: %s: write failed\n", o.obstacle_features.c_str());
      return 1;
    }
  }
  int failed = 0;
  for (const auto& r : results) {
    for (const auto& f : r.faults) failed += f.passed ? 0 : 1;
    if (r.corrupted_scans_used > 0) ++failed;
  }
  std::printf(
      "report: %s (metrics.csv, table.md, chart.png, overlays, bird's-eye views, CAN traces, faults.md)\n",
      report_dir.c_str());
  if (o.no_figures) {
    std::printf("figures: not drawn (--no-figures); draw them with: /usr/bin/python3 %s %s\n",
                hil::default_figures_script(), report_dir.c_str());
  } else {
    std::fflush(stdout);  // the script's line comes after ours
    const hil::FiguresResult fig = hil::render_figures(report_dir);
    if (!fig.message.empty()) std::printf("%s\n", fig.message.c_str());
    if (fig.outcome == hil::FiguresOutcome::failed) return 1;
  }
  if (!opt.faults.empty()) std::printf("faults: %d assertion(s) failed\n", failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, "footing-bench",
      "Runs the on-board pipeline through the simulated HAL (real Hokuyo driver on SCIP bytes, real camera "
      "decode, simulated CAN) on a scenario and scores it against ground truth. Without "
      "--segmenter/--classifier "
      "every combination is evaluated (the paper's Figs. 3-7). Exit status 1 also when a fault assertion "
      "failed.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return run_bench(o); });
}
