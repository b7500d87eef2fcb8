// Issue 19 (seed 003, chapter 6): the objects of each tilt sweep, for training and scoring
// the object classifier. The ground estimator's obstacle points of a sweep (from
// ObstacleEvaluation, in the sweep's robot frame) are clustered by perception/objects'
// EuclideanClusterer (0.2 m), each cluster gets ObjectFeatureExtractor's features and the
// world's truth: the object class most of its returns came from (SimReturn::object_class,
// unknown for ground and grass returns), that object's index, and the share of the
// cluster's returns from it (purity). One row per cluster goes to --object-features
// (docs/file-formats.md, "Object features CSV"); footing_train_objects.py trains and
// cross-validates on those rows.
//
// Features that the bench cannot give for every cluster are left out of the rows rather
// than written as NaN (the trainer takes finite numbers only): colour (most objects stand
// beside the path, outside the downward camera's view) and the soft share (only with a
// soft/hard model, --obstacle-model, whose labels it then uses: never the truth's).
#pragma once

#include <array>
#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <unordered_map>

#include "footing/core/object_class.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/objects/euclidean_clusters.hpp"
#include "footing/objects/object_features.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "footing/obstacles/obstacle_model.hpp"

namespace footing::bench::hil {

struct ObjectMetrics {
  bool evaluated = false;
  std::uint64_t sweeps = 0;                                          // sweeps clustered
  std::uint64_t clusters = 0;                                        // clusters kept by the clusterer
  std::uint64_t rows = 0;                                            // feature rows written
  std::array<std::uint64_t, kObjectClassCount> clusters_by_class{};  // by majority truth
  // Dropped, counted: the clusterer's small / large / overflow clusters and their points,
  // points it refused (non-finite), sweeps it refused, clusters whose features failed.
  std::uint64_t small_clusters = 0, small_points = 0;
  std::uint64_t large_clusters = 0, overflow_clusters = 0;
  std::uint64_t invalid_points = 0, refused_sweeps = 0, feature_failures = 0;
  std::uint64_t rows_not_finite = 0;            // clusters left out for a non-finite written feature
  std::uint64_t members = 0, pure_members = 0;  // members, and those of their cluster's object
};

class ObjectEvaluation {
 public:
  // features: where the rows go (null: the clusters are only counted). with_soft_share:
  // the caller gives the soft/hard classifier's labels (the soft_share column).
  ObjectEvaluation(std::string scenario, std::ostream* features, bool with_soft_share,
                   ObjectMetrics& metrics);

  // One sweep: cloud and labels as the ground estimator saw them, its plane, and per point
  // the truth's object class and object index (-1: none); kinds: the soft/hard labels
  // (empty unless with_soft_share).
  void evaluate_sweep(std::int64_t sweep, const PointCloud& cloud,
                      std::span<const obstacles::GroundLabel> labels, const obstacles::Plane& plane,
                      std::span<const ObjectClass> truth, std::span<const std::int32_t> object,
                      std::span<const obstacles::ObstacleKind> kinds);

 private:
  std::string scenario_;
  std::ostream* out_;
  bool with_soft_share_;
  ObjectMetrics& m_;
  objects::EuclideanClusterer clusterer_;
  objects::ObjectFeatureExtractor extractor_;
  std::unordered_map<std::int32_t, std::uint32_t> counts_;  // members per object index (bench only)
};

// The first two lines of --object-features: "# footing object features, version 1" and the
// header (with the soft_share column when with_soft_share).
[[nodiscard]] std::string object_features_preamble(bool with_soft_share);

}  // namespace footing::bench::hil
