// The ground per sweep against the per-return truth, and the feature rows for training
// (obstacle_evaluation.hpp).
#include "footing/bench/hil/obstacle_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "footing/mapping/terrain_grid.hpp"

namespace footing::bench::hil {

namespace {

namespace world = sim::world;

constexpr std::size_t kMaxPoints = 32768;  // GroundConfig's and FeatureConfig's default

obstacles::GroundConfig ground_config() { return obstacles::GroundConfig{}; }

// The gait selector's near band (mapping::ZoneLayout's defaults: 0..0.3 m ahead of the
// front hips, 0.25 m each side of the body axis), in the sweep's robot frame.
bool in_near_zone(const Point& p) {
  static const mapping::ZoneLayout zones{};
  const float ahead = p.x_m - zones.hip_x_m;
  return ahead >= zones.band_edges_m[0] && ahead < zones.band_edges_m[1] && std::fabs(p.y_m) <= zones.half_width_m;
}

obstacles::FeatureConfig feature_config(const Eigen::Vector3f& sensor_origin_m) {
  obstacles::FeatureConfig c;
  c.max_points = kMaxPoints;
  c.sensor_origin_m = sensor_origin_m;
  // Scan lines of a bench sweep: up to 256 rows; a sweep here has ~40 (half a 2 s nod at
  // 40 scans a second).
  return c;
}

}  // namespace

ObstacleEvaluation::ObstacleEvaluation(std::string scenario, const geometry::CameraModel& camera,
                                       const Eigen::Isometry3f& camera_from_robot,
                                       const Eigen::Vector3f& sensor_origin_m, std::ostream* features,
                                       ObstacleMetrics& metrics, const obstacles::ObstacleModel* model,
                                       std::ostream* object_features, ObjectMetrics* object_metrics)
    : scenario_(std::move(scenario)),
      camera_from_robot_(camera_from_robot),
      features_out_(features),
      m_(metrics),
      ground_(ground_config()),
      projector_(camera, kMaxPoints) {
  m_.evaluated = true;
  if (model != nullptr) {
    if (auto c = obstacles::ObstacleClassifier::create(*model)) {
      classifier_ = std::make_unique<obstacles::ObstacleClassifier>(std::move(*c));
      predicted_.assign(kMaxPoints, obstacles::ObstacleKind::unknown);
      margin_.assign(kMaxPoints, 0.0F);
      m_.classified_run = true;
    }
  }
  if (features_out_ != nullptr || classifier_) {
    features_ = std::make_unique<obstacles::PointFeatures>(feature_config(sensor_origin_m));
  }
  if (object_features != nullptr && object_metrics != nullptr) {
    // The soft-share column follows the model's presence, as footing-bench's preamble does.
    objects_ = std::make_unique<ObjectEvaluation>(scenario_, object_features, model != nullptr, *object_metrics);
  }
  cloud_.reserve(kMaxPoints);
  kind_.reserve(kMaxPoints);
  object_.reserve(kMaxPoints);
  object_class_.reserve(kMaxPoints);
  pixel_.assign(kMaxPoints, geometry::kOutsideImage);
  used_.reserve(kUtm30lxStepCount);
}

void ObstacleEvaluation::on_sweep(std::int64_t sweep_index, const ImageRgb8* latest_image) {
  if (sweep_index == index_) return;
  evaluate();
  index_ = sweep_index;
  have_reference_ = false;
  have_image_ = latest_image != nullptr;
  if (latest_image != nullptr) {
    image_ = *latest_image;
    reference_ns_ = image_.stamp_ns;  // the image's robot frame, as the sweep table's
    have_reference_ = true;
  }
}

void ObstacleEvaluation::add_line(const onboard_core::LineResult& line, const sim::ScanTruth* truth,
                                  const geometry::PoseSource& poses) {
  if (line.points == nullptr) {
    // Every true return of the scan went without a point.
    if (truth != nullptr) {
      for (const auto& s : truth->steps) {
        if (s.kind == world::ReturnKind::ground) ++m_.no_point_ground;
        if (s.kind == world::ReturnKind::soft) ++m_.no_point_soft;
        if (s.kind == world::ReturnKind::hard) ++m_.no_point_hard;
      }
    }
    return;
  }
  const PointCloud& pts = *line.points;
  if (!have_reference_) {
    reference_ns_ = line.reference_ns;
    have_reference_ = true;
  }
  const auto sweep_pose = poses.world_from_robot(reference_ns_);
  const auto line_pose = poses.world_from_robot(line.reference_ns);
  const Eigen::Isometry3f to_sweep = sweep_pose && line_pose ? Eigen::Isometry3f(sweep_pose->inverse() * *line_pose)
                                                             : Eigen::Isometry3f::Identity();
  if (truth != nullptr) used_.assign(truth->steps.size(), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    world::ReturnKind kind = world::ReturnKind::none;
    std::int32_t object = -1;
    ObjectClass object_class = ObjectClass::unknown;
    if (truth != nullptr && pts.step_index[i] >= truth->first_step) {
      const std::size_t v = static_cast<std::size_t>(pts.step_index[i] - truth->first_step) /
                            std::max<std::size_t>(truth->cluster, 1U);
      if (v < truth->steps.size()) {
        kind = truth->steps[v].kind;
        object = truth->steps[v].object;
        object_class = truth->steps[v].object_class;
        used_[v] = 1;
      }
    }
    if (cloud_.size() >= kMaxPoints) {
      ++m_.over_capacity;
      continue;
    }
    Point p = pts.at(i);
    const Eigen::Vector3f q = to_sweep * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
    p.x_m = q.x();
    p.y_m = q.y();
    p.z_m = q.z();
    cloud_.push_back(p);
    kind_.push_back(kind);
    object_.push_back(object);
    object_class_.push_back(object_class);
  }
  if (truth == nullptr) return;
  for (std::size_t v = 0; v < truth->steps.size(); ++v) {
    if (used_[v] != 0) continue;
    const auto k = truth->steps[v].kind;
    if (k == world::ReturnKind::ground) ++m_.no_point_ground;
    if (k == world::ReturnKind::soft) ++m_.no_point_soft;
    if (k == world::ReturnKind::hard) ++m_.no_point_hard;
  }
}

void ObstacleEvaluation::evaluate() {
  if (cloud_.empty()) return;
  ++m_.sweeps;
  m_.points += cloud_.size();
  const auto fit = ground_.estimate(cloud_);
  if (!fit) {
    ++m_.refused;
  } else if (fit->from_seed) {
    ++m_.seeded;
  } else {
    ++m_.ransac;
  }
  const auto labels = ground_.labels();
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    const obstacles::GroundLabel l = fit ? labels[i] : obstacles::GroundLabel::unknown;
    switch (kind_[i]) {
      case world::ReturnKind::none: ++m_.no_truth; continue;
      case world::ReturnKind::ground:
        ++m_.ground;
        m_.ground_kept += l == obstacles::GroundLabel::ground ? 1U : 0U;
        break;
      case world::ReturnKind::soft:
        ++m_.soft;
        m_.soft_rejected += l == obstacles::GroundLabel::obstacle ? 1U : 0U;
        break;
      case world::ReturnKind::hard:
        ++m_.hard;
        m_.hard_rejected += l == obstacles::GroundLabel::obstacle ? 1U : 0U;
        break;
    }
    m_.unlabelled += l == obstacles::GroundLabel::unknown ? 1U : 0U;
  }
  bool featured = false;
  if (fit && features_ != nullptr) featured = compute_features(*fit);
  if (classifier_) {
    if (featured) {
      classify();
    } else {
      // No features (refused sweep): nothing is reported hard.
      for (std::size_t i = 0; i < cloud_.size(); ++i) {
        if (kind_[i] == world::ReturnKind::hard && in_near_zone(cloud_.at(i))) {
          ++m_.hard_near;
          ++m_.hard_near_soft_or_free;
        }
      }
    }
  }
  if (featured && features_out_ != nullptr) write_features();
  if (fit && objects_) {
    const std::span<const obstacles::ObstacleKind> kinds =
        featured && m_.classified_run ? std::span<const obstacles::ObstacleKind>(predicted_.data(), cloud_.size())
                                      : std::span<const obstacles::ObstacleKind>{};
    objects_->evaluate_sweep(index_, cloud_, labels, fit->plane, object_class_, object_, kinds);
  }
  cloud_.clear();
  kind_.clear();
  object_.clear();
  object_class_.clear();
}

