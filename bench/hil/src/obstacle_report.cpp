// obstacle_metrics.csv and the feature file's preamble (obstacle_metrics.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/bench/hil/obstacle_metrics.hpp"
#include "footing/obstacles/point_features.hpp"

namespace footing::bench::hil {

namespace {

// A fraction with 4 decimals, empty where there is none (no such returns).
std::string fraction(double v) {
  if (v < 0.0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

std::string obstacle_metrics_header() {
  return "scenario,accuracy,recall_soft,recall_hard,hard_as_soft_near,ground_inlier_kept,obstacle_rejected,"
         "soft_rejected,hard_rejected,sweeps,refused,seeded,ransac,points,n_ground,n_ground_kept,n_soft,"
         "n_soft_rejected,n_hard,n_hard_rejected,unlabelled,no_truth,no_point_ground,no_point_soft,"
         "no_point_hard,over_capacity,precision_soft,precision_hard,n_classified_soft,n_soft_as_soft,"
         "n_soft_as_ground,n_classified_hard,n_hard_as_hard,n_hard_as_ground,n_classified_ground,"
         "n_ground_as_soft,n_ground_as_hard,n_hard_near,n_hard_near_soft_or_free,classify_missing";
}

std::string obstacle_metrics_row(const std::string& scenario, const ObstacleMetrics& m) {
  const auto frac = [](std::uint64_t a, std::uint64_t n) {
    return n ? static_cast<double>(a) / static_cast<double>(n) : -1.0;
  };
  std::string s = scenario;
  // accuracy, recall_soft, recall_hard, hard_as_soft_near: the soft/hard classifier's
  // (empty without --obstacle-model).
  s += "," + fraction(m.soft_hard_accuracy());
  s += "," + fraction(m.recall(1));
  s += "," + fraction(m.recall(2));
  s += "," + fraction(m.hard_as_soft_near());
  s += "," + fraction(m.ground_inlier_kept());
  s += "," + fraction(m.obstacle_rejected());
  s += "," + fraction(frac(m.soft_rejected, m.soft));
  s += "," + fraction(frac(m.hard_rejected, m.hard));
  for (const std::uint64_t n : {m.sweeps, m.refused, m.seeded, m.ransac, m.points, m.ground, m.ground_kept, m.soft,
                                m.soft_rejected, m.hard, m.hard_rejected, m.unlabelled, m.no_truth,
                                m.no_point_ground, m.no_point_soft, m.no_point_hard, m.over_capacity}) {
    s += "," + std::to_string(n);
  }
  // The classifier's precision and counts, appended (empty without a model).
  s += "," + fraction(m.precision(1));
  s += "," + fraction(m.precision(2));
  for (const std::uint64_t n : {m.classified_true(1), m.classified[1][1], m.classified[1][0], m.classified_true(2),
                                m.classified[2][2], m.classified[2][0], m.classified_true(0), m.classified[0][1],
                                m.classified[0][2], m.hard_near, m.hard_near_soft_or_free, m.classify_missing}) {
    s += m.classified_run ? "," + std::to_string(n) : std::string(",");
  }
  return s;
}

Detailed<bool> write_obstacle_metrics(const std::string& dir, const std::vector<ScenarioResult>& results) {
  bool any = false;
  for (const auto& r : results) any = any || r.obstacles.evaluated;
  if (!any) return false;
  const std::string file = (std::filesystem::path(dir) / "obstacle_metrics.csv").string();
  std::ofstream csv(file);
  csv << obstacle_metrics_header() << '\n';
  for (const auto& r : results) {
    if (r.obstacles.evaluated) csv << obstacle_metrics_row(r.scenario, r.obstacles) << '\n';
  }
  if (!csv) return fail(Error::io_error, file + ": write failed");
  return true;
}

std::string obstacle_features_preamble() {
  std::string s = "# footing obstacle features, version 1\nscenario,sweep,point,kind,object,height_m";
  for (std::size_t f = 1; f <= obstacles::kFeatureCount; ++f) s += ",f" + std::to_string(f);
  return s + '\n';
}

}  // namespace footing::bench::hil
