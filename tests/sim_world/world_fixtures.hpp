// Small scenes for the world tests.
#pragma once

#include <stdexcept>
#include <string>

#include "footing/sim/world/scene.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::sim::world::test {

// Flat ground at z = 0 (concrete unless `ground` says otherwise), a small camera, no
// obstacles, no noise in the camera.
inline std::string flat_yaml(const std::string& extra = "",
                             const std::string& ground = "ground: {default_material: concrete}") {
  return R"(
name: flat
seed: 7
)" + ground + R"(
sensor:
  tilt_axis_m: [0.0, 0.0, 0.38]
  camera: {position_m: [0.0, 0.0, 0.40], rpy_rad: [0.0, 0.5, 0.0], width_px: 160, height_px: 120,
           fx: 130.0, fy: 130.0, cx: 79.5, cy: 59.5, noise_sigma: 0.0,
           distortion: {k1: -0.1, k2: 0.02, p1: 0.001, p2: -0.0005, k3: 0.0}}
)" + extra;
}

inline Scene parse_or_die(const std::string& yaml) {
  auto s = parse_scene(yaml);
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

}  // namespace footing::sim::world::test
