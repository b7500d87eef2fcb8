#include "footing/daemon/frame_tree.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "footing/foxglove/schemas.hpp"

namespace footing::daemon {

namespace fg = footing::foxglove;

namespace {

fg::Transform to_transform(const Eigen::Isometry3f& parent_from_child, Nanoseconds t, std::string_view parent,
                           std::string_view child) noexcept {
  const Eigen::Quaternionf q(parent_from_child.rotation());
  const Eigen::Vector3f p = parent_from_child.translation();
  return {t,
          parent,
          child,
          static_cast<double>(p.x()),
          static_cast<double>(p.y()),
          static_cast<double>(p.z()),
          static_cast<double>(q.x()),
          static_cast<double>(q.y()),
          static_cast<double>(q.z()),
          static_cast<double>(q.w())};
}

}  // namespace

std::size_t scan_transforms(const onboard_core::TerrainPipeline& pipeline, const LaserScan& scan,
                            const onboard_core::LineResult& line,
                            std::array<fg::Transform, kMaxScanTransforms>& out) noexcept {
  const Nanoseconds stamp = scan.host_stamp_ns;
  std::size_t n = 0;
  out[n++] = to_transform(pipeline.odom_from_robot(stamp), stamp, fg::kOdomFrame, fg::kRobotFrame);
  if (line.points == nullptr || line.points->empty()) return n;
  const auto& mount = pipeline.config().laser_mount;
  const float tilt = line.points->tilt_rad[line.points->size() / 2];
  const Eigen::Isometry3f robot_from_laser = mount.robot_from_tilt_base *
                                             Eigen::AngleAxisf(tilt, mount.tilt_axis.normalized()) *
                                             mount.tilted_from_scanner;
  out[n++] = to_transform(robot_from_laser, stamp, fg::kRobotFrame, fg::kLaserFrame);
  if (line.reference_ns != stamp) {
    // The cloud is in base_link at the image's time: the viewer needs odom there too.
    out[n++] = to_transform(pipeline.odom_from_robot(line.reference_ns), line.reference_ns, fg::kOdomFrame,
                            fg::kRobotFrame);
  }
  return n;
}

fg::Transform camera_transform(const onboard_core::TerrainPipelineConfig& config, Nanoseconds t) noexcept {
  return to_transform(config.camera_from_robot.inverse(), t, fg::kRobotFrame, fg::kCameraFrame);
}

MapWindow map_window(const onboard_core::TerrainPipeline& pipeline, Nanoseconds t) noexcept {
  const auto& gc = pipeline.grid().config();
  MapWindow w;
  w.stamp_ns = t;
  w.side = static_cast<std::size_t>(std::max(gc.cells, 1));
  w.cell_m = static_cast<double>(gc.cell_m);
  const Eigen::Vector3f robot = pipeline.odom_from_robot(t).translation();
  const auto half = static_cast<double>(w.side / 2);
  w.origin_x_m = (std::floor(static_cast<double>(robot.x()) / w.cell_m) - half) * w.cell_m;
  w.origin_y_m = (std::floor(static_cast<double>(robot.y()) / w.cell_m) - half) * w.cell_m;
  return w;
}

void read_map_rows(const onboard_core::TerrainPipeline& pipeline, const MapWindow& w, std::size_t row_begin,
                   std::size_t row_end, std::span<TerrainClass> terrain,
                   std::span<std::uint8_t> confidence_pct) noexcept {
  const auto& grid = pipeline.grid();
  row_end = std::min({row_end, w.side, terrain.size() / std::max<std::size_t>(w.side, 1),
                      confidence_pct.size() / std::max<std::size_t>(w.side, 1)});
  for (std::size_t r = row_begin; r < row_end; ++r) {
    for (std::size_t c = 0; c < w.side; ++c) {
      float conf = 0.0F;
      const auto x = static_cast<float>(w.origin_x_m + (static_cast<double>(c) + 0.5) * w.cell_m);
      const auto y = static_cast<float>(w.origin_y_m + (static_cast<double>(r) + 0.5) * w.cell_m);
      terrain[r * w.side + c] = grid.read(x, y, w.stamp_ns, &conf);
      confidence_pct[r * w.side + c] =
          static_cast<std::uint8_t>(std::clamp(std::lround(conf * 100.0F), 0L, 100L));
    }
  }
}

}  // namespace footing::daemon
