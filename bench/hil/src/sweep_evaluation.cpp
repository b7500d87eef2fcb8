// See sweep_evaluation.hpp.
#include "sweep_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "footing/pipeline/intensity_reference.hpp"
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
  if (intensity::fits_contamination(classifier_.options())) {
    scratch_ = intensity::SegmentScratch(pipeline::IntensitySegmentClassifier::kDefaultScratchPoints);
  }
  config_.max_points = kMaxSweepPoints;
  for (const auto kind : options_.segmenters) {
    pipeline::BatchConfig c = config_;
    c.segmenter.kind = kind;
    c.segmenter.intensity = options_.intensity;
    if (options_.intensity_normalise) c.segmenter.intensity_reference = pipeline::intensity_reference(result.model);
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
  // Segment sizes (ids: compact for laser/intensity/cloud, Felzenszwalb's for color).
  const auto ids = batch_[s]->point_segments();
  std::uint32_t top = 0;
  for (const std::uint32_t id : ids) {
    if (id != segmentation::kNoSegment) top = std::max(top, id + 1);
  }
  size_scratch_.assign(top, 0);
  for (const std::uint32_t id : ids) {
    if (id != segmentation::kNoSegment) ++size_scratch_[id];
  }
  for (const std::uint32_t k : size_scratch_) {
    if (k > 0) r.segment_sizes.push_back(k);
  }
  ++r.sweeps;
  if (options_.segment_records && options_.segmenters[s] == pipeline::SegmenterKind::color &&
      options_.classifiers[c] == BenchClassifier::likelihood) {
    record_segments(*batch_[s]);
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

void SweepEvaluation::record_segments(const pipeline::BatchTerrainClassifier& batch) {
  // Points grouped by segment id (a sort of the indices: diagnosis, not the real-time path).
  const auto seg = batch.point_segments();
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < seg.size(); ++i) {
    if (seg[i] != segmentation::kNoSegment) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return seg[a] < seg[b]; });
  const std::size_t materials = classifier_.material_count();
  const double cap = classifier_.options().max_point_log_ratio_nats;
  std::vector<double> lp(materials);
  for (std::size_t b = 0; b < order.size();) {
    std::size_t e = b;
    while (e < order.size() && seg[order[e]] == seg[order[b]]) ++e;
    SegmentRecord rec;
    rec.sweep = evaluated_ - 1;
    rec.segment = seg[order[b]];
    rec.points = static_cast<std::uint32_t>(e - b);
    seg_range_.clear();
    seg_intensity_.clear();
    rec.min_range_m = std::numeric_limits<float>::infinity();
    rec.max_range_m = 0.0F;
    double range_sum = 0.0;
    std::array<double, kTerrainClassCount> ll{};
    std::array<bool, kTerrainClassCount> has{};
    std::size_t used = 0;
    for (std::size_t k = b; k < e; ++k) {
      const std::uint32_t i = order[k];
      ++rec.truth[static_cast<std::size_t>(truth_[i])];
      seg_range_.push_back(cloud_.range_m[i]);
      seg_intensity_.push_back(cloud_.intensity[i]);
      range_sum += static_cast<double>(cloud_.range_m[i]);
      rec.min_range_m = std::min(rec.min_range_m, cloud_.range_m[i]);
      rec.max_range_m = std::max(rec.max_range_m, cloud_.range_m[i]);
      if (!classifier_.log_densities(cloud_.range_m[i], cloud_.intensity[i], lp)) continue;
      const double top = *std::max_element(lp.begin(), lp.end());
      if (!std::isfinite(top)) continue;
      ScenarioResult::SegmentPoint sp;
      sp.record = static_cast<std::uint32_t>(result_.segments.size());
      sp.truth = truth_[i];
      sp.range_m = cloud_.range_m[i];
      sp.log_density.fill(-std::numeric_limits<float>::infinity());
      for (std::size_t m = 0; m < materials; ++m) {
        sp.log_density[static_cast<std::size_t>(classifier_.terrain_of(static_cast<std::int8_t>(m)))] =
            static_cast<float>(lp[m]);
      }
      result_.segment_points.push_back(sp);
      ++used;
      for (std::size_t m = 0; m < materials; ++m) {
        const auto t = static_cast<std::size_t>(classifier_.terrain_of(static_cast<std::int8_t>(m)));
        ll[t] += std::max(lp[m], top - cap);
        has[t] = true;
      }
    }
    rec.mean_range_m = static_cast<float>(range_sum / static_cast<double>(rec.points));
    for (std::size_t t = 0; t < kTerrainClassCount; ++t) {
      rec.mean_log_density[t] = has[t] && used > 0 ? static_cast<float>(ll[t] / static_cast<double>(used))
                                                   : -std::numeric_limits<float>::infinity();
    }
    if (rec.points >= config_.min_points) {
      const intensity::SegmentLabel l = classifier_.classify_segment(seg_range_, seg_intensity_, intensity::Method::likelihood, &scratch_);
      rec.label = l.terrain;
      rec.best = classifier_.terrain_of(l.best);
      rec.margin_nats = l.margin;
      // The majority truth's points alone.
      std::size_t major = static_cast<std::size_t>(kMaterials[0]);
      for (const TerrainClass c : kMaterials) {
        if (rec.truth[static_cast<std::size_t>(c)] > rec.truth[major]) major = static_cast<std::size_t>(c);
      }
      pure_range_.clear();
      pure_intensity_.clear();
      for (std::size_t k = b; k < e; ++k) {
        const std::uint32_t i = order[k];
        if (static_cast<std::size_t>(truth_[i]) != major) continue;
        pure_range_.push_back(cloud_.range_m[i]);
        pure_intensity_.push_back(cloud_.intensity[i]);
      }
      if (pure_range_.size() >= config_.min_points) {
        rec.pure_label = classifier_.classify_segment(pure_range_, pure_intensity_, intensity::Method::likelihood, &scratch_).terrain;
      }
    }
    result_.segments.push_back(rec);
    b = e;
  }
}

void SweepEvaluation::evaluate() {
  if (!have_image_ || cloud_.size() < kMinSweepPoints) return;
  ++result_.sweeps;
  ++evaluated_;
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
