// The ground estimator (perception/obstacles, GroundEstimator) scored against the
// simulated world's per-return truth (SimReturn::kind: ground / soft / hard), per scenario,
// and obstacle_metrics.csv (docs/bench.md, "Obstacle scores"; docs/file-formats.md). The
// soft/hard figures (accuracy, recall_soft, recall_hard, hard_as_soft_near) are the
// classifier's (--obstacle-model): empty fields without a model, never a made-up number.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "footing/core/detailed_error.hpp"

namespace footing::bench::hil {

struct ScenarioResult;

struct ObstacleMetrics {
  bool evaluated = false;  // the scene has vegetation or obstacles (docs/bench.md)
  // Sweeps given to the estimator; of them refused (no plane: every label unknown), kept
  // from the previous sweep's plane (seeded), and fitted by RANSAC.
  std::uint64_t sweeps = 0, refused = 0, seeded = 0, ransac = 0;
  std::uint64_t points = 0;  // sweep points given to the estimator
  // Points with truth, by true kind, and those the estimator labelled as it should:
  // ground labelled ground (kept), soft or hard labelled obstacle (rejected).
  std::uint64_t ground = 0, ground_kept = 0;
  std::uint64_t soft = 0, soft_rejected = 0;
  std::uint64_t hard = 0, hard_rejected = 0;
  std::uint64_t unlabelled = 0;  // points with truth labelled unknown (refused sweeps)
  // Dropped, counted: points without truth (no truth kept for the scan, or kind none)
  // and true returns without a point (no range, filtered, not returned by the pipeline),
  // by kind; points beyond the estimator's capacity.
  std::uint64_t no_truth = 0;
  std::uint64_t no_point_ground = 0, no_point_soft = 0, no_point_hard = 0;
  std::uint64_t over_capacity = 0;
  // --obstacle-features: rows written, and obstacle points left out for having no truth.
  std::uint64_t feature_rows = 0, feature_no_truth = 0;
  // The soft/hard classifier (--obstacle-model), on the points the estimator labelled
  // obstacle: classified[t][p], t the true kind (ground, soft, hard), p the model's class
  // (ground, soft, hard). Near zone (ZoneLayout's near band: 0..0.3 m ahead of the front
  // hips, |y| <= 0.25 m, in the sweep's robot frame): true hard points there, and of them
  // those labelled soft or free (ground by the estimator or the model; unknown counts too).
  bool classified_run = false;
  std::uint64_t classified[3][3] = {};
  std::uint64_t hard_near = 0, hard_near_soft_or_free = 0;
  std::uint64_t classify_missing = 0;  // feature values the model found NaN (set to the mean)

  [[nodiscard]] std::uint64_t classified_true(std::size_t t) const noexcept {
    return classified[t][0] + classified[t][1] + classified[t][2];
  }
  // Over true soft and hard points given to the classifier; -1 without a model or points.
  [[nodiscard]] double soft_hard_accuracy() const noexcept {
    const std::uint64_t n = classified_true(1) + classified_true(2);
    return classified_run && n ? static_cast<double>(classified[1][1] + classified[2][2]) / static_cast<double>(n) : -1.0;
  }
  [[nodiscard]] double recall(std::size_t k) const noexcept {
    const std::uint64_t n = classified_true(k);
    return classified_run && n ? static_cast<double>(classified[k][k]) / static_cast<double>(n) : -1.0;
  }
  // Among the true soft and hard points (true ground called obstacle is not scored here).
  [[nodiscard]] double precision(std::size_t k) const noexcept {
    const std::uint64_t n = classified[1][k] + classified[2][k];
    return classified_run && n ? static_cast<double>(classified[k][k]) / static_cast<double>(n) : -1.0;
  }
  [[nodiscard]] double hard_as_soft_near() const noexcept {
    return classified_run && hard_near ? static_cast<double>(hard_near_soft_or_free) / static_cast<double>(hard_near)
                                       : -1.0;
  }

  [[nodiscard]] double ground_inlier_kept() const noexcept {
    return ground ? static_cast<double>(ground_kept) / static_cast<double>(ground) : -1.0;
  }
  [[nodiscard]] double obstacle_rejected() const noexcept {
    const std::uint64_t n = soft + hard;
    return n ? static_cast<double>(soft_rejected + hard_rejected) / static_cast<double>(n) : -1.0;
  }
};

// The header line of obstacle_metrics.csv (no newline) and one scenario's row.
std::string obstacle_metrics_header();
std::string obstacle_metrics_row(const std::string& scenario, const ObstacleMetrics& m);
// DIR/obstacle_metrics.csv: one row per evaluated scenario; not written when none was.
// Returns whether it was written.
Detailed<bool> write_obstacle_metrics(const std::string& dir, const std::vector<ScenarioResult>& results);

// --obstacle-features FILE.csv: the version line and the header line (each with '\n').
std::string obstacle_features_preamble();

}  // namespace footing::bench::hil
