#include "footing/onboard_core/terrain_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace footing::onboard_core {
namespace {

loco::TerrainClass to_wire(TerrainClass c) noexcept {
  return static_cast<loco::TerrainClass>(c);
}

loco::Negotiability to_wire(Negotiability n) noexcept {
  return static_cast<loco::Negotiability>(n);
}

// A metre value in wire millimetres: never the unknown value, so a step the map measured
// is sent (saturated by the transmitter if beyond the scale, and counted there).
std::uint16_t to_mm(float m) noexcept {
  if (!(m > 0.0F)) return 0;  // NaN and negatives read as 0: steps are magnitudes
  const float mm = std::min(std::round(m * 1000.0F), 65534.0F);
  return static_cast<std::uint16_t>(mm);
}

std::uint8_t to_deg(float rad) noexcept {
  if (!(rad > 0.0F)) return 0;
  const float deg = std::min(std::round(rad * 180.0F / std::numbers::pi_v<float>), 254.0F);
  return static_cast<std::uint8_t>(deg);
}

// A disabled map still exists (terrain_map() returns a reference), at the smallest size.
mapping::TerrainMapConfig map_config_of(const TerrainPipelineConfig& c) {
  if (c.map_enabled) return c.map;
  mapping::TerrainMapConfig small = c.map;
  small.cells = 16;
  return small;
}

loco::Health health_of(bool present, bool ok) noexcept {
  if (!present) return loco::Health::absent;
  return ok ? loco::Health::ok : loco::Health::fault;
}

}  // namespace

TerrainPipeline::TerrainPipeline(const TerrainPipelineConfig& config, const geometry::CameraModel& camera,
                                 const intensity::Classifier& classifier,
                                 const geometry::PoseSource* odometry)
    : config_(config),
      classifier_(classifier),
      odometry_(odometry),
      tilt_model_(config.tilt),
      tilt_samples_(64),
      streaming_(camera, config.streaming),
      segment_classifier_(classifier, config.method),
      grid_(config.grid),
      health_monitor_(config.health, config.camera_enabled),
      transmitter_(config.can_base_id),
      map_(map_config_of(config)) {
  line_.reserve(config.streaming.max_points_per_line);
  laser_only_labels_.resize(config.streaming.max_points_per_line);
  laser_only_confidence_.resize(config.streaming.max_points_per_line);
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) shape_msg_[b].band = static_cast<loco::Band>(b);
  patch_range_.resize(static_cast<std::size_t>(std::max(config.laser_only_patch_steps, 1)));
  patch_intensity_.resize(patch_range_.size());
}

Eigen::Isometry3f TerrainPipeline::odom_from_robot(Nanoseconds t_ns) const noexcept {
  if (odometry_ == nullptr) return Eigen::Isometry3f::Identity();
  return odometry_->world_from_robot(t_ns).value_or(Eigen::Isometry3f::Identity());
}

void TerrainPipeline::on_index_event(Nanoseconds stamp_ns) noexcept {
  tilt_model_.add_index(stamp_ns);
}

void TerrainPipeline::on_image(const ImageRgb8& image, const segmentation::SegmentLabels* segments) noexcept {
  const Status s =
      segments != nullptr ? streaming_.on_segmented_image(image, *segments) : streaming_.on_image(image);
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
  const auto conv =
      geometry::scan_to_points(scan, tilt_samples_, config_.laser_mount, odometry_, reference_ns, line_);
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
  if (config_.map_enabled) add_to_map(labels, laser_only, 0.5F * (*a0 + *a1), reference_ns, t0);
  result.points = &line_;
  result.labels = labels;
  result.reference_ns = reference_ns;
  result.laser_only = laser_only;
  return result;
}

