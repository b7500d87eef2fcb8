// Issue 14's terrain-map scores of one run (docs/bench.md, "The terrain map's scores"): the
// counts the map scorer (bench/hil/src/map_scoring.hpp) accumulates, and the figures
// map_metrics.csv reports, computed from them. Plain data; NaN where a run has none.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace footing::bench::hil {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// Per-cell terrain classification of one layer against the truth's material: every
// observed cell with a material counts; a cell the layer leaves unlabelled counts as wrong.
struct CellClassScore {
  struct Counts {
    std::uint64_t tp = 0, fp = 0, fn = 0;
  };
  std::uint64_t cells = 0, correct = 0;
  std::array<Counts, 4> per_class{};  // grass, sand, concrete, metal (TerrainClass - 1)

  // truth and label as TerrainClass values (0 = unknown label; truth never 0 here).
  void add(int truth, int label) noexcept {
    ++cells;
    const auto t = static_cast<std::size_t>(truth - 1);
    if (label == truth) {
      ++correct;
      ++per_class[t].tp;
      return;
    }
    ++per_class[t].fn;
    if (label >= 1 && label <= 4) ++per_class[static_cast<std::size_t>(label - 1)].fp;
  }
  [[nodiscard]] double accuracy() const noexcept {
    return cells ? static_cast<double>(correct) / static_cast<double>(cells) : kNoValue;
  }
  [[nodiscard]] double recall(std::size_t k) const noexcept {
    const auto& c = per_class[k];
    return c.tp + c.fn ? static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fn) : kNoValue;
  }
  [[nodiscard]] double precision(std::size_t k) const noexcept {
    const auto& c = per_class[k];
    return c.tp + c.fp ? static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fp) : kNoValue;
  }
  // The smallest recall over the classes present in the truth (NaN: none present).
  [[nodiscard]] double min_recall() const noexcept {
    double m = kNoValue;
    for (std::size_t k = 0; k < 4; ++k) {
      const double r = recall(k);
      if (!std::isnan(r) && (std::isnan(m) || r < m)) m = r;
    }
    return m;
  }
};

// A step or gap of the truth (sim::world::TerrainFeature) and what the run made of it.
struct FeatureOutcome {
  bool gap = false;
  int relief = -1, edge = -1;
  double height_m = 0.0;  // step: the rise (+ up, - down) across the edge; gap: its depth
  // The robot's front hips came within kReachedM of it (only these count in the minima).
  bool reached = false;
  // First reported while the hips were this far from it (NaN: never reported).
  bool reported = false;
  double report_distance_m = kNoValue;
  double report_time_s = kNoValue;
  // Step: the map's height change across the edge minus the truth's, the last time both
  // sides were known near the path (NaN: never measured).
  double measured_height_m = kNoValue;
  double height_error_m = kNoValue;
  // The gait selector chose stand or high-step while the hips were within
  // kGaitWindowM before it (only for reached features).
  bool gait_handled = false;
};

struct MapMetrics {
  std::uint64_t evaluations = 0;  // full-window evaluations (every kCellPeriodNs)
  CellClassScore cellwise, temporal, spatial, spatio_temporal;
  // Negotiability over observed cells, by the truth's class (index = Negotiability value).
  std::array<std::uint64_t, 5> neg_truth{}, neg_hit{}, neg_called{};
  std::uint64_t neg_cells = 0;
  // Elevation over observed cells.
  double elevation_sq_sum_m2 = 0.0;
  std::uint64_t elevation_cells = 0;
  // Truth-free cells (flat free ground) and those the map called obstacle or gap.
  std::uint64_t free_cells = 0, free_called_hazard = 0;
  std::vector<FeatureOutcome> features;
  // Gait decisions: those made with no step or gap within kFlatClearM of the hips
  // (flat), and how many of those were stand for a shape reason.
  std::uint64_t decisions = 0, flat_decisions = 0, flat_stops = 0;

  // TPR of class n: observed cells of truth n the map called n.
  [[nodiscard]] double tpr(std::size_t n) const noexcept {
    return neg_truth[n] ? static_cast<double>(neg_hit[n]) / static_cast<double>(neg_truth[n]) : kNoValue;
  }
  // FPR of class n (paper 000): cells called n whose truth is another class, over the
  // cells whose truth is another class.
  [[nodiscard]] double fpr(std::size_t n) const noexcept {
    const std::uint64_t neg = neg_cells - neg_truth[n];
    return neg ? static_cast<double>(neg_called[n] - neg_hit[n]) / static_cast<double>(neg) : kNoValue;
  }
  // The largest FPR of free, rough, obstacle, gap (NaN only when no cell was scored).
  [[nodiscard]] double max_fpr() const noexcept {
    double m = kNoValue;
    for (std::size_t n = 1; n < 5; ++n) {
      const double f = fpr(n);
      if (!std::isnan(f) && (std::isnan(m) || f > m)) m = f;
    }
    return m;
  }
  [[nodiscard]] double elevation_rmse_m() const noexcept {
    return elevation_cells ? std::sqrt(elevation_sq_sum_m2 / static_cast<double>(elevation_cells)) : kNoValue;
  }
  [[nodiscard]] double false_obstacle_rate() const noexcept {
    return free_cells ? static_cast<double>(free_called_hazard) / static_cast<double>(free_cells) : kNoValue;
  }
  // The smallest report distance over the reached steps (gap = false) or gaps; a reached
  // feature never reported counts 0. NaN: the run reached none.
  [[nodiscard]] double min_report_m(bool gap) const noexcept {
    double m = kNoValue;
    for (const auto& f : features) {
      if (f.gap != gap || !f.reached) continue;
      const double d = f.reported ? f.report_distance_m : 0.0;
      if (std::isnan(m) || d < m) m = d;
    }
    return m;
  }
  [[nodiscard]] double max_step_error_m() const noexcept {
    double m = kNoValue;
    for (const auto& f : features) {
      if (f.gap || std::isnan(f.height_error_m)) continue;
      if (std::isnan(m) || std::abs(f.height_error_m) > m) m = std::abs(f.height_error_m);
    }
    return m;
  }
  // Reached features the gait handled, and reached features.
  [[nodiscard]] std::array<std::uint64_t, 2> gait_handled() const noexcept {
    std::array<std::uint64_t, 2> n{};
    for (const auto& f : features) {
      if (!f.reached) continue;
      ++n[1];
      n[0] += f.gait_handled ? 1 : 0;
    }
    return n;
  }
};

// One cell of the run's bird's-eye mosaic: its last state while in the map's window.
struct MapMosaicCell {
  float x_m = 0.0F, y_m = 0.0F;  // centre, odometry (= world) frame
  float elevation_m = 0.0F, truth_height_m = 0.0F;
  std::uint8_t terrain = 0, truth_terrain = 0, negotiability = 0, truth_negotiability = 0;
};

}  // namespace footing::bench::hil
