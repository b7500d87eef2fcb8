// Training the soft/hard obstacle classifier with LIBSVM (Debian libsvm-dev; paper 001
// trains its SVM with LIBSVM too) from the bench's feature tables, and scoring a model on
// held-out rows. The trained svm_model is copied into an ObstacleModel (support vectors,
// coefficients, rho, the scaling) and freed: the robot evaluates it without LIBSVM
// (obstacle_classifier.hpp). Tool code: allocates, prints nothing unless verbose, not
// thread-safe (LIBSVM's cross-validation draws its folds from rand(), seeded here).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "feature_table.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/obstacles/obstacle_classifier.hpp"
#include "footing/obstacles/obstacle_model.hpp"

namespace footing::obstacles::tools {

struct TrainingOptions {
  std::vector<Feature> features;  // required
  std::vector<ObstacleKind> classes{ObstacleKind::soft, ObstacleKind::hard};
  KernelKind kernel = KernelKind::rbf;
  // C and rbf's gamma to try (every pair, by cross-validated accuracy; the first best
  // wins). gamma 0 means 1 / features (LIBSVM's default).
  std::vector<double> costs{10.0};
  std::vector<double> gammas{0.0};
  std::size_t per_class = 4000;  // rows drawn per class at random (seeded); 0: all
  // Split each class's draw evenly over the scenarios that have rows of it (a scenario
  // with fewer gives all it has), so that a scene with few returns of a class (a rock
  // hidden in grass) is not drowned by the others.
  bool balance_scenarios = false;
  std::uint32_t seed = 1;
  int folds = 5;                 // cross-validation folds; < 2: none
  double cache_mb = 200.0;
  double eps = 1e-3;             // LIBSVM's stopping tolerance
  std::string note;              // stored in the model (e.g. the training files)
  bool verbose = false;          // LIBSVM's own output on stdout
};

struct GridPoint {
  double cost = 0.0, gamma = 0.0;
  double cv_accuracy = -1.0;                  // -1: no cross-validation
  std::vector<double> cv_recall;              // per TrainingOptions::classes
};

struct TrainingReport {
  std::vector<std::size_t> available, used;   // rows per class (TrainingOptions::classes)
  std::size_t other_kind = 0;                 // rows of a kind not trained on, left out
  std::vector<std::size_t> missing;           // NaN values per feature in the rows used
  std::vector<GridPoint> grid;
  std::size_t chosen = 0;                     // index into grid
  double train_s = 0.0;                       // CPU seconds of the final svm_train
};

// Trains on `rows` of the table (empty: every row). invalid_argument: no feature, a class
// with no row, bad C or gamma, what svm_check_parameter refuses (its message).
Detailed<ObstacleModel> train_obstacle_model(const FeatureTable& table, std::span<const std::size_t> rows,
                                             const TrainingOptions& options, TrainingReport& report);

// Per true kind (ground, soft, hard) x predicted kind (ground, soft, hard, unknown).
struct Confusion {
  std::array<std::array<std::size_t, 4>, 3> n{};
  [[nodiscard]] std::size_t total(ObstacleKind truth) const noexcept;
  [[nodiscard]] double recall(ObstacleKind k) const noexcept;     // -1 without such rows
  // Among the rows whose true kind is listed (the bench's: soft and hard; true ground
  // called obstacle is reported apart); -1 when never predicted.
  [[nodiscard]] double precision(ObstacleKind k, std::span<const ObstacleKind> among) const noexcept;
  // Correct / rows over the true kinds listed.
  [[nodiscard]] double accuracy(std::span<const ObstacleKind> kinds) const noexcept;
};

// The model's decision on every listed row (empty: all) of the table; rows of every kind
// are scored (a soft/hard model calls a true-ground row soft or hard). missing counts
// NaN values.
Confusion score_rows(ObstacleClassifier& classifier, const FeatureTable& table, std::span<const std::size_t> rows,
                     std::size_t* missing = nullptr);

}  // namespace footing::obstacles::tools
