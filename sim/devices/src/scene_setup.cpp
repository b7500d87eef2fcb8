#include "footing/sim/devices/scene_setup.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "footing/intensity/model_check.hpp"
#include "footing/intensity/train.hpp"
#include "footing/sim/world/collect.hpp"

namespace footing::sim {

namespace {

Eigen::Vector3f to_f(const world::Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

}  // namespace

SceneGeometry scene_geometry(const world::World& w) {
  const world::Scene& s = w.scene();
  const world::CameraMount& cam = s.sensor.camera;
  SceneGeometry g;
  g.intrinsics.width_px = cam.width_px;
  g.intrinsics.height_px = cam.height_px;
  g.intrinsics.fx_px = cam.fx;
  g.intrinsics.fy_px = cam.fy;
  g.intrinsics.cx_px = cam.cx;
  g.intrinsics.cy_px = cam.cy;
  g.intrinsics.distortion = {cam.distortion.k1, cam.distortion.k2, cam.distortion.p1, cam.distortion.p2,
                             cam.distortion.k3};
  g.camera_from_robot = (w.camera_pose(0).inverse() * w.robot_pose(0)).cast<float>();
  g.laser_mount.robot_from_tilt_base = Eigen::Isometry3f::Identity();
  g.laser_mount.robot_from_tilt_base.translation() = to_f(s.sensor.tilt_axis_m);
  g.laser_mount.tilted_from_scanner = Eigen::Isometry3f::Identity();
  g.laser_mount.tilted_from_scanner.translation() = to_f(s.sensor.laser_offset_m);
  g.tilt.min_angle_rad = s.tilt.min_rad;
  g.tilt.max_angle_rad = s.tilt.max_rad;
  g.tilt.period_ns = static_cast<Nanoseconds>(std::llround(s.tilt.period_s * 1e9));
  g.tilt.index_phase = kSimIndexPhase;
  return g;
}

Detailed<intensity::IntensityModel> train_scene_model(const world::Scene& scene, std::uint64_t per_material,
                                                      std::uint64_t seed) {
  std::vector<float> range, inten;
  std::vector<std::uint16_t> mat;
  const std::size_t n = static_cast<std::size_t>(per_material) * 4;
  range.reserve(n);
  inten.reserve(n);
  mat.reserve(n);
  world::CollectOptions co;
  co.per_material = per_material;
  co.seed = seed * 7919U + 13U;
  const auto sink = [&](const world::Reading& r) {
    range.push_back(r.range_m);
    inten.push_back(r.intensity);
    mat.push_back(static_cast<std::uint16_t>(static_cast<int>(r.material) - 1));  // grass=0 .. metal=3
  };
  if (!world::collect_readings(scene.laser, co, sink)) {
    return fail(Error::invalid_argument, "collecting training readings failed");
  }
  const std::vector<std::string> names = {"grass", "sand", "concrete", "metal"};
  auto model =
      intensity::train(intensity::TrainingInput{range, inten, mat, names}, intensity::TrainingOptions{});
  if (!model) return fail(model.error(), "training failed: " + std::string(to_string(model.error())));
  // The same checks a model file gets: too few readings train a model that labels nothing.
  if (auto c = intensity::check_model(*model); !c) {
    return fail(c.error().code, "the model trained from " + std::to_string(per_material) +
                                    " readings per material of scene " + scene.name +
                                    " is refused: " + c.error().message);
  }
  return std::move(*model);
}

}  // namespace footing::sim
