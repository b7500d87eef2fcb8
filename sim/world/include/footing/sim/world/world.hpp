// The simulated world: ray casting, the laser's view, the camera's view, ground truth.
// Built from a validated Scene. After construction every method is const, allocates
// nothing (render/scan write into caller buffers) and is safe to call from several
// threads at once. Random numbers are derived from (scene seed, time stamp), so a call's
// output depends only on its arguments, never on call order.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/object_class.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/sim/world/scene.hpp"

namespace footing::sim::world {

// The first surface along a ray.
struct Hit {
  double range_m = 0.0;  // distance from the ray origin
  TerrainClass material = TerrainClass::unknown;
  double incidence_rad = 0.0;                         // angle between the ray and the surface normal, 0..pi/2
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // world frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world frame, facing the ray
  int obstacle = -1;                                  // index into Scene::obstacles, -1 for the ground
  Surface surface = Surface::none;                    // the obstacle's surface (issue 15); none: material's
};

// What a laser return came from (issue 15's per-return truth): nothing, the ground (relief
// included), a soft obstacle (a Scene::vegetation volume) or a hard one (a Scene::obstacles
// surface: box, cylinder, rock, post, wall, trunk).
enum class ReturnKind : std::uint8_t { none, ground, soft, hard };
constexpr std::string_view to_string(ReturnKind k) noexcept {
  switch (k) {
    case ReturnKind::none: return "none";
    case ReturnKind::ground: return "ground";
    case ReturnKind::soft: return "soft";
    case ReturnKind::hard: return "hard";
  }
  return "none";
}

// Which steps a scan covers and how fast the mirror turns. Defaults: UTM-30LX, the full
// 270 degrees (steps 0..1080, AFRT 540, 1440 steps per turn = 0.25 degrees, 25 ms a turn).
struct ScanGeometry {
  std::uint16_t first_step = 0;
  std::uint16_t last_step = kUtm30lxLastStep;
  std::uint16_t front_step = 540;      // AFRT: the step looking along laser x
  std::uint16_t steps_per_rev = 1440;  // ARES
  Nanoseconds scan_period_ns = 25 * kNsPerMs;
  // The tilt servo keeps moving during a scan: step i sees tilt_rad + rate * (its time -
  // t). 0 holds the tilt for the whole scan (at 0.6 rad/s that is off by up to 0.9 deg).
  double tilt_rate_radps = 0.0;

  [[nodiscard]] std::size_t step_count() const noexcept {
    return last_step >= first_step ? static_cast<std::size_t>(last_step - first_step) + 1U : 0U;
  }
  // Counter-clockwise from laser x (the SCIP convention: larger steps turn left).
  [[nodiscard]] double step_angle_rad(std::uint32_t step) const noexcept;
  [[nodiscard]] Nanoseconds step_period_ns() const noexcept {
    return scan_period_ns / static_cast<Nanoseconds>(steps_per_rev);
  }
};

// One simulated step: what the sensor reports plus the ground truth behind it.
struct SimReturn {
  std::uint32_t range_mm_or_code = 0;          // >= kScipDminMm: range in mm; else a SCIP error code
  std::uint32_t intensity = 0;                 // raw units; 0 when nothing returned
  TerrainClass truth = TerrainClass::unknown;  // material hit (unknown: no surface)
  float true_range_m = 0.0F;                   // noise-free range; NaN when nothing was hit
  float incidence_rad = 0.0F;                  // NaN when nothing was hit
  float x_m = 0.0F, y_m = 0.0F, z_m = 0.0F;    // true hit point, world frame (NaN: none)
  // Issue 15: what the return came from, and which object: an index into Scene::obstacles
  // (hard) or Scene::vegetation (soft); -1 for the ground and for none.
  ReturnKind kind = ReturnKind::none;
  std::int32_t object = -1;
  // Issue 19: the object's class (Obstacle::object_class, Vegetation::object_class); unknown
  // for the ground and for none.
  ObjectClass object_class = ObjectClass::unknown;
};

// The stretch [enter_m, exit_m] of a ray inside a vegetation volume.
struct Span {
  double enter_m = 0.0;
  double exit_m = 0.0;
};

// TerrainClass per pixel, row-major; unknown where a pixel sees no surface (sky).
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<TerrainClass> labels;
  void resize(int w, int h) {
    width = w;
    height = h;
    labels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), TerrainClass::unknown);
  }
  [[nodiscard]] TerrainClass at(int x, int y) const noexcept {
    return labels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
};

// plumb_bob on normalised coordinates (x/z, y/z): distorted = f(undistorted).
Eigen::Vector2d distort_normalized(const Distortion& d, const Eigen::Vector2d& p) noexcept;
// The inverse by fixed-point iteration (as OpenCV's undistortPoints); exact to ~1e-9 for
// the mild distortion of a webcam lens.
Eigen::Vector2d undistort_normalized(const Distortion& d, const Eigen::Vector2d& p) noexcept;

