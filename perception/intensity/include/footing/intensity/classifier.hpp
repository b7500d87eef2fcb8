// Point and segment classifiers over an IntensityModel (paper 002, Algorithms 2-4, plus a
// likelihood classifier of our own). Callers (segmentation, pipeline, tools) pass one
// segment's readings as two parallel spans.
//
//   Classifier c(model, options);            // start-up: allocates its tables, once
//   SegmentLabel s = c.classify_segment(range_m, intensity, Method::likelihood);
//   PointLabel p = c.classify_point(range_m[i], intensity[i], Method::probability);
//
// Methods:
//   simple            point: the material whose mean curve is closest at its range (Alg. 2)
//   probability       point: the material with the highest density at (range, intensity)
//   majority          segment: plurality of the points' simple labels (Alg. 3)
//   probability_vote  segment: plurality of the points' probability labels (Alg. 4)
//   likelihood        segment: argmax of sum_i log p_m(x_i) + log prior_m (the Bayes
//                     decision for independent points), each p_m mixed with a small
//                     share of any material (options.contamination); unknown when the
//                     margin to the runner-up is below options.min_likelihood_margin_nats.
//                     Optionally (options.contamination_iterations > 0) the share is
//                     fitted to each segment instead (see ClassifierOptions).
// classify_segment with simple/probability votes with that point method (i.e. it is
// majority/probability_vote). classify_point with majority/probability_vote uses their
// point method; with likelihood it is probability plus the log prior and the margin test.
//
// A material is a candidate for a point only if its bin at that range is valid (see
// model.hpp); a point where no material is a candidate, or with a non-finite range or
// intensity, is not used and is counted in points_skipped. Out of the trained range the
// answer is unknown, never a guess. Ties go to the lower material index.
//
// Real-time contract: after construction, every classify_* call allocates nothing, throws
// nothing and is O(points x materials). Thread safety: const calls may run concurrently.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "footing/core/terrain_class.hpp"
#include "footing/intensity/model.hpp"

namespace footing::intensity {

enum class Method : std::uint8_t { simple, probability, majority, probability_vote, likelihood };

constexpr std::string_view to_string(Method m) noexcept {
  switch (m) {
    case Method::simple: return "simple";
    case Method::probability: return "probability";
    case Method::majority: return "majority";
    case Method::probability_vote: return "probability-vote";
    case Method::likelihood: return "likelihood";
  }
  return "invalid";
}
constexpr std::optional<Method> method_from_string(std::string_view s) noexcept {
  for (const Method m : {Method::simple, Method::probability, Method::majority, Method::probability_vote,
                         Method::likelihood}) {
    if (to_string(m) == s) return m;
  }
  return std::nullopt;
}

inline constexpr std::int8_t kUnknownMaterial = -1;
// ClassifierOptions::contamination's default (docs/intensity-model.md, "Mixed segments").
inline constexpr double kDefaultContamination = 0.1;
// The largest contamination share a segment's fit may reach: beyond it the segment is not
// "mostly" that material.
inline constexpr double kMaxContamination = 0.5;

struct ClassifierOptions {
  // Log prior per material index (likelihood only); 0 = uniform.
  std::array<double, kMaxMaterials> log_prior{};
  // Likelihood: a segment is unknown when best minus runner-up (sum of log densities plus
  // log priors) is below this. 2 nats: on the synthetic benchmark, 93% of 20-point
  // segments are labelled and 99.7% of those are right (docs/intensity-model.md). Real
  // points are not independent, so recalibrate on collected data (footing-classify prints
  // the coverage/accuracy table for labelled input).
  double min_likelihood_margin_nats = 2.0;
  // Likelihood: no single point may contribute more than this to any pairwise log ratio
  // (each material's per-point log density is floored at the point's best minus this).
  // Guards against one stray reading vetoing a material; a material without a valid bin at
  // the point's range gets the floor. Infinity gives the plain Bayes sum.
  double max_point_log_ratio_nats = 12.0;
  // Likelihood (segments): the share of a segment's points that may belong to another
  // material. Each point's density under material m is (1 - c) p_m(x) + c q(x), q the mean
  // of the candidate materials' densities at the point's range (an epsilon-contamination
  // model: a colour segment that spills over a material boundary). 0 gives the plain
  // independent-points sum. Without it, a few points of a second material make the
  // widest material (metal) win segments of the first: docs/intensity-model.md,
  // "Mixed segments", measured on the bench. Clamped to 0..kMaxContamination.
  double contamination = kDefaultContamination;
  // Likelihood (segments), off by default: EM steps of a per-segment fit of the share.
  // With N > 0, for each candidate m the share e of readings that are not m's, and which
  // other materials make it up, are fitted (N steps from e = contamination, weights
  // uniform) under a Beta(1, 1/contamination - 1) prior on e (contamination is then its
  // mean), e <= kMaxContamination, and m's score is the log likelihood at the fit plus the
  // prior's log density. It scores a 70/30 concrete/grass segment as concrete where the
  // fixed share calls it metal, and cuts the bench's wrong metal labels, but it also lets
  // a narrow material claim a wide one's segment when the readings are not the model's
  // shape (kerb_road's drain grate): docs/intensity-model.md, "Mixed segments".
  int contamination_iterations = 0;
};

// Whether the likelihood fits the contamination share per segment (and so can use a
// SegmentScratch): contamination > 0 and contamination_iterations > 0.
[[nodiscard]] constexpr bool fits_contamination(const ClassifierOptions& o) noexcept {
  return o.contamination > 0.0 && o.contamination_iterations > 0;
}

// Caller-owned working memory for the likelihood's contamination fit: one segment's
// per-reading relative densities, kept between the fit's passes (the default rule makes
// one pass and needs none). Allocated once at start-up; a segment with more readings than it holds is classified all the same (same
// result), recomputing the densities on every pass. One scratch per thread.
class SegmentScratch {
 public:
  SegmentScratch() = default;
  explicit SegmentScratch(std::size_t max_points) : rel_(max_points * kMaxMaterials) {}
  // Bytes it holds (for memory budgets).
  [[nodiscard]] std::size_t bytes() const noexcept { return rel_.size() * sizeof(double); }
  [[nodiscard]] std::size_t capacity_points() const noexcept { return rel_.size() / kMaxMaterials; }

