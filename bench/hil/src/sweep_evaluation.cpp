// See sweep_evaluation.hpp.
#include "sweep_evaluation.hpp"

#include "scoring.hpp"

namespace footing::bench::hil {

namespace {

constexpr std::size_t kMaxSweepPoints = 40'000;
constexpr std::size_t kMinSweepPoints = 500;  // fewer: the sweep is not scored

}  // namespace

SweepEvaluation::SweepEvaluation(const geometry::CameraModel& camera,
                                 const Eigen::Isometry3f& camera_from_robot,
                                 const intensity::Classifier& classifier, const BenchOptions& options,
                                 ScenarioResult& result)
    : camera_(camera),
      camera_from_robot_(camera_from_robot),
      classifier_(classifier),
      options_(options),
      result_(result) {
  config_.max_points = kMaxSweepPoints;
  for (const auto kind : options_.segmenters) {
    pipeline::BatchConfig c = config_;
    c.segmenter.kind = kind;
    c.segmenter.intensity_delta = options_.intensity_delta;
    c.segmenter.felzenszwalb.scale = options_.segment_scale;
    batch_.push_back(std::make_unique<pipeline::BatchTerrainClassifier>(camera_, c));
    for (const auto cl : options_.classifiers) result_.combos.push_back(ComboResult{kind, cl});
  }
  for (const auto cl : options_.classifiers) {
    adapters_.push_back(std::make_unique<pipeline::IntensitySegmentClassifier>(classifier_, method_of(cl)));
  }
  cloud_.reserve(config_.max_points);
  truth_.reserve(config_.max_points);
  simple_labels_.resize(config_.max_points);
  visible_.assign(config_.max_points, 0);
}

void SweepEvaluation::on_sweep(std::int64_t sweep_index, const ImageRgb8* latest_image) {
  if (sweep_index == index_) return;
  evaluate();
  cloud_.clear();
  truth_.clear();
  index_ = sweep_index;
  have_image_ = latest_image != nullptr;
  if (latest_image != nullptr) image_ = *latest_image;
}

void SweepEvaluation::add(const Point& p, TerrainClass truth) {
  if (!have_image_ || cloud_.size() >= config_.max_points) return;
  cloud_.push_back(p);
  truth_.push_back(truth);
}

void SweepEvaluation::mark_visible() {
  // Outside the image a camera-based segmenter has nothing to say (points_outside_view).
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    const auto px =
        camera_.project(camera_from_robot_ * Eigen::Vector3f(cloud_.x_m[i], cloud_.y_m[i], cloud_.z_m[i]));
    visible_[i] = px.has_value() && camera_.in_image(*px) ? 1 : 0;
    if (visible_[i] == 0 && truth_[i] != TerrainClass::unknown) ++result_.points_outside_view;
  }
}

void SweepEvaluation::score_simple(ComboResult& r) {
  classifier_.classify_points(cloud_.range_m, cloud_.intensity, intensity::Method::simple, simple_labels_);
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    if (visible_[i] != 0) score(r, classifier_.terrain_of(simple_labels_[i].material), truth_[i]);
  }
}

void SweepEvaluation::score_batch(std::size_t s, std::size_t c, ComboResult& r) {
  auto summary = batch_[s]->run(image_, cloud_, camera_from_robot_, *adapters_[c]);
  if (!summary) return;
  const auto labels = batch_[s]->point_labels();
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    if (visible_[i] != 0) score(r, labels[i], truth_[i]);
  }
  // The report's overlay: Color segments with the table's last classifier.
  if (options_.segmenters[s] == pipeline::SegmenterKind::color && c + 1 == options_.classifiers.size()) {
    result_.overlay_image = image_;
    result_.overlay_points.clear();
    const auto pix = batch_[s]->point_pixels();
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
      if (pix[i] < 0) continue;
      result_.overlay_points.push_back({static_cast<float>(pix[i] % image_.width),
                                        static_cast<float>(pix[i] / image_.width), labels[i], truth_[i]});
    }
  }
}

void SweepEvaluation::evaluate() {
  if (!have_image_ || cloud_.size() < kMinSweepPoints) return;
  ++result_.sweeps;
  mark_visible();
  std::size_t combo = 0;
  for (std::size_t s = 0; s < batch_.size(); ++s) {
    for (std::size_t c = 0; c < options_.classifiers.size(); ++c, ++combo) {
      auto& r = result_.combos[combo];
      if (options_.classifiers[c] == BenchClassifier::simple) {
        score_simple(r);
      } else {
        score_batch(s, c, r);
      }
    }
  }
}

}  // namespace footing::bench::hil