class World {
 public:
  // Precondition: validate_scene(scene) succeeded. Allocates the camera's ray table
  // (width x height unit vectors).
  explicit World(Scene scene);

  [[nodiscard]] const Scene& scene() const noexcept { return scene_; }

  // Ground surface, relief included (obstacles not). O(waves + relief) per call; material
  // O((relief + patches) * polygon size).
  [[nodiscard]] double ground_height_m(double x_m, double y_m) const noexcept;
  [[nodiscard]] Eigen::Vector3d ground_normal(double x_m, double y_m) const noexcept;
  [[nodiscard]] TerrainClass ground_material(double x_m, double y_m) const noexcept;

  // Relief (issue 14): the topmost Scene::relief entry whose polygon holds (x, y), or -1;
  // and its offset over the base height field (0 outside every relief polygon).
  [[nodiscard]] int relief_at(double x_m, double y_m) const noexcept;
  [[nodiscard]] double relief_offset_m(double x_m, double y_m) const noexcept;
  // The highest surface at (x, y): the ground or an obstacle's top standing there.
  // `obstacle`, if given, is set to the obstacle's index or -1 for the ground.
  [[nodiscard]] double surface_height_m(double x_m, double y_m, int* obstacle = nullptr) const noexcept;

  // The first surface along origin + s * direction for 0 < s <= max_range_m, or nullopt.
  // `direction` need not be unit length. The height field is marched with steps bounded
  // by its Lipschitz constant, then bisected to 0.1 mm (docs/simulation.md).
  [[nodiscard]] std::optional<Hit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                        double max_range_m = 30.0) const noexcept;

  // Issue 15: the stretch of origin + s * direction (unit length), 0 <= s <= max_range_m, inside
  // vegetation volume `index` (below its top), or nullopt. Exact: the footprint is a yawed box
  // or a circle, the top a plane parallel to the ground's plane.
  [[nodiscard]] std::optional<Span> vegetation_span(std::size_t index, const Eigen::Vector3d& origin,
                                                    const Eigen::Vector3d& direction,
                                                    double max_range_m) const noexcept;
  // The fraction of a beam that crosses every vegetation volume between origin and
  // origin + range_m * direction (unit): exp(-sum density x length), Beer-Lambert.
  [[nodiscard]] double transmittance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                     double range_m) const noexcept;
  // A rock's radial perturbation g(u) in [-1, 1] (its radius is scaled by 1 + irregularity g)
  // at unit direction u of its scaled frame; 0 for other obstacles and smooth rocks.
  [[nodiscard]] double rock_perturbation(std::size_t obstacle, const Eigen::Vector3d& u) const noexcept;

  // Poses at time t (ns since the start of the scene).
  [[nodiscard]] Eigen::Isometry3d robot_pose(Nanoseconds t_ns) const noexcept;
  // The scene's tilt profile (the bench's tilt servo may use it).
  [[nodiscard]] double tilt_at_rad(Nanoseconds t_ns) const noexcept;
  // world <- laser for a tilt angle at time t.
  [[nodiscard]] Eigen::Isometry3d laser_pose(Nanoseconds t_ns, double tilt_rad) const noexcept;
  // world <- camera optical frame (z along the view, x right, y down).
  [[nodiscard]] Eigen::Isometry3d camera_pose(Nanoseconds t_ns) const noexcept;

  // One scan starting at t_ns (the time of first_step; step i at t + i * step period, with
  // the robot pose of that instant and tilt_rad + geometry.tilt_rate_radps * i * step period).
  // out.size() must equal geometry.step_count(), else invalid_argument. No allocation.
  Status scan(Nanoseconds t_ns, float tilt_rad, std::span<SimReturn> out,
              const ScanGeometry& geometry = {}) const noexcept;

  // Camera: pixel (u right, v down; pixel centres at integers) of a world point, with
  // distortion; nullopt behind the camera or outside the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point_world,
                                                       Nanoseconds t_ns) const noexcept;
  // Unit ray of pixel (u, v) in the optical frame (undistorted).
  [[nodiscard]] Eigen::Vector3d pixel_ray(double u, double v) const noexcept;

  // Renders the camera's view at t_ns into `image` (resized to the camera size if it is
  // not already) and, if given, the label image. Sets stamp_ns. threads > 1 renders bands
  // of rows on that many threads (started and joined in the call: allocates); the output
  // does not depend on the thread count.
  void render(Nanoseconds t_ns, ImageRgb8& image, LabelImage* labels = nullptr, unsigned threads = 1) const;
  // Rows [row_begin, row_end) only; image and labels must already have the camera's size.
  void render_rows(Nanoseconds t_ns, ImageRgb8& image, LabelImage* labels, int row_begin, int row_end) const;

  // The linear-light colour (0..1 per channel, before lighting) of a material at a world
  // point, for a pixel footprint of footprint_m (textures fade finer detail).
  [[nodiscard]] Eigen::Vector3d albedo(TerrainClass material, double x_m, double y_m,
                                       double footprint_m) const noexcept;
  // The same for an issue 15 surface (none: a neutral grey; use the material's).
  [[nodiscard]] Eigen::Vector3d albedo(Surface surface, double x_m, double y_m,
                                       double footprint_m) const noexcept;
  // Light falling on a surface point with normal n at time t: ambient + direct (sun, shade
  // polygons, obstacle shadows, clouds).
  [[nodiscard]] double irradiance(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                  Nanoseconds t_ns) const noexcept;

 private:
  struct PolygonIndex {
    double min_x, min_y, max_x, max_y;
  };
  [[nodiscard]] std::optional<Hit> cast_ground(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                               double max_s) const noexcept;
  [[nodiscard]] std::optional<Hit> cast_relief(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                               double max_s) const noexcept;
  // The first root in [s_begin, s_end] of the ray's height above the base height field
  // plus an offset c0 + c1 s along the ray; nullopt if none (or the ray starts below).
  [[nodiscard]] std::optional<double> march(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                            double s_begin, double s_end, double c0,
                                            double c1) const noexcept;
  [[nodiscard]] double base_height_m(double x_m, double y_m) const noexcept;  // plane + waves
  [[nodiscard]] std::optional<Hit> cast_obstacle(std::size_t i, const Eigen::Vector3d& o,
                                                 const Eigen::Vector3d& d, double max_s) const noexcept;
  [[nodiscard]] double wave_height(double x_m, double y_m) const noexcept;
  // Issue 19's bench and fence: unions of boxes in the obstacle's frame (x along its yaw, z
  // world). The first entry of the ray (lo, ld in that frame) into any part, or nullopt.
  [[nodiscard]] std::optional<Hit> cast_parts(std::size_t i, const Eigen::Vector3d& lo,
                                              const Eigen::Vector3d& ld, double max_s) const noexcept;
  // The top of the bench's or fence's parts over (lx, ly) in its frame, or -infinity.
  [[nodiscard]] double parts_top_m(std::size_t i, double lx, double ly) const noexcept;
  [[nodiscard]] std::optional<Hit> cast_rough_rock(std::size_t i, const Eigen::Vector3d& p,
                                                   const Eigen::Vector3d& ld, double max_s) const noexcept;
  // The irregular rock's implicit function in its scaled frame (< 0 inside) and its gradient.
  [[nodiscard]] double rock_field(std::size_t i, const Eigen::Vector3d& q) const noexcept;
  [[nodiscard]] Eigen::Vector3d rock_gradient(std::size_t i, const Eigen::Vector3d& q) const noexcept;
  // The laser's view through vegetation for one step (scan's helper).
  void vegetation_return(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const std::optional<Hit>& hit,
                         double limit, Rng& veg, Rng& rng, SimReturn& r) const noexcept;

  Scene scene_;
  double wave_bound_m_ = 0.0;      // sum of |amplitude|
  double wave_slope_bound_ = 0.0;  // sum of |amplitude| * 2 pi / wavelength
  std::vector<PolygonIndex> patch_bounds_;
  std::vector<PolygonIndex> shade_bounds_;
  std::vector<PolygonIndex> relief_bounds_;
  struct ReliefPlane {
    double c0_m, gx, gy;  // offset = c0 + gx x + gy y (a ramp's plane; flat: gx = gy = 0)
  };
  std::vector<ReliefPlane> relief_plane_;  // per Scene::relief entry
  double relief_min_offset_m_ = 0.0;       // the deepest relief (<= 0): obstacle bases reach below it
  struct WaveTerm {
    double amplitude_m, k_radpm, cos_dir, sin_dir, phase_rad;
  };
  struct ObstacleCache {
    double base_m, top_m, cos_yaw, sin_yaw, radius_m;  // radius_m: of the bounding circle
    double centre_z_m;  // rock: the ellipsoid's centre (the ground under center_m); bench, fence: that ground
  };
  std::vector<WaveTerm> waves_;          // precomputed from Scene::ground.waves
  std::vector<ObstacleCache> obstacle_;  // per Scene::obstacles entry
  // Issue 15: an irregular rock's radius is scaled by 1 + irregularity * sum c sin(f w.u + phase).
  struct RockTerm {
    double c, f, wx, wy, wz, phase;
  };
  static constexpr std::size_t kRockTerms = 6;
  std::vector<RockTerm> rock_terms_;    // kRockTerms per obstacle (unused unless irregular)
  std::vector<double> rock_lipschitz_;  // per obstacle: sum c f (the bound on |grad g|)
  struct VegetationCache {
    double cos_yaw, sin_yaw, top_offset_m;  // top(x, y) = plane(x, y) + top_offset_m
  };
  std::vector<VegetationCache> vegetation_;
  std::vector<Eigen::Vector3f> pixel_rays_;  // optical frame, row-major
  Eigen::Vector3d sun_dir_ = Eigen::Vector3d::UnitZ();
};

}  // namespace footing::sim::world
