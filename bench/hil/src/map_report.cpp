// See footing/bench/hil/map_report.hpp.
#include "footing/bench/hil/map_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "footing/core/terrain_class.hpp"

namespace footing::bench::hil {

namespace {

constexpr std::array<const char*, 4> kLayerNames = {"cellwise", "temporal", "spatial", "spatio_temporal"};
constexpr std::array<const char*, 5> kNegNames = {"unknown", "free", "rough", "obstacle", "gap"};

// A value with 4 decimals; empty when there is none (NaN).
std::string num(double v) {
  if (std::isnan(v)) return {};
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

// Percent with one decimal for table.md; "-" when there is none.
std::string pct(double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * v);
  return buf;
}

std::string metres(double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", v);
  return buf;
}

std::array<const CellClassScore*, 4> layers(const MapMetrics& m) {
  return {&m.cellwise, &m.temporal, &m.spatial, &m.spatio_temporal};
}

}  // namespace

std::string map_metrics_header() {
  std::string h =
      "scenario,cellwise,temporal,spatial,spatio_temporal,min_class_recall,elevation_rmse_m,"
      "negotiability_tpr_free,negotiability_tpr_obstacle,negotiability_fpr,min_step_report_m,min_gap_report_"
      "m,"
      "false_obstacle_rate";
  for (const char* l : kLayerNames) {
    for (const auto c : kMaterials) {
      h += std::string(",precision_") + l + "_" + std::string(to_string(c));
      h += std::string(",recall_") + l + "_" + std::string(to_string(c));
    }
  }
  for (std::size_t n = 1; n < 5; ++n) h += std::string(",tpr_") + kNegNames[n] + ",fpr_" + kNegNames[n];
  h += ",max_step_error_m,steps,steps_reached,steps_reported,gaps,gaps_reached,gaps_reported,"
       "gait_handled,gait_features,flat_decisions,flat_stops,cells_scored,evaluations";
  return h;
}

std::string map_metrics_row(const ScenarioResult& r) {
  const MapMetrics& m = r.map;
  std::string s = r.scenario;
  const auto add = [&](const std::string& v) { s += "," + v; };
  add(num(m.cellwise.accuracy()));
  add(num(m.temporal.accuracy()));
  add(num(m.spatial.accuracy()));
  add(num(m.spatio_temporal.accuracy()));
  add(num(m.spatio_temporal.min_recall()));
  add(num(m.elevation_rmse_m()));
  add(num(m.tpr(1)));
  add(num(m.tpr(3)));
  add(num(m.max_fpr()));
  add(num(m.min_report_m(false)));
  add(num(m.min_report_m(true)));
  add(num(m.false_obstacle_rate()));
  for (const CellClassScore* l : layers(m)) {
    for (std::size_t k = 0; k < 4; ++k) {
      add(num(l->precision(k)));
      add(num(l->recall(k)));
    }
  }
  for (std::size_t n = 1; n < 5; ++n) {
    add(num(m.tpr(n)));
    add(num(m.fpr(n)));
  }
  add(num(m.max_step_error_m()));
  std::array<std::uint64_t, 6> f{};  // steps, reached, reported; gaps, reached, reported
  for (const auto& o : m.features) {
    const std::size_t b = o.gap ? 3 : 0;
    ++f[b];
    f[b + 1] += o.reached ? 1 : 0;
    f[b + 2] += o.reached && o.reported ? 1 : 0;
  }
  for (const auto v : f) add(std::to_string(v));
  const auto g = m.gait_handled();
  add(std::to_string(g[0]));
  add(std::to_string(g[1]));
  add(std::to_string(m.flat_decisions));
  add(std::to_string(m.flat_stops));
  add(std::to_string(m.spatio_temporal.cells));
  add(std::to_string(m.evaluations));
  return s;
}

void write_map_section(std::ostream& md, const std::vector<ScenarioResult>& results) {
  md << "\n# Terrain map against the ground truth\n\n"
     << "Every observed map cell, the whole window every 0.5 s of the run (docs/bench.md, \"The terrain\n"
     << "map's scores\"; the same figures in map_metrics.csv). Terrain: share of cells whose label is\n"
     << "the truth's material, per layer as paper 003's Table 6.1; recall is the smallest over the\n"
     << "classes present (spatio-temporal). Negotiability: TPR of free and obstacle, the largest FPR\n"
     << "of free/rough/obstacle/gap. Reports: the smallest distance of the front hips from a step or\n"
     << "gap the robot reached when the map first reported it (0: not reported before reaching it).\n\n"
     << "| scenario | cells | cell-wise | temporal | spatial | spatio-temporal | min recall | elevation RMSE "
        "| "
        "TPR free | TPR obstacle | FPR | step report | gap report | false obstacles | gait handled | flat "
        "stops |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    const MapMetrics& m = r.map;
    const auto g = m.gait_handled();
    md << "| " << r.scenario << " | " << m.spatio_temporal.cells << " | " << pct(m.cellwise.accuracy())
       << " | " << pct(m.temporal.accuracy()) << " | " << pct(m.spatial.accuracy()) << " | "
       << pct(m.spatio_temporal.accuracy()) << " | " << pct(m.spatio_temporal.min_recall()) << " | "
       << metres(m.elevation_rmse_m()) << " | " << pct(m.tpr(1)) << " | " << pct(m.tpr(3)) << " | "
       << pct(m.max_fpr()) << " | " << metres(m.min_report_m(false)) << " | " << metres(m.min_report_m(true))
       << " | " << pct(m.false_obstacle_rate()) << " | " << g[0] << " / " << g[1] << " | " << m.flat_stops
       << " / " << m.flat_decisions << " |\n";
  }
  for (const auto& r : results) {
    const MapMetrics& m = r.map;
    if (m.features.empty()) continue;
    md << "\n## " << r.scenario << ": steps and gaps\n\n"
       << "| feature | relief | truth height | map height | error | reached | first reported at | gait |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& o : m.features) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "| %s | %d/%d | %+.3f m | %s | %s | %s | %s | %s |\n",
                    o.gap ? "gap" : "step", o.relief, o.edge, o.height_m, metres(o.measured_height_m).c_str(),
                    metres(o.height_error_m).c_str(), o.reached ? "yes" : "no",
                    o.reported ? metres(o.report_distance_m).c_str() : "never",
                    !o.reached ? "-" : (o.gait_handled ? "stop/high-step" : "NONE"));
      md << buf;
    }
  }
}

Detailed<void> write_map_report(const std::string& dir, const std::vector<ScenarioResult>& results) {
  const auto path = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  std::ofstream csv(path("map_metrics.csv"));
  csv << map_metrics_header() << '\n';
  for (const auto& r : results) csv << map_metrics_row(r) << '\n';
  if (!csv) return fail(Error::io_error, path("map_metrics.csv") + ": write failed");
  for (const auto& r : results) {
    if (r.map_mosaic.empty()) continue;
    const std::string file = path("maplayers_" + r.scenario + ".csv");
    std::ofstream out(file);
    out << "x_m,y_m,elevation_m,truth_height_m,terrain,truth_terrain,negotiability,truth_negotiability\n";
    for (const auto& c : r.map_mosaic) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.4f,%.4f,%u,%u,%u,%u\n", static_cast<double>(c.x_m),
                    static_cast<double>(c.y_m), static_cast<double>(c.elevation_m),
                    static_cast<double>(c.truth_height_m), c.terrain, c.truth_terrain, c.negotiability,
                    c.truth_negotiability);
      out << buf;
    }
    if (!out) return fail(Error::io_error, file + ": write failed");
  }
  return {};
}

}  // namespace footing::bench::hil
