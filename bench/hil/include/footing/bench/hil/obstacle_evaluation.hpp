// The ground of each tilt sweep (perception/obstacles' GroundEstimator, as configured by
// default) against the world's per-return truth (issue 15), and optionally paper 001's
// per-point features of the estimator's obstacle points written for training
// (--obstacle-features; docs/file-formats.md, "Obstacle features CSV"), and with a model
// (--obstacle-model) the soft/hard classifier on those points, scored against the truth.
//
// A sweep is the bench's (half a nod): its points, from the pipeline's scan lines, are
// moved to the robot frame at the sweep's first line's reference time, the estimator runs
// on them when the next sweep starts (and at the end), seeded from the previous sweep as
// on the robot. Every point, in or out of the camera's view, is scored.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "footing/bench/hil/object_evaluation.hpp"
#include "footing/bench/hil/obstacle_metrics.hpp"
#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/geometry/tilted_laser.hpp"
#include "footing/geometry/projection.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "footing/obstacles/obstacle_classifier.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/obstacles/point_features.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/sim/devices/world_range_source.hpp"

namespace footing::bench::hil {

class ObstacleEvaluation {
 public:
  // features: where the feature rows go (null: none are computed). scenario: their first
  // column. sensor_origin_m: where the beams start, robot frame (f19). model: the soft/hard
  // classifier's (null: none; must pass check_obstacle_model, else it is ignored and the
  // columns stay empty). object_features (with object_metrics): the sweep's obstacle points
  // are also clustered into objects and their rows written (object_evaluation.hpp). Allocates the estimator's, the features', the classifier's and the
  // sweep's buffers.
  ObstacleEvaluation(std::string scenario, const geometry::CameraModel& camera,
                     const Eigen::Isometry3f& camera_from_robot, const Eigen::Vector3f& sensor_origin_m,
                     std::ostream* features, ObstacleMetrics& metrics,
                     const obstacles::ObstacleModel* model = nullptr, std::ostream* object_features = nullptr,
                     ObjectMetrics* object_metrics = nullptr);

  // The sweep a scan belongs to: on a new one the previous is evaluated. latest_image
  // (may be null) is the camera image of the new sweep, for the features' colour.
  void on_sweep(std::int64_t sweep_index, const ImageRgb8* latest_image);
  // One scan line of the pipeline and the truth of the scan it came from (may be null).
  void add_line(const onboard_core::LineResult& line, const sim::ScanTruth* truth,
                const geometry::PoseSource& poses);
  // Evaluates the sweep collected so far (the end of the run).
  void evaluate();

 private:
  bool compute_features(const obstacles::GroundFit& fit);
  void classify();
  void write_features();

  std::string scenario_;
  const Eigen::Isometry3f camera_from_robot_;
  std::ostream* features_out_;
  ObstacleMetrics& m_;
  obstacles::GroundEstimator ground_;
  std::unique_ptr<obstacles::PointFeatures> features_;
  std::unique_ptr<obstacles::ObstacleClassifier> classifier_;
  std::vector<obstacles::ObstacleKind> predicted_;
  std::vector<float> margin_;
  geometry::PointProjector projector_;
  PointCloud cloud_;
  std::vector<sim::world::ReturnKind> kind_;
  std::vector<std::int32_t> object_;
  std::vector<ObjectClass> object_class_;  // the truth's, per point
  std::unique_ptr<ObjectEvaluation> objects_;
  std::vector<std::int32_t> pixel_;
  std::vector<std::uint8_t> used_;  // per truth value of the current scan: it got a point
  ImageRgb8 image_;
  bool have_image_ = false;
  bool have_reference_ = false;
  Nanoseconds reference_ns_ = 0;  // the sweep's frame: the robot at this time
  std::int64_t index_ = -1;
};

}  // namespace footing::bench::hil