void TerrainPipeline::add_to_map(const std::span<const TerrainClass> labels, bool laser_only, float tilt_rad,
                                 Nanoseconds reference_ns, Nanoseconds scan_ns) noexcept {
  // The points are in the robot frame at reference_ns, so the map gets that pose; the
  // sensor's origin and tilt axis are the mount's at the scan's mid tilt (the beams of
  // one 25 ms scan leave within a quarter-degree of it), in the same robot frame.
  const Eigen::Isometry3f odom = odom_from_robot(reference_ns);
  map_.move_to(odom.translation());
  const auto& mount = config_.laser_mount;
  const Eigen::Vector3f axis_base = mount.tilt_axis.normalized();
  mapping::ScanInput in;
  in.cloud = &line_;
  in.odom_from_robot = odom;
  in.tilt_axis_robot = mount.robot_from_tilt_base.linear() * axis_base;
  in.tilt_pivot_robot_m = mount.robot_from_tilt_base.translation();
  in.sensor_origin_robot_m = mount.robot_from_tilt_base * (Eigen::AngleAxisf(tilt_rad, axis_base) *
                                                           mount.tilted_from_scanner.translation());
  if (odometry_ != nullptr) {
    if (const auto cov = odometry_->pose_covariance(reference_ns)) {
      in.pose_covariance = mapping::PoseHeightCovariance::from_6x6(*cov);
    }
  }
  // Class evidence: the streaming labels, weighted by the laser-only verdict's confidence
  // (the camera path's per-point confidence is not exposed by the streaming classifier:
  // weight 1, as the grid's writes).
  if (labels.size() == line_.size()) {
    in.labels = labels.data();
    if (laser_only) in.confidence = laser_only_confidence_.data();
  }
  map_.add_scan(in);
  ++counters_.map_scans;
  if (!map_updated_ || scan_ns - last_map_update_ns_ >= config_.map_update_period_ns) {
    map_.update_geometry();
    map_updated_ = true;
    last_map_update_ns_ = scan_ns;
    ++counters_.map_updates;
  } else if (!map_stepped_ || scan_ns - last_spatial_ns_ >= config_.map_spatial_period_ns) {
    // Not after the scan that recomputed the derived layers: one of the two per scan.
    (void)map_.spatial_step(scan_ns);
    map_stepped_ = true;
    last_spatial_ns_ = scan_ns;
    ++counters_.map_spatial_steps;
  }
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
    const float confidence = std::clamp(verdict.confidence / config_.confidence_full_nats, 0.0F, 1.0F);
    for (std::size_t k = 0; k < len; ++k) {
      laser_only_labels_[start + k] = verdict.terrain;
      laser_only_confidence_[start + k] = confidence;
    }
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
    change_msg_.current_confidence_pct =
        ch.current == TerrainClass::unknown ? 0 : to_pct(ch.current_confidence);
    if (ch.found) {
      change_msg_.distance_mm = static_cast<std::uint16_t>(std::clamp(
          std::lround(ch.distance_m * 1000.0F), 0L, static_cast<long>(loco::kMaxChangeDistance_mm)));
      change_msg_.distance_sigma_mm =
          static_cast<std::uint16_t>(2 * std::lround(config_.zones.change_step_m * 500.0F));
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
  status_.dropped_camera_frames_total =
      static_cast<std::uint16_t>(dropped_frames_ % loco::kDroppedTotalModulo);
}

float TerrainPipeline::known_ahead_m(const Eigen::Isometry3f& pose) const noexcept {
  // The hazard search's range: from the front hips, slice by slice (change_step_m) across
  // the walking strip, while each slice's cells are known (negotiability not unknown) in
  // the share a zone needs to be free. Beyond the first slice that is not, "no hazard"
  // would claim what the map has not seen.
  const auto& layout = config_.zones;
  const float cell = map_.config().cell_m;
  const float step = std::max(layout.change_step_m, cell);
  for (float d = 0.0F; d < layout.change_lookahead_m; d += step) {
    std::uint32_t cells = 0, known = 0;
    for (float x = layout.hip_x_m + d + cell / 2; x < layout.hip_x_m + d + step; x += cell) {
      for (float y = -layout.half_width_m + cell / 2; y < layout.half_width_m; y += cell) {
        const Eigen::Vector3f p = pose * Eigen::Vector3f(x, y, 0.0F);
        ++cells;
        if (map_.negotiability_at(p.x(), p.y()) != Negotiability::unknown) ++known;
      }
    }
    if (cells == 0 ||
        static_cast<float>(known) < config_.map_readout.min_known_fraction * static_cast<float>(cells)) {
      return d;
    }
  }
  return layout.change_lookahead_m;
}

void TerrainPipeline::build_shape_messages(Nanoseconds now_ns, const Eigen::Isometry3f& pose) noexcept {
  // The same blindness as TerrainZones: with the laser or the tilt stale every zone is
  // unknown and the hazard search is not made.
  const bool blind = health_.labels_unknown || !map_.placed();
  if (!blind) {
    shape_zones_ = mapping::shape_zones(map_, pose, config_.zones, config_.map_readout, now_ns);
    hazard_ = mapping::nearest_hazard(map_, pose, config_.zones, config_.map_readout);
    searched_m_ = known_ahead_m(pose);
  } else {
    shape_zones_ = mapping::ShapeZones{};
    hazard_ = mapping::HazardAhead{};
    searched_m_ = 0.0F;
  }
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) {
    for (std::uint8_t s = 0; s < loco::kSideCount; ++s) {
      auto& z = shape_msg_[b].zone[s];
      const auto& e = shape_zones_.zone[b][s];
      z = loco::ZoneShape{};  // unknown everywhere
      if (blind) continue;
      z.negotiability = to_wire(e.negotiability);
      if (e.known_cells == 0) continue;  // no height seen: steps and slope unknown
      z.step_up_mm = to_mm(e.step_up_m);
      z.step_down_mm = to_mm(e.step_down_m);
      // A plane needs three cells off a line; fewer: the slope is not known.
      if (e.known_cells >= 3) z.slope_deg = to_deg(e.slope_rad);
    }
  }
  hazard_msg_ = loco::TerrainHazard{};
  if (blind) return;
  // The obstacle's height / gap's depth is not read out by the map (HazardAhead has none):
  // sent as unknown, which the selector does not need to stop.
  if (hazard_.found) {
    hazard_msg_.kind =
        hazard_.kind == Negotiability::gap ? loco::HazardKind::gap : loco::HazardKind::obstacle;
    hazard_msg_.distance_mm = to_mm(hazard_.distance_m);
  } else {
    hazard_msg_.kind = loco::HazardKind::none;
  }
  hazard_msg_.search_range_mm = to_mm(searched_m_);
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
    if (config_.map_enabled) {
      build_shape_messages(now_ns, odom_from_robot(now_ns));
      // After the terrain-1 messages, so their frames and counters are as before.
      for (const auto& shape : shape_msg_) {
        ++counters_.shape_frames;
        emit(transmitter_.make(shape, f));
      }
      ++counters_.shape_frames;
      emit(transmitter_.make(hazard_msg_, f));
      counters_.shape_saturated = transmitter_.saturated();
    }
    next_zones_ns_ = std::max(next_zones_ns_ + config_.zones_period_ns, now_ns);
  }
}

}  // namespace footing::onboard_core
