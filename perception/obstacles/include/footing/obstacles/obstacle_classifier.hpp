// Soft/hard obstacle classification of the per-point features (paper 001, IV): LIBSVM's
// one-against-one decision functions evaluated in memory from an ObstacleModel
// (obstacle_model.hpp), so the robot needs neither LIBSVM nor a file.
//
// Per point: the model's features in its order, raw units (PointFeatures' values; NaN =
// missing), scaled (x - offset) / scale, a missing value set to 0 (the training mean);
// then for each class pair (i, j) d_ij = sum coef K(sv, x) - rho, a vote for i when
// d_ij > 0, else for j; the class with the most votes wins (the first in the model's order
// on a tie), as svm_predict does. The margin is the smallest |d| among the pairs the winner
// took part in: 0 on the boundary, larger further from it (a confidence, not a
// probability).
//
// rbf: K = exp(-gamma |sv - x|^2) with |sv - x|^2 = |sv|^2 - 2 sv . x + |x|^2 (|sv|^2 kept
// from construction, sv . x one matrix-vector product over all support vectors), in float
// (Eigen), O(support vectors x features) per point. linear: each pair's weights
// w = sum coef sv are summed at construction, so a point costs O(pairs x features).
//
// Real-time contract: the constructor allocates (start-up); classify() and
// classify_sweep() allocate nothing and throw nothing. Not thread-safe (scratch buffers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "footing/core/error.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/obstacles/point_features.hpp"

namespace footing::obstacles {

struct ObstacleDecision {
  ObstacleKind kind = ObstacleKind::unknown;
  float margin = 0.0F;  // smallest |decision value| of the winner's pairs
};

struct ClassificationSummary {
  std::size_t classified = 0;        // points given a class by the model
  std::size_t soft = 0, hard = 0, ground = 0;  // of them, by class
  std::size_t missing_values = 0;    // feature values that were NaN (set to the mean)
};

class ObstacleClassifier {
 public:
  // The model must pass check_obstacle_model() (a decoded model does); invalid_argument
  // otherwise. Allocates the scratch buffers.
  static Result<ObstacleClassifier> create(const ObstacleModel& model);

  // One point: x holds the model's features in its order, raw units (x.size() >=
  // dimensions(); NaN = missing). missing (optional) counts the NaN values.
  ObstacleDecision classify(std::span<const float> x, std::size_t* missing = nullptr) noexcept;

  // Every point the ground estimator labelled obstacle gets the model's class and margin;
  // ground points get ground (margin 0), unknown ones unknown. features: this sweep's
  // PointFeatures (which must have featured the obstacle points). kind and margin must be
  // at least ground.size() long; invalid_argument otherwise.
  Result<ClassificationSummary> classify_sweep(const PointFeatures& features, std::span<const GroundLabel> ground,
                                               std::span<ObstacleKind> kind, std::span<float> margin) noexcept;

  [[nodiscard]] std::size_t dimensions() const noexcept { return features_.size(); }
  [[nodiscard]] std::span<const Feature> features() const noexcept { return features_; }
  [[nodiscard]] std::size_t sv_count() const noexcept { return sv_count_; }
  [[nodiscard]] KernelKind kernel() const noexcept { return kernel_; }

 private:
  ObstacleClassifier() = default;

  KernelKind kernel_ = KernelKind::rbf;
  float gamma_ = 0.0F;
  std::vector<Feature> features_;
  std::vector<float> offset_, inv_scale_;
  std::vector<ObstacleKind> classes_;
  std::vector<std::size_t> start_, count_;  // per class: its first support vector, how many
  std::size_t sv_count_ = 0;
  // rbf: the support vectors (sv_count x features), their squared norms, the coefficient
  // rows, and the scratch vectors.
  Eigen::MatrixXf sv_;
  Eigen::ArrayXf sv_norm2_;
  std::vector<Eigen::ArrayXf> coef_;
  Eigen::VectorXf dot_;
  Eigen::ArrayXf kernel_values_;
  // linear: per pair its weights (features) and rho.
  std::vector<Eigen::VectorXf> weights_;
  std::vector<float> rho_;
  // Scratch: the scaled point, the pair decisions, the votes, the raw point of a sweep.
  Eigen::VectorXf x_;
  std::vector<float> decision_;
  std::vector<std::uint32_t> votes_;
  std::vector<float> raw_;
};

}  // namespace footing::obstacles
