// The incidence-angle experiment (issue #3; docs/intensity-model.md, "Incidence angle"):
// does keying the intensity model on (range bin, incidence bin) classify better than the
// paper's range-only model?
//
// The keyed model is built from the unchanged library: one range-only IntensityModel per
// incidence bin, trained on that bin's readings; a point is scored by the model of its
// incidence bin. A material that model does not know at the point's range (a cell with
// too few readings) backs off to the range-only model trained on all readings, for that
// material only; such points are counted. With no incidence edges the
// keyed model is the range-only model, so both are scored by the same code: per point,
// the argmax of the densities (the library's Method::probability); per segment, the
// library's likelihood rule (sum of per-point log densities, each floored at the point's
// best minus max_point_log_ratio_nats, argmax, margin to the runner-up). Priors are
// uniform. tests/incidence_harness/test_incidence_harness.cpp checks that with no edges the
// scores equal Classifier::classify_point / classify_segment.
//
// Not real-time code: an experiment harness for the bench (footing-incidence-experiment).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "footing/core/error.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/intensity/train.hpp"

namespace footing::intensity::bench {

// Incidence bin edges in radians, strictly increasing, interior only: K edges give K + 1
// bins (-inf, e0), [e0, e1), ..., [e_{K-1}, inf). Empty = one bin = range-only.
using IncidenceEdges = std::vector<double>;

// K - 1 interior edges at the 1/K, 2/K, ... quantiles of `incidence_rad` (equal readings a
// bin); duplicate edges are merged, so fewer bins may come back. k <= 1 gives none.
IncidenceEdges quantile_edges(std::span<const float> incidence_rad, std::size_t k);

class KeyedModel {
 public:
  // Trains the range-only model on everything and one model per incidence bin on its
  // readings (a bin whose readings cannot be trained is left empty and always falls
  // back). invalid_argument as train(), or for an incidence span of another length.
  static Result<KeyedModel> train(const TrainingInput& input, std::span<const float> incidence_rad,
                                  const IncidenceEdges& edges, const TrainingOptions& options,
                                  const ClassifierOptions& classifier_options = {});

  [[nodiscard]] std::size_t bin_of(float incidence_rad) const noexcept;
  [[nodiscard]] std::size_t bins() const noexcept { return edges_.size() + 1; }
  [[nodiscard]] std::size_t material_count() const noexcept { return range_only_.material_count(); }
  [[nodiscard]] const IncidenceEdges& edges() const noexcept { return edges_; }
  // Readings that trained each incidence bin's model.
  [[nodiscard]] const std::vector<std::size_t>& training_counts() const noexcept { return counts_; }

  // Per-material log densities at (range, intensity, incidence) into out (size >=
  // material_count(); -inf where a material is unknown). Returns false when no material
  // is a candidate even after the back-off; sets fell_back when the range-only model
  // answered for some material in a keyed run.
  bool log_densities(float range_m, float intensity, float incidence_rad, std::span<double> out,
                     bool& fell_back) const noexcept;

  [[nodiscard]] const ClassifierOptions& options() const noexcept { return options_; }

 private:
  KeyedModel(Classifier range_only, ClassifierOptions options)
      : range_only_(std::move(range_only)), options_(options) {}
  IncidenceEdges edges_;
  Classifier range_only_;
  std::vector<std::optional<Classifier>> per_bin_;
  std::vector<std::size_t> counts_;
  ClassifierOptions options_;
};

// Test readings in parallel columns; segment[i] groups rows (rows of a segment need not be
// contiguous); truth[i] indexes the model's materials.
struct TestSet {
  std::span<const float> range_m;
  std::span<const float> intensity;
  std::span<const float> incidence_rad;
  std::span<const std::uint16_t> truth;
  std::span<const std::uint32_t> segment;
};

struct Score {
  std::size_t points = 0;
  std::size_t points_correct = 0;   // probability argmax == truth (unknown counts as wrong)
  std::size_t points_unknown = 0;   // no candidate material at all
  std::size_t points_fallback = 0;  // some material backed off to range-only (keyed run)
  std::size_t segments = 0;
  std::size_t segments_correct = 0;   // likelihood, threshold 0: the best material
  std::size_t segments_labelled = 0;  // margin >= options.min_likelihood_margin_nats
  std::size_t segments_labelled_correct = 0;
  // Per true material: points, correct points, segments, correct segments.
  std::vector<std::size_t> mat_points, mat_points_correct, mat_segments, mat_segments_correct;

  [[nodiscard]] double point_accuracy() const noexcept { return ratio(points_correct, points); }
  [[nodiscard]] double segment_accuracy() const noexcept { return ratio(segments_correct, segments); }
  [[nodiscard]] double coverage() const noexcept { return ratio(segments_labelled, segments); }
  [[nodiscard]] double labelled_accuracy() const noexcept {
    return ratio(segments_labelled_correct, segments_labelled);
  }
  // Means over the materials present in the test set (the scenes' mix of materials is
  // arbitrary: concrete is more than half of their points, metal 3 %).
  [[nodiscard]] double balanced_point_accuracy() const noexcept {
    return balanced(mat_points_correct, mat_points);
  }
  [[nodiscard]] double balanced_segment_accuracy() const noexcept {
    return balanced(mat_segments_correct, mat_segments);
  }
  static double balanced(const std::vector<std::size_t>& right,
                         const std::vector<std::size_t>& all) noexcept {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t m = 0; m < all.size() && m < right.size(); ++m) {
      if (all[m] == 0) continue;
      sum += ratio(right[m], all[m]);
      ++n;
    }
    return n == 0 ? 0.0 : sum / static_cast<double>(n);
  }
  static double ratio(std::size_t a, std::size_t b) noexcept {
    return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b);
  }
};

// Scores the model on the test set. A segment's truth is the material of its first row.
// `segment_labels`, when not null, receives (best material, margin) per segment id.
Score evaluate(const KeyedModel& model, const TestSet& test,
               std::vector<std::pair<std::int8_t, float>>* segment_labels = nullptr);

}  // namespace footing::intensity::bench
