// footing-localise: issue 19's route protocol on the simulator (docs/localisation.md, "The
// route protocol"). Each route is run several times (other seeds, lighting and speeds)
// through the HIL bench; every run leaves a map of the whole route and the particle
// filter's observations; each run's observations are then localised on every other run's
// map, with drifting odometry, and judged against the true poses.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/sim/world/scene.hpp"
#include "footing/sim/world/world.hpp"
#include "footing/tool/run_tool.hpp"
#include "route_protocol.hpp"
#include "run_files.hpp"

using namespace footing;
using namespace footing::bench;
namespace world = footing::sim::world;
namespace lp = footing::bench::localisation_protocol;

namespace {

struct Options {
  std::vector<std::string> routes;
  std::string report_dir;
  int runs = 4;
  double route_length_m = 50.0;
  std::size_t particles = 2000;
  float kappa = 0.5F;
  // 8: chosen on object_park's runs (docs/localisation.md, "The route protocol": 1 of 12
  // tests at 1, 11 at 2, 12 at 4, 8 and 16, 8 at 64; 8 had the smallest worst error),
  // object_street held out.
  float weight_exponent = 8.0F;
  float success_radius_m = 0.5F;
  std::uint64_t seed = 1;
  std::uint64_t training_per_material = 150'000;
  int half_window_steps = 360;
  std::string from_runs;  // a report directory whose runs/ to localise on again
  std::vector<float> observe{-3.5F, 4.0F, -4.0F, 4.0F, 0.25F};  // x0 x1 y0 y1 spacing: all that is kept
};

// A run of a route: another seed (sensor noise, the intensity model's training set,
// texture), speed and light. Each departs from the scene in a physically plausible way.
struct RunVariant {
  const char* name;
  double speed_factor;
  void (*light)(world::Lighting&);
};
const RunVariant kVariants[] = {
    {"as-scene", 1.0, [](world::Lighting&) {}},
    {"slow-clouds", 0.75,
     [](world::Lighting& l) {  // passing clouds: the sun dims to 40 % and back every 12 s
       l.cloud_period_s = 12.0;
       l.cloud_depth = 0.6;
     }},
    {"fast-low-sun", 1.25,
     [](world::Lighting& l) {  // an evening sun from another side
       l.sun_elevation_rad = 0.35;
       l.sun_azimuth_rad += 1.2;
     }},
    {"overcast", 1.0,
     [](world::Lighting& l) {  // half the direct sun, less sky, the camera's gain up
       l.sun_intensity *= 0.5;
       l.ambient *= 0.8;
       l.exposure *= 1.2;
     }},
};
// What a run keeps of the live terrain map at each observation: the whole 8 m window but
// its edges (3.5 m behind to 4 m ahead, 4 m either side) every 0.25 m; a test uses the part
// --observe selects (docs/localisation.md, "The route protocol").
const localisation::ObservationGrid kCaptureGrid{};  // terrain_observation.hpp's default
constexpr int kMaxRuns = static_cast<int>(sizeof(kVariants) / sizeof(kVariants[0]));

void define_options(CLI::App& app, Options& o) {
  app.add_option("--report", o.report_dir,
                 "directory for localisation.csv, localisation_tests.csv, "
                 "localisation.md and the particle pictures")
      ->type_name("DIR")
      ->required();
  app.add_option("--route", o.routes,
                 "a built-in scenario or scene file walked as a route; repeatable (default: object_park "
                 "object_street)")
      ->type_name("NAME|FILE.yaml")
      ->allow_extra_args(false);
  app.add_option("--runs", o.runs,
                 "runs per route (each localised on every other's map: runs x (runs - 1) tests)")
      ->type_name("N")
      ->check(CLI::Range(2, kMaxRuns))
      ->capture_default_str();
  app.add_option("--route-length", o.route_length_m,
                 "metres walked per run (the duration is this over the run's speed)")
      ->type_name("M")
      ->check(CLI::Range(1.0, 500.0))
      ->capture_default_str();
  app.add_option("--particles", o.particles, "particles")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--kappa", o.kappa, "w = kappa w_terrain + (1 - kappa) w_height")
      ->type_name("K")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option(
         "--weight-exponent", o.weight_exponent,
         "each update multiplies a weight by w^K (1: 003's weight; ParticleFilterConfig::weight_exponent)")
      ->type_name("K")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  app.add_option("--success-radius", o.success_radius_m,
                 "a test succeeds when the estimate stays this close to the truth")
      ->type_name("M")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "first run's seed (run k: seed + k)")
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--training-per-material", o.training_per_material,
                 "readings per material for each run's intensity model")
      ->type_name("N")
      ->check(CLI::Range(1000, 10'000'000))
      ->capture_default_str();
  app.add_option("--scan-half-window", o.half_window_steps,
                 "the laser's scan window in steps either side of the front")
      ->type_name("STEPS")
      ->check(CLI::Range(16, 540))
      ->capture_default_str();
  app.add_option(
         "--observe", o.observe,
         "the part of each kept observation a test weighs in: the robot-frame rectangle X0..X1 ahead, "
         "Y0..Y1 left, every SPACING m (a multiple of the kept 0.25 m; the kept rectangle is -3.5..4 "
         "x -4..4)")
      ->type_name("X0 X1 Y0 Y1 SPACING")
      ->expected(5)
      ->capture_default_str();
  app.add_option("--from-runs", o.from_runs,
                 "localise on the runs an earlier report kept (DIR/runs/ROUTE_runK.ftlm and "
                 "_observations.csv) instead of simulating them")
      ->type_name("DIR");
}

