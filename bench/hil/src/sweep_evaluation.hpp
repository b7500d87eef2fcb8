// The paper's evaluation: the points of one tilt sweep (half a nod, min -> max or back)
// collected in the frame of the sweep's camera image, then batch Algorithm 1 run on them
// for every segmenter x classifier of the bench table and each label scored against the
// world's truth. Only points the camera sees are scored, for every segmenter alike.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/pipeline/batch.hpp"
#include "footing/pipeline/intensity_classifier.hpp"

namespace footing::bench::hil {

class SweepEvaluation {
 public:
  // Adds one ComboResult per segmenter x classifier to result.combos, which it scores.
  SweepEvaluation(const geometry::CameraModel& camera, const Eigen::Isometry3f& camera_from_robot,
                  const intensity::Classifier& classifier, const BenchOptions& options,
                  ScenarioResult& result);

  // The sweep a scan at `sweep_index` belongs to: on a new one the previous sweep is
  // evaluated and the new one starts with `latest_image` (null: no image yet, the sweep
  // collects nothing).
  void on_sweep(std::int64_t sweep_index, const ImageRgb8* latest_image);
  // Whether points are collected now, and the image time they are to be expressed at.
  [[nodiscard]] bool collecting() const noexcept { return have_image_; }
  [[nodiscard]] Nanoseconds image_stamp_ns() const noexcept { return image_.stamp_ns; }
  // One point (in the sweep image's robot frame) and its truth; beyond capacity ignored.
  void add(const Point& p, TerrainClass truth);
  // Scores the sweep collected so far (the end of the run).
  void evaluate();

 private:
  void mark_visible();
  void score_simple(ComboResult& r);
  void score_batch(std::size_t segmenter, std::size_t classifier, ComboResult& r);
  void record_segments(const pipeline::BatchTerrainClassifier& batch);

  const geometry::CameraModel& camera_;
  const Eigen::Isometry3f camera_from_robot_;
  const intensity::Classifier& classifier_;
  const BenchOptions& options_;
  ScenarioResult& result_;
  pipeline::BatchConfig config_;
  std::vector<std::unique_ptr<pipeline::BatchTerrainClassifier>> batch_;         // per segmenter
  std::vector<std::unique_ptr<pipeline::IntensitySegmentClassifier>> adapters_;  // per classifier
  PointCloud cloud_;
  std::vector<TerrainClass> truth_;
  std::vector<intensity::PointLabel> simple_labels_;
  std::vector<std::uint8_t> visible_;
  std::vector<std::uint32_t> size_scratch_;  // points per segment id of one batch run
  ImageRgb8 image_;
  bool have_image_ = false;
  std::int64_t index_ = -1;
  std::uint32_t evaluated_ = 0;  // sweeps evaluated so far
  std::vector<float> seg_range_, seg_intensity_, pure_range_, pure_intensity_;
  intensity::SegmentScratch scratch_;  // sized only when the classifier fits the contamination
};

}  // namespace footing::bench::hil
