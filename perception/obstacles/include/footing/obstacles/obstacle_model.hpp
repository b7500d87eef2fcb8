// The soft/hard obstacle classifier's model (paper 001, section IV: an SVM over the
// per-point features, trained with LIBSVM): which features, their scaling, and the
// support vectors, coefficients and offsets of LIBSVM's one-against-one decision
// functions, so that the robot evaluates the decision in memory (obstacle_classifier.hpp)
// without LIBSVM, its file I/O or its per-call allocations. Trained by
// footing-train-obstacles (perception/obstacles/tools); stored as bytes by
// encode_obstacle_model() / decode_obstacle_model() (docs/file-formats.md, "Obstacle
// model file"). Pure: bytes in, bytes out; the caller does the file I/O. Not real-time
// (allocates). Read-only once built; safe to share between threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/detailed_error.hpp"
#include "footing/obstacles/point_features.hpp"

namespace footing::obstacles {

// What a return is. The model's classes are some of ground, soft and hard (LIBSVM's
// labels are these numbers); unknown is the classifier's answer for a point it could not
// judge (no features: a refused sweep, a point off the estimator's obstacle list).
enum class ObstacleKind : std::uint8_t { ground = 0, soft = 1, hard = 2, unknown = 3 };

[[nodiscard]] constexpr std::string_view to_string(ObstacleKind k) noexcept {
  switch (k) {
    case ObstacleKind::ground: return "ground";
    case ObstacleKind::soft: return "soft";
    case ObstacleKind::hard: return "hard";
    case ObstacleKind::unknown: return "unknown";
  }
  return "unknown";
}

// LIBSVM's kernel_type numbers: K(u, v) = u . v (linear) or exp(-gamma |u - v|^2) (rbf),
// on the scaled features.
enum class KernelKind : std::uint8_t { linear = 0, rbf = 2 };

inline constexpr std::uint32_t kObstacleModelFormatVersion = 1;
inline constexpr std::size_t kMaxObstacleClasses = 3;
inline constexpr std::uint32_t kMaxSupportVectors = 1000000;

struct ObstacleModel {
  KernelKind kernel = KernelKind::rbf;
  double gamma = 0.0;  // rbf's gamma (1/unit^2 of the scaled features); 0 for linear
  double cost = 1.0;   // C of the training (kept to say how it was made; not used to classify)
  // The features, in the order of every vector below (paper numbers f1..f23), and their
  // scaling: the classifier sees (x - offset) / scale; a missing value (NaN) becomes 0,
  // the training rows' mean when the scaling is the mean and standard deviation.
  std::vector<Feature> features;
  std::vector<double> offset, scale;
  // LIBSVM's model: classes in its order (label[k]), support vectors per class (nSV[k],
  // grouped by class in that order), the vectors (sv_count x features, row-major, scaled),
  // sv_coef ((classes - 1) x sv_count, row-major) and rho (one per pair i < j, in
  // LIBSVM's order (0,1), (0,2), ..., (1,2), ...). Decision of pair (i, j):
  // sum over the SVs of classes i and j of coef * K(sv, x) - rho; > 0 votes for i.
  std::vector<ObstacleKind> classes;
  std::vector<std::uint32_t> sv_per_class;
  std::vector<double> support_vectors;
  std::vector<double> coefficients;
  std::vector<double> rho;
  // How it was trained (reported, not used): rows used, the seed of the subsampling and of
  // LIBSVM's cross-validation, the cross-validated accuracy (NaN: none), a free note (the
  // training files, at most 4,096 bytes).
  std::uint32_t training_rows = 0;
  std::uint32_t seed = 0;
  double cv_accuracy = 0.0;
  std::string note;

  [[nodiscard]] std::size_t dimensions() const noexcept { return features.size(); }
  [[nodiscard]] std::size_t sv_count() const noexcept {
    return features.empty() ? 0 : support_vectors.size() / features.size();
  }
};

// The model's content is usable: 2..3 distinct classes among ground/soft/hard, 1..23
// distinct features in 1..23, offsets finite, scales finite and > 0, gamma finite and > 0
// for rbf (0 for linear), at least one support vector per class and the vectors'
// counts consistent, every vector, coefficient and rho finite. invalid_argument, with a
// message naming the field ("feature 2: scale 0 must be > 0").
[[nodiscard]] Detailed<void> check_obstacle_model(const ObstacleModel& model);

// The model as a file (docs/file-formats.md, "Obstacle model file"): magic FTOB, version,
// payload size, CRC-32 of the payload, then the payload. The model should pass
// check_obstacle_model(); encode does not check.
[[nodiscard]] std::vector<std::uint8_t> encode_obstacle_model(const ObstacleModel& model);

// Refuses with a message saying what is wrong with the bytes (the caller puts the file's
// name in front) and a code: truncated (shorter than the header or its payload size),
// parse_error (another magic, trailing bytes, sizes that do not add up), version_mismatch,
// checksum_mismatch (CRC: a corrupted byte), invalid_argument (an unknown kernel or class,
// and whatever check_obstacle_model() refuses: a good CRC says the bytes are as written,
// not that the writer was right).
[[nodiscard]] Detailed<ObstacleModel> decode_obstacle_model(std::span<const std::uint8_t> bytes);

}  // namespace footing::obstacles
