// What the on-board pipeline needs to know about a simulated scene, in one place for the
// HIL bench and footingd's simulated devices: the camera's intrinsics and pose, the
// laser's mount, the tilt profile (index switch at phase 0.05), and an intensity model
// trained from readings of the scene's laser model.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "footing/core/detailed_error.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/geometry/tilted_laser.hpp"
#include "footing/intensity/model.hpp"
#include "footing/sim/world/world.hpp"
#include "footing/tilt/tilt_model.hpp"

namespace footing::sim {

struct SceneGeometry {
  geometry::CameraIntrinsics intrinsics;
  Eigen::Isometry3f camera_from_robot = Eigen::Isometry3f::Identity();
  geometry::TiltedLaserMount laser_mount;
  tilt::TiltWave tilt;
};

// The index switch fires at this phase of each nod, in the bench and in footingd's sim.
inline constexpr double kSimIndexPhase = 0.05;

SceneGeometry scene_geometry(const world::World& world);

// grass, sand, concrete, metal from `per_material` readings each (seed derived from
// `seed`). An error saying why when collecting or training fails, or when the model
// fails intensity::check_model (too few readings: too thin to classify).
Detailed<intensity::IntensityModel> train_scene_model(const world::Scene& scene, std::uint64_t per_material,
                                                      std::uint64_t seed);

}  // namespace footing::sim
