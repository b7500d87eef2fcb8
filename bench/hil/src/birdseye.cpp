// See birdseye.hpp.
#include "birdseye.hpp"

namespace footing::bench::hil {

BirdseyeLayers birdseye(const sim::world::World& world, const mapping::TerrainGrid& grid, Nanoseconds now_ns,
                        Nanoseconds t0_ns) {
  BirdseyeLayers out;
  out.width = 250;
  out.height = 250;
  out.cell_m = 0.02;
  out.forward_min_m = -0.5;
  out.left_max_m = static_cast<double>(out.width / 2) * out.cell_m;
  const auto cells = static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height);
  out.map.resize(cells);
  out.truth.resize(cells);
  const Eigen::Isometry3d pose = world.robot_pose(now_ns - t0_ns);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      // As (h - 1 - y) * cell - 0.5 and (w / 2 - x) * cell, the pictures' sampling before.
      const double fx = static_cast<double>(out.height - 1 - y) * out.cell_m + out.forward_min_m;
      const double fy = static_cast<double>(out.width / 2 - x) * out.cell_m;
      const Eigen::Vector3d p = pose * Eigen::Vector3d(fx, fy, 0.0);
      const auto i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(x);
      out.map[i] = grid.read(static_cast<float>(p.x()), static_cast<float>(p.y()), now_ns);
      out.truth[i] = world.ground_material(p.x(), p.y());
    }
  }
  return out;
}

}  // namespace footing::bench::hil