bool ObstacleEvaluation::compute_features(const obstacles::GroundFit& fit) {
  obstacles::FeatureInput in;
  in.cloud = &cloud_;
  in.ground = ground_.labels();
  in.height_m = ground_.height_m();
  in.plane = fit.plane;
  const std::span<std::int32_t> pixels(pixel_.data(), cloud_.size());
  if (have_image_) {
    projector_.begin_frame();
    if (projector_.project(cloud_, 0, cloud_.size(), camera_from_robot_, pixels)) {
      in.image = &image_;
      in.pixel_of_point = pixels;
    }
  }
  return features_->compute(in).has_value();
}

void ObstacleEvaluation::classify() {
  const auto labels = ground_.labels();
  const std::span<obstacles::ObstacleKind> kind(predicted_.data(), cloud_.size());
  const std::span<float> margin(margin_.data(), cloud_.size());
  const auto summary = classifier_->classify_sweep(*features_, labels, kind, margin);
  if (!summary) return;
  m_.classify_missing += summary->missing_values;
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    std::size_t t = 0;
    switch (kind_[i]) {
      case world::ReturnKind::none: continue;
      case world::ReturnKind::ground: t = 0; break;
      case world::ReturnKind::soft: t = 1; break;
      case world::ReturnKind::hard: t = 2; break;
    }
    if (t == 2 && in_near_zone(cloud_.at(i))) {
      ++m_.hard_near;
      m_.hard_near_soft_or_free += kind[i] == obstacles::ObstacleKind::hard ? 0U : 1U;
    }
    if (labels[i] != obstacles::GroundLabel::obstacle) continue;
    const auto p = static_cast<std::size_t>(kind[i]);
    if (p < 3) ++m_.classified[t][p];
  }
}

void ObstacleEvaluation::write_features() {
  const auto labels = ground_.labels();
  const auto height = ground_.height_m();
  char buf[64];
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    if (labels[i] != obstacles::GroundLabel::obstacle) continue;
    if (kind_[i] == world::ReturnKind::none) {
      ++m_.feature_no_truth;
      continue;
    }
    std::ostream& o = *features_out_;
    o << scenario_ << ',' << index_ << ',' << i << ',' << world::to_string(kind_[i]) << ',' << object_[i];
    std::snprintf(buf, sizeof buf, ",%.4f", static_cast<double>(height[i]));
    o << buf;
    for (std::size_t f = 1; f <= obstacles::kFeatureCount; ++f) {
      const float v = features_->feature(static_cast<obstacles::Feature>(f))[i];
      if (std::isnan(v)) {
        o << ",nan";
      } else {
        std::snprintf(buf, sizeof buf, ",%.6g", static_cast<double>(v));
        o << buf;
      }
    }
    o << '\n';
    ++m_.feature_rows;
  }
}

}  // namespace footing::bench::hil
