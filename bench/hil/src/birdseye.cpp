// See birdseye.hpp.
#include "birdseye.hpp"

#include <algorithm>

#include "footing/bench/hil/report.hpp"

namespace footing::bench::hil {

ImageRgb8 birdseye(const sim::world::World& world, const mapping::TerrainGrid& grid, Nanoseconds now_ns,
                   Nanoseconds t0_ns) {
  const double px_m = 0.02;
  const int w = 250, h = 250;
  const Eigen::Isometry3d pose = world.robot_pose(now_ns - t0_ns);
  ImageRgb8 out;
  out.resize(2 * w + 4, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // Robot frame: forward up the image, left to the left.
      const double fx = (static_cast<double>(h - 1 - y)) * px_m - 0.5;
      const double fy = (static_cast<double>(w / 2 - x)) * px_m;
      const Eigen::Vector3d p = pose * Eigen::Vector3d(fx, fy, 0.0);
      const auto label = grid.read(static_cast<float>(p.x()), static_cast<float>(p.y()), now_ns);
      const auto truth = world.ground_material(p.x(), p.y());
      const auto cl = class_colour(label, {60, 60, 60});
      const auto ct = class_colour(truth, {60, 60, 60});
      std::copy(cl.begin(), cl.end(), out.pixel(x, y));
      std::copy(ct.begin(), ct.end(), out.pixel(w + 4 + x, y));
    }
  }
  return out;
}

}  // namespace footing::bench::hil
