// footing-bench: runs the on-board pipeline through the simulated HAL on built-in or
// custom scenarios and writes the accuracy tables, overlays, CAN traces and fault report.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/bench/hil/report.hpp"
#include "footing/sim/world/scene.hpp"

using namespace footing;
using namespace footing::bench;
namespace world = footing::sim::world;

namespace {

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: footing-bench --scenario NAME|FILE.yaml|all [--segmenter laser|intensity|cloud|color]\n"
               "                     [--classifier simple|majority|probability-vote|likelihood]\n"
               "                     [--faults SPEC] [--seed N] [--duration S] [--camera yuyv|mjpeg]\n"
               "                     --report DIR\n\n"
               "Runs the on-board pipeline through the simulated HAL (real Hokuyo driver on SCIP bytes,\n"
               "real camera decode, simulated CAN) on a scenario and scores it against ground truth.\n"
               "--scenario may be given several times; 'all' runs the five built-in scenarios\n"
               "(sidewalk1 sidewalk2 outdoor1 outdoor2 outdoor3). Without --segmenter/--classifier\n"
               "every combination is evaluated (the paper's Figs. 3-7).\n"
               "--faults: comma-separated KIND@SECONDS[:ARG], KIND one of corrupt, checksum, drop\n"
               "  (ARG: scans affected), unplug, camera-stall, bus-off (ARG: duration in s, default 0.5).\n"
               "Exit status: 0 when every fault assertion passed, 1 when one failed, 2 on bad usage.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios;
  std::string report_dir, faults;
  hil::BenchOptions opt;
  bool seg_given = false, cls_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "footing-bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--scenario") {
      const std::string s = value();
      if (s == "all") {
        for (const auto n : world::kBuiltinScenarios) scenarios.emplace_back(n);
      } else {
        scenarios.push_back(s);
      }
    } else if (a == "--segmenter") {
      const std::string s = value();
      if (!seg_given) opt.segmenters.clear();
      seg_given = true;
      if (s == "laser") opt.segmenters.push_back(pipeline::SegmenterKind::laser);
      else if (s == "intensity") opt.segmenters.push_back(pipeline::SegmenterKind::intensity);
      else if (s == "cloud") opt.segmenters.push_back(pipeline::SegmenterKind::cloud);
      else if (s == "color") opt.segmenters.push_back(pipeline::SegmenterKind::color);
      else {
        std::fprintf(stderr, "footing-bench: --segmenter: unknown '%s'\n", s.c_str());
        return 2;
      }
    } else if (a == "--classifier") {
      const std::string s = value();
      if (!cls_given) opt.classifiers.clear();
      cls_given = true;
      if (s == "simple") opt.classifiers.push_back(hil::BenchClassifier::simple);
      else if (s == "majority") opt.classifiers.push_back(hil::BenchClassifier::majority);
      else if (s == "probability-vote") opt.classifiers.push_back(hil::BenchClassifier::probability_vote);
      else if (s == "likelihood") opt.classifiers.push_back(hil::BenchClassifier::likelihood);
      else {
        std::fprintf(stderr, "footing-bench: --classifier: unknown '%s'\n", s.c_str());
        return 2;
      }
    } else if (a == "--faults") {
      faults = value();
    } else if (a == "--seed") {
      opt.seed = std::strtoull(value().c_str(), nullptr, 10);
    } else if (a == "--duration") {
      opt.duration_s = std::strtod(value().c_str(), nullptr);
    } else if (a == "--camera") {
      const std::string s = value();
      if (s == "yuyv") opt.camera_format = hal::PixelFormat::yuyv;
      else if (s == "mjpeg") opt.camera_format = hal::PixelFormat::mjpeg;
      else {
        std::fprintf(stderr, "footing-bench: --camera: unknown '%s'\n", s.c_str());
        return 2;
      }
    } else if (a == "--report") {
      report_dir = value();
    } else {
      std::fprintf(stderr, "footing-bench: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (scenarios.empty() || report_dir.empty()) {
    usage(stderr);
    return 2;
  }
  std::string err;
  auto parsed = hil::parse_faults(faults, &err);
  if (!parsed) {
    std::fprintf(stderr, "footing-bench: %s\n", err.c_str());
    return 2;
  }
  opt.faults = *parsed;
  opt.progress = isatty(STDERR_FILENO) != 0;

  std::vector<hil::ScenarioResult> results;
  for (const auto& name : scenarios) {
    auto scene = world::load_scenario(name);
    if (!scene) {
      std::fprintf(stderr, "footing-bench: %s\n", scene.error().message.c_str());
      return 2;
    }
    auto r = hil::run_scenario(*scene, opt, &err);
    if (!r) {
      std::fprintf(stderr, "footing-bench: %s: %s\n", name.c_str(), err.c_str());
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
    std::printf("%-10s best %-28s %5.1f %%  streaming %5.1f %%  latency p99 %.2f ms  (%.1f s simulated, %.1f s)\n",
                r->scenario.c_str(), best_name.c_str(), 100.0 * best, 100.0 * r->streaming.accuracy(),
                hil::percentile(r->latency_ms, 99), r->simulated_s, r->wall_s);
    results.push_back(std::move(*r));
  }
  if (!hil::write_report(report_dir, results, opt, &err)) {
    std::fprintf(stderr, "footing-bench: %s\n", err.c_str());
    return 1;
  }
  int failed = 0;
  for (const auto& r : results) {
    for (const auto& f : r.faults) failed += f.passed ? 0 : 1;
    if (r.corrupted_scans_used > 0) ++failed;
  }
  std::printf("report: %s (metrics.csv, table.md, chart.png, overlays, CAN traces, faults.md)\n", report_dir.c_str());
  if (!opt.faults.empty()) std::printf("faults: %d assertion(s) failed\n", failed);
  return failed == 0 ? 0 : 1;
}