 private:
  friend class Classifier;
  std::vector<double> rel_;  // [reading * kMaxMaterials + material]
};

struct PointLabel {
  std::int8_t material = kUnknownMaterial;  // index into model.materials, or unknown
  // simple: runner-up's |intensity - mean| minus the winner's (intensity units);
  // probability/likelihood: log density difference to the runner-up (nats).
  // Infinity when only one material is a candidate; 0 when unknown.
  float margin = 0.0F;
};

struct SegmentLabel {
  TerrainClass terrain = TerrainClass::unknown;  // the material's class (unknown if rejected)
  std::int8_t material = kUnknownMaterial;       // index into model.materials, or unknown
  std::int8_t best = kUnknownMaterial;           // the top material even when rejected
  // votes: (top votes - runner-up votes) / points_used; likelihood: nats (see options).
  float margin = 0.0F;
  std::uint32_t points_used = 0;
  std::uint32_t points_skipped = 0;  // non-finite, or no candidate material at that range
};

class Classifier {
 public:
  // Allocates the per-bin tables (start-up only). The model must outlive nothing: the
  // classifier copies what it needs.
  explicit Classifier(const IntensityModel& model, ClassifierOptions options = {});

  [[nodiscard]] PointLabel classify_point(float range_m, float intensity, Method method) const noexcept;

  // One label per point into out (out.size() >= range_m.size()); as classify_point.
  void classify_points(std::span<const float> range_m, std::span<const float> intensity, Method method,
                       std::span<PointLabel> out) const noexcept;

  // range_m and intensity are parallel (the shorter length is used). scratch (optional)
  // holds the likelihood's per-reading densities between its passes; without it, or when
  // the segment is larger than it, they are recomputed (same label, slower).
  [[nodiscard]] SegmentLabel classify_segment(std::span<const float> range_m, std::span<const float> intensity,
                                              Method method, SegmentScratch* scratch = nullptr) const noexcept;

  [[nodiscard]] std::size_t material_count() const noexcept { return materials_; }
  [[nodiscard]] TerrainClass terrain_of(std::int8_t material) const noexcept;
  [[nodiscard]] const ClassifierOptions& options() const noexcept { return options_; }

  // Per-material log density at (range, intensity): -infinity where the material has no
  // valid bin. out.size() >= material_count(). Returns false if the range is off the grid.
  bool log_densities(float range_m, float intensity, std::span<double> out) const noexcept;

 private:
  // A bin's density with its constants precomputed. Normal, lognormal and gamma share
  // one branch-free form, c + alpha ln x + beta x + g u^2 with u = (sx x + sl ln x - a) ib,
  // so a table that mixes them costs no mispredicted branches; Weibull, Cauchy and
  // logistic add one term each. Single precision: an argmax needs no more, and logf/expf
  // cost half of log/exp.
  enum class Extra : std::uint8_t { none, weibull, cauchy, logistic };
  struct Density {
    float c = 0.0F, alpha = 0.0F, beta = 0.0F, g = 0.0F;
    float sx = 0.0F, sl = 0.0F, a = 0.0F, ib = 0.0F;
    float wk = 0.0F, we0 = 0.0F;  // Weibull: - exp(wk ln x + we0)
    float mean = 0.0F;            // Simple's curve
    Extra extra = Extra::none;
    bool positive = false;        // support x > 0 only
    bool valid = false;
  };
  [[nodiscard]] static float eval(const Density& d, float x, float log_x) noexcept;
  [[nodiscard]] PointLabel point_simple(const Density* row, float x) const noexcept;
  [[nodiscard]] PointLabel point_probability(const Density* row, float x, bool with_prior) const noexcept;
  [[nodiscard]] const Density* row_for(float range_m) const noexcept;
  // Reading i's densities relative to its best candidate (1 for the best, 0 where a
  // material is no candidate) into rel[0..materials); false if it has no candidate.
  bool relative_densities(float range_m, float intensity, double* rel) const noexcept;
  [[nodiscard]] SegmentLabel likelihood_segment(std::span<const float> range_m, std::span<const float> intensity,
                                                SegmentScratch* scratch) const noexcept;

  double range_lo_m_ = 0.0;
  double inv_bin_m_ = 1.0;
  std::uint32_t bin_count_ = 0;
  std::size_t materials_ = 0;
  std::array<TerrainClass, kMaxMaterials> terrain_{};
  ClassifierOptions options_;
  std::vector<Density> table_;  // [bin * materials_ + material]
};

// The likelihood's segment rule (Method::likelihood, with the options' contamination fit,
// cap, margin and priors) on readings whose per-material log densities the caller
// computed with a density model of its own: log_density[i * stride + m] for m < materials,
// -infinity where m is no candidate; a reading with no candidate is skipped and counted.
// The label's terrain is left unknown (the caller knows its materials' classes).
// Classifier::classify_segment runs the same code. Allocates nothing.
[[nodiscard]] SegmentLabel likelihood_segment_rule(std::span<const double> log_density, std::size_t stride,
                                                   std::size_t materials, const ClassifierOptions& options) noexcept;

}  // namespace footing::intensity
