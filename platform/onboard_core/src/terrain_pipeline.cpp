#include "footing/onboard_core/terrain_pipeline.hpp"

#include <algorithm>
#include <cmath>

namespace footing::onboard_core {
namespace {

loco::TerrainClass to_wire(TerrainClass c) noexcept { return static_cast<loco::TerrainClass>(c); }

loco::Health health_of(bool present, bool ok) noexcept {
  if (!present) return loco::Health::absent;
  return ok ? loco::Health::ok : loco::Health::fault;
}

}  // namespace

TerrainPipeline::TerrainPipeline(const TerrainPipelineConfig& config, const geometry::CameraModel& camera,
                                 const intensity::Classifier& classifier, const geometry::PoseSource* odometry)
    : config_(config),
      classifier_(classifier),
      odometry_(odometry),
      tilt_model_(config.tilt),
      tilt_samples_(64),
      streaming_(camera, config.streaming),
      segment_classifier_(classifier, config.method),
      grid_(config.grid),
      health_monitor_(config.health, config.camera_enabled),
      transmitter_(config.can_base_id) {
  line_.reserve(config.streaming.max_points_per_line);
  laser_only_labels_.resize(config.streaming.max_points_per_line);
  patch_range_.resize(static_cast<std::size_t>(std::max(config.laser_only_patch_steps, 1)));
  patch_intensity_.resize(patch_range_.size());
}

Eigen::Isometry3f TerrainPipeline::odom_from_robot(Nanoseconds t_ns) const noexcept {
  if (odometry_ == nullptr) return Eigen::Isometry3f::Identity();
  return odometry_->world_from_robot(t_ns).value_or(Eigen::Isometry3f::Identity());
}

void TerrainPipeline::on_index_event(Nanoseconds stamp_ns) noexcept { tilt_model_.add_index(stamp_ns); }

void TerrainPipeline::on_image(const ImageRgb8& image, const segmentation::SegmentLabels* segments) noexcept {
  const Status s = segments != nullptr ? streaming_.on_segmented_image(image, *segments) : streaming_.on_image(image);
  if (!s) {
    ++counters_.images_rejected;
    return;
  }
  ++counters_.images;
  image_stamp_ns_ = image.stamp_ns;
  have_image_ = true;
  health_monitor_.on_camera_frame(image.stamp_ns);
}

void TerrainPipeline::on_can(const hal::CanCounters& counters, hal::CanBusState state) noexcept {
  health_monitor_.on_can(counters, state);
  can_state_ = state;
}

LineResult TerrainPipeline::on_scan(const LaserScan& scan) noexcept {
  ++counters_.scans;
  health_monitor_.on_laser_scan(scan.host_stamp_ns);
  health_ = health_monitor_.evaluate(scan.host_stamp_ns);
  LineResult result;
  if (scan.steps.empty()) return result;

  // The tilt at the scan's first and last step, from the index-anchored tilt model; the
  // profile is linear in between except at the turnarounds (a quarter-degree at most for
  // a 25 ms scan, see docs/hokuyo.md).
  const Nanoseconds t0 = scan.step_stamp_ns(0);
  const Nanoseconds t1 = scan.step_stamp_ns(scan.steps.size() - 1);
  const auto a0 = tilt_model_.angle_at(t0);
  const auto a1 = tilt_model_.angle_at(t1);
  if (!a0 || !a1) {
    ++counters_.scans_without_tilt;
    counters_.points_dropped += scan.steps.size();
    return result;
  }
  tilt_samples_.clear();
  (void)tilt_samples_.add(t0, *a0);
  (void)tilt_samples_.add(std::max(t1, t0 + 1), *a1);

  const bool laser_only = !have_image_ || health_.mode == platform::PerceptionMode::laser_only;
  // Points are expressed in the robot frame at the image's time, where the camera saw them.
  const Nanoseconds reference_ns = laser_only ? t0 : image_stamp_ns_;
  line_.clear();
  const auto conv = geometry::scan_to_points(scan, tilt_samples_, config_.laser_mount, odometry_, reference_ns, line_);
  counters_.points += conv.appended;
  counters_.points_dropped += scan.steps.size() - conv.appended;

  std::span<const TerrainClass> labels;
  if (laser_only) {
    classify_laser_only(line_.size());
    labels = std::span<const TerrainClass>(laser_only_labels_.data(), line_.size());
    ++counters_.laser_only_lines;
  } else {
    auto update = streaming_.on_scan_line(line_, config_.camera_from_robot, segment_classifier_);
    if (!update) return result;
    labels = streaming_.line_labels();
  }

  const Eigen::Isometry3f odom = odom_from_robot(reference_ns);
  for (std::size_t i = 0; i < line_.size() && i < labels.size(); ++i) {
    if (labels[i] == TerrainClass::unknown) continue;
    ++counters_.points_labelled;
    const Eigen::Vector3f p = odom * Eigen::Vector3f(line_.x_m[i], line_.y_m[i], line_.z_m[i]);
    grid_.write(p.x(), p.y(), labels[i], 1.0F, line_.stamp_ns[i]);
    have_labels_ = true;
  }
  result.points = &line_;
  result.labels = labels;
  result.reference_ns = reference_ns;
  result.laser_only = laser_only;
  return result;
}

void TerrainPipeline::classify_laser_only(std::size_t n) noexcept {
  // The paper's Laser segmenter restricted to one scan line: consecutive points in patches.
  const std::size_t patch = patch_range_.size();
  for (std::size_t start = 0; start < n; start += patch) {
    const std::size_t len = std::min(patch, n - start);
    for (std::size_t k = 0; k < len; ++k) {
      patch_range_[k] = line_.range_m[start + k];
      patch_intensity_[k] = line_.intensity[start + k];
    }
    const auto verdict = segment_classifier_.classify(std::span<const float>(patch_range_.data(), len),
                                                      std::span<const float>(patch_intensity_.data(), len));
    for (std::size_t k = 0; k < len; ++k) laser_only_labels_[start + k] = verdict.terrain;
  }
}

std::uint8_t TerrainPipeline::to_pct(float confidence) const noexcept {
  const float pct = std::clamp(confidence, 0.0F, 1.0F) * 100.0F;
  return static_cast<std::uint8_t>(std::lround(pct));
}

void TerrainPipeline::build_messages(Nanoseconds now_ns) noexcept {
  health_ = health_monitor_.evaluate(now_ns);
  const Eigen::Isometry3f pose = odom_from_robot(now_ns);
  const auto zones = grid_.zones(pose, config_.zones, now_ns);
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) {
    for (std::uint8_t s = 0; s < loco::kSideCount; ++s) {
      auto& z = zones_msg_.zone[b][s];
      const auto& e = zones.zone[b][s];
      const bool blind = health_.labels_unknown;
      z.terrain_class = blind ? loco::TerrainClass::unknown : to_wire(e.terrain);
      z.confidence_pct = blind || e.terrain == TerrainClass::unknown ? 0 : to_pct(e.confidence);
    }
  }
  const auto ch = grid_.next_change(pose, config_.zones, now_ns);
  change_msg_ = loco::TerrainChange{};
  if (!health_.labels_unknown) {
    change_msg_.current_class = to_wire(ch.current);
    change_msg_.current_confidence_pct = ch.current == TerrainClass::unknown ? 0 : to_pct(ch.current_confidence);
    if (ch.found) {
      change_msg_.distance_mm = static_cast<std::uint16_t>(
          std::clamp(std::lround(ch.distance_m * 1000.0F), 0L, static_cast<long>(loco::kMaxChangeDistance_mm)));
      change_msg_.distance_sigma_mm = static_cast<std::uint16_t>(2 * std::lround(config_.zones.change_step_m * 500.0F));
      change_msg_.next_class = to_wire(ch.next);
      change_msg_.next_confidence_pct = to_pct(ch.next_confidence);
    }
  }