// The route's rectangle: the robot's path over the run, widened by the window's half side
// (cells the terrain map holds beside the robot) and the observation grid's reach.
localisation::RouteMapBounds route_bounds(const world::Scene& scene, double duration_s, float cell_m) {
  const world::World w(scene);
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (double t = 0.0; t <= duration_s + 0.5; t += 0.25) {
    const Eigen::Vector3d p = w.robot_pose(static_cast<Nanoseconds>(t * 1e9)).translation();
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  const double margin = 4.5;  // the 8 m window's half side and a little
  return {x0 - margin, y0 - margin, x1 + margin, y1 + margin, cell_m};
}

std::string safe(std::string s) {
  for (char& c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) c = '_';
  }
  return s;
}

int run(const Options& o) {
  std::vector<std::string> routes = o.routes;
  if (routes.empty()) {
    for (const auto n : world::kObjectScenarios) routes.emplace_back(n);
  }
  std::error_code ec;
  std::filesystem::create_directories(o.report_dir + "/runs", ec);
  if (ec) {
    std::fprintf(stderr, "footing-localise: %s: %s\n", o.report_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const std::string summary_path = o.report_dir + "/localisation.csv";
  const std::string tests_path = o.report_dir + "/localisation_tests.csv";
  std::ofstream summary(summary_path), tests(tests_path), track(o.report_dir + "/localisation_track.csv");
  track << "route,map_run,test_run,t_s,true_x_m,true_y_m,true_yaw_rad,estimate_x_m,estimate_y_m,"
           "estimate_yaw_rad,odometry_x_m,odometry_y_m,error_m,error_along_m,error_across_m,spread_m,ess_"
           "fraction,cells\n";
  summary << "route,tests,succeeded,median_update_ms\n";
  tests << "route,map_run,test_run,succeeded,updates,max_error_m,final_error_m,odometry_max_error_m,"
           "first_failure_s,median_update_ms,mean_cells,final_spread_m,final_ess_fraction,resamples,no_"
           "information\n";
  std::ofstream md(o.report_dir + "/localisation.md");
  md << "| route | tests | succeeded | median update (ms) | worst max error (m) | dead reckoning's worst (m) "
        "|\n"
        "| --- | ---: | ---: | ---: | ---: | ---: |\n";
  const bool progress = isatty(STDERR_FILENO) != 0;

  for (const std::string& route : routes) {
    auto scene = world::load_scenario(route);
    if (!scene) {
      std::fprintf(stderr, "footing-localise: %s\n", scene.error().message.c_str());
      return 1;
    }
    // The runs.
    std::vector<hil::LocalisationCapture> runs(static_cast<std::size_t>(o.runs));
    for (int k = 0; k < o.runs; ++k) {
      const RunVariant& v = kVariants[k];
      world::Scene s = *scene;
      s.robot.speed_mps *= v.speed_factor;
      v.light(s.lighting);
      if (!(s.robot.speed_mps > 0.0)) {
        std::fprintf(stderr, "footing-localise: %s: the robot stands (robot.speed_mps 0): not a route\n",
                     route.c_str());
        return 1;
      }
      hil::LocalisationCapture& cap = runs[static_cast<std::size_t>(k)];
      const std::string stem = o.report_dir + "/runs/" + safe(scene->name) + "_run" + std::to_string(k + 1);
      if (!o.from_runs.empty()) {
        const std::string from = o.from_runs + "/runs/" + safe(scene->name) + "_run" + std::to_string(k + 1);
        if (auto rd = lp::read_run(from, cap); !rd) {
          std::fprintf(stderr, "footing-localise: %s\n", rd.error().message.c_str());
          return 1;
        }
        std::printf("%s run %d: %zu observations from %s, map %u x %u cells\n", route.c_str(), k + 1,
                    cap.observations.size(), from.c_str(), cap.route_map.width, cap.route_map.height);
        if (from != stem) {
          if (auto wr = lp::write_run(stem, cap); !wr) {
            std::fprintf(stderr, "footing-localise: %s\n", wr.error().message.c_str());
            return 1;
          }
        }
        continue;
      }
      hil::BenchOptions opt;
      opt.segmenters.clear();  // no batch table: the streaming pipeline makes the map
      opt.classifiers.clear();
      opt.seed = o.seed + static_cast<std::uint64_t>(k);
      opt.duration_s = o.route_length_m / s.robot.speed_mps;
      opt.training_per_material = o.training_per_material;
      opt.half_window_steps = o.half_window_steps;
      opt.progress = progress;
      auto map = localisation::make_route_map(route_bounds(s, opt.duration_s, 0.04F));
      if (!map) {
        std::fprintf(stderr, "footing-localise: %s: route map: %s\n", route.c_str(),
                     map.error().message.c_str());
        return 1;
      }
      cap.route_map = std::move(*map);
      cap.route_map.note = route + " run " + std::to_string(k + 1) + " (" + v.name + ", seed " +
                           std::to_string(opt.seed) + ")";
      cap.grid = kCaptureGrid;
      opt.localisation = &cap;
      auto res = hil::run_scenario(s, opt);
      if (!res) {
        std::fprintf(stderr, "footing-localise: %s run %d: %s\n", route.c_str(), k + 1,
                     res.error().message.c_str());
        return 1;
      }
      if (auto wr = lp::write_run(stem, cap); !wr) {
        std::fprintf(stderr, "footing-localise: %s\n", wr.error().message.c_str());
        return 1;
      }
      std::size_t observed = 0;
      for (const std::uint8_t f : cap.route_map.flags) observed += f != 0 ? 1U : 0U;
      std::printf(
          "%s run %d (%s, %.2f m/s, seed %llu): %zu observations (%llu empty), map %u x %u cells, %zu "
          "with evidence, %llu window cells off the route map, %llu cells truncated, %.0f s simulated in "
          "%.0f s\n",
          route.c_str(), k + 1, v.name, s.robot.speed_mps, static_cast<unsigned long long>(opt.seed),
          cap.observations.size(), static_cast<unsigned long long>(cap.empty_observations),
          cap.route_map.width, cap.route_map.height, observed,
          static_cast<unsigned long long>(cap.cells_outside_route),
          static_cast<unsigned long long>(cap.truncated_cells), res->simulated_s, res->wall_s);
      std::fflush(stdout);
    }
    // What the tests weigh in of each run's observations.
    const localisation::ObservationGrid part{o.observe[0], o.observe[1], o.observe[2], o.observe[3],
                                             o.observe[4]};
    std::vector<std::vector<hil::CapturedObservation>> observed;
    for (const hil::LocalisationCapture& r : runs) {
      observed.push_back(lp::select_cells(r.observations, kCaptureGrid, part));
    }
    // The tests: every run on every other run's map.
    int n_tests = 0, n_ok = 0;
    std::vector<double> update_ms;
    double worst = 0.0, worst_odometry = 0.0;
    lp::TestResult worst_result;
    std::size_t worst_map = 0;
    for (std::size_t m = 0; m < runs.size(); ++m) {
      localisation::ParticleFilterConfig fc;
      fc.particles = o.particles;
      fc.kappa = o.kappa;
      fc.weight_exponent = o.weight_exponent;
      fc.seed = static_cast<std::uint32_t>(o.seed * 1000 + m);
      auto filter = localisation::ParticleFilter::create(runs[m].route_map, fc);
      if (!filter) {
        std::fprintf(stderr, "footing-localise: %s map of run %zu: %s\n", route.c_str(), m + 1,
                     filter.error().message.c_str());
        return 1;
      }
      for (std::size_t t = 0; t < runs.size(); ++t) {
        if (t == m) continue;
        lp::TestConfig tc;
        tc.success_radius_m = o.success_radius_m;
        tc.seed = static_cast<std::uint32_t>(o.seed * 7919 + m * 31 + t);
        auto r = lp::run_test(*filter, observed[t], tc);
        if (!r) {
          std::fprintf(stderr, "footing-localise: %s run %zu on map %zu: %s\n", route.c_str(), t + 1, m + 1,
                       r.error().message.c_str());
          return 1;
        }
        ++n_tests;
        n_ok += r->succeeded ? 1 : 0;
        update_ms.push_back(r->median_update_ms);
        const lp::TrackPoint& last = r->track.back();
        char line[512];
        std::snprintf(line, sizeof line,
                      "%s,%zu,%zu,%d,%zu,%.3f,%.3f,%.3f,%.2f,%.3f,%.1f,%.3f,%.3f,%llu,%llu\n",
                      scene->name.c_str(), m + 1, t + 1, r->succeeded ? 1 : 0, r->updates, r->max_error_m,
                      r->final_error_m, r->odometry_max_error_m, r->first_failure_s, r->median_update_ms,
                      r->mean_cells, double(last.spread_m), double(last.ess_fraction),
                      static_cast<unsigned long long>(r->counts.resamples),
                      static_cast<unsigned long long>(r->counts.no_information));
        tests << line;
        for (const lp::TrackPoint& p : r->track) {
          // The error along and across the true heading (the route's direction).
          const float ex = p.estimate.x_m - p.truth.x_m, ey = p.estimate.y_m - p.truth.y_m;
          const float c = std::cos(p.truth.yaw_rad), sn = std::sin(p.truth.yaw_rad);
          char row[400];
          std::snprintf(
              row, sizeof row,
              "%s,%zu,%zu,%.3f,%.3f,%.3f,%.4f,%.3f,%.3f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%u\n",
              scene->name.c_str(), m + 1, t + 1, p.t_s, double(p.truth.x_m), double(p.truth.y_m),
              double(p.truth.yaw_rad), double(p.estimate.x_m), double(p.estimate.y_m),
              double(p.estimate.yaw_rad), double(p.odometry.x_m), double(p.odometry.y_m), double(p.error_m),
              double(c * ex + sn * ey), double(-sn * ex + c * ey), double(p.spread_m), double(p.ess_fraction),
              p.cells);
          track << row;
        }
        std::printf(
            "  run %zu on map %zu: %s, max error %.2f m (dead reckoning %.2f m), final %.2f m, %.2f "
            "ms/update\n",
            t + 1, m + 1, r->succeeded ? "succeeded" : "FAILED", r->max_error_m, r->odometry_max_error_m,
            r->final_error_m, r->median_update_ms);
        worst_odometry = std::max(worst_odometry, r->odometry_max_error_m);
        if (n_tests == 1 || r->max_error_m > worst) {
          worst = r->max_error_m;
          worst_result = std::move(*r);
          worst_map = m;
        }
      }
      if (worst_map == m && !worst_result.track.empty()) {
        const ImageRgb8 img = lp::draw_test(runs[m].route_map, *filter, worst_result, 2);
        const std::string png = o.report_dir + "/particles_" + safe(scene->name) + ".png";
        if (auto w = platform::write_png(png, img); !w) {
          std::fprintf(stderr, "footing-localise: %s\n", w.error().message.c_str());
          return 1;
        }
      }
    }
    std::sort(update_ms.begin(), update_ms.end());
    const double median = update_ms.empty() ? 0.0 : update_ms[update_ms.size() / 2];
    char line[256];
    std::snprintf(line, sizeof line, "%s,%d,%d,%.3f\n", scene->name.c_str(), n_tests, n_ok, median);
    summary << line;
    std::snprintf(line, sizeof line, "| %s | %d | %d | %.2f | %.2f | %.2f |\n", scene->name.c_str(), n_tests,
                  n_ok, median, worst, worst_odometry);
    md << line;
    std::printf(
        "%s: %d of %d tests succeeded (radius %.2f m), median update %.2f ms; picture of the worst: "
        "particles_%s.png\n",
        scene->name.c_str(), n_ok, n_tests, double(o.success_radius_m), median, safe(scene->name).c_str());
    std::fflush(stdout);
  }
  summary.flush();
  tests.flush();
  md.flush();
  track.flush();
  if (!summary || !tests || !md || !track) {
    std::fprintf(stderr, "footing-localise: %s: cannot write\n", o.report_dir.c_str());
    return 1;
  }
  std::printf("report: %s (localisation.csv, localisation_tests.csv, localisation.md, particles_*.png)\n",
              o.report_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, "footing-localise",
      "Issue 19's route protocol: runs each route several times through the HIL bench (other seeds, lighting "
      "and speeds), keeps each run's map of the whole route and its particle-filter observations, then "
      "localises every run on every other run's map with drifting odometry, and writes the success table "
      "(DIR/localisation.csv: route,tests,succeeded,median_update_ms), the tests, and a picture of the "
      "particles over the map for each route's worst test.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return run(o); });
}