  status_.laser = health_of(true, health_.laser_ok);
  status_.camera = health_of(config_.camera_enabled, health_.camera_ok);
  // The tilt unit is healthy while its model can place a scan taken now: the index
  // switch fired within the model's horizon (a stuck servo or a broken switch goes stale).
  status_.tilt = tilt_model_.angle_at(now_ns).has_value() ? loco::Health::ok : loco::Health::fault;
  // CAN health follows recent trouble, not the lifetime total: degraded while errors
  // keep arriving, ok again after can_quiet_ns without a new one. Trouble is what the
  // bus counts (drops, error frames, bus-off entries, receive overflows) and every frame
  // the sink refused (a bus counts its refusals as drops too; a sink that is no bus may
  // not, and is not trusted to).
  const std::uint64_t can_trouble = health_.can_errors + counters_.frames_failed;
  if (can_trouble != can_errors_seen_) {
    can_errors_seen_ = can_trouble;
    last_can_error_ns_ = now_ns;
  }
  const bool recent_can_errors = can_errors_seen_ > 0 && now_ns - last_can_error_ns_ < config_.can_quiet_ns;
  status_.can = health_.can_bus_off ? loco::Health::fault
                                    : (recent_can_errors ? loco::Health::degraded : loco::Health::ok);
  if (!health_.laser_ok || status_.tilt == loco::Health::fault) {
    status_.state = have_labels_ ? loco::PerceptionState::fault : loco::PerceptionState::starting;
  } else if (health_.degraded || status_.can != loco::Health::ok) {
    status_.state = loco::PerceptionState::degraded;
  } else {
    status_.state = have_labels_ ? loco::PerceptionState::ok : loco::PerceptionState::starting;
  }
  status_.processing_latency_ms = std::min<std::uint16_t>(latency_ms_, loco::kMaxLatency_ms);
  status_.dropped_laser_scans_total = static_cast<std::uint16_t>(dropped_scans_ % loco::kDroppedTotalModulo);
  status_.dropped_camera_frames_total = static_cast<std::uint16_t>(dropped_frames_ % loco::kDroppedTotalModulo);
}

void TerrainPipeline::poll(Nanoseconds now_ns, FrameSink& sink, bool zones_now) noexcept {
  const bool zones_due = zones_now || now_ns >= next_zones_ns_;
  const bool status_due = now_ns >= next_status_ns_;
  if (!zones_due && !status_due) return;
  build_messages(now_ns);
  loco::TxFrame f;
  auto emit = [&](bool made) {
    if (!made) {
      ++counters_.messages_rejected;
      return;
    }
    if (sink.send(f)) {
      ++counters_.frames_sent;
    } else {
      ++counters_.frames_failed;
    }
  };
  if (status_due) {
    ++counters_.status_built;
    emit(transmitter_.make(status_, f));
    next_status_ns_ = std::max(next_status_ns_ + config_.status_period_ns, now_ns);
  }
  if (zones_due) {
    emit(transmitter_.make(zones_msg_, f));
    emit(transmitter_.make(change_msg_, f));
    next_zones_ns_ = std::max(next_zones_ns_ + config_.zones_period_ns, now_ns);
  }
}

}  // namespace footing::onboard_core
