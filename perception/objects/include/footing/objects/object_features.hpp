// Per-object features (issue 19; paper 003, 6): for one cluster of a sweep's points
// (EuclideanClusterer::members(c)), a box from the principal axes of its points' x-y
// projection and the features the object classifier (random forest) is trained on. The
// feature vector's order is fixed (ObjectFeature; names in object_feature_names(), which
// the trainer's CSV header uses); docs/objects.md defines each value and its unit.
//
// Box: the mean and the 2 x 2 covariance of the members' (x, y); yaw is the direction of
// the larger eigenvector, 0.5 atan2(2 c_xy, c_xx - c_yy); length and width are the extents
// of the points projected on that axis and the one across it, the centre the middle of
// both extents. length >= width always (a box wider than long is turned by pi/2); yaw in
// [-pi/2, pi/2) (a box is symmetric under pi). Isotropic points give yaw 0.
//
// Heights are above the sweep's ground plane when one is given (obstacles::Plane::height_m),
// else the robot frame's z. Optional inputs: per-point soft/hard kinds (the obstacle
// classifier's output) and a camera image with each point's pixel (row-major index,
// negative for none: geometry::PointProjector's output, as obstacles::PointFeatures takes);
// without them soft_share and the mean colour are NaN.
//
// Real-time contract: the constructor allocates the median's scratch (max_points);
// compute() allocates nothing, throws nothing and makes three passes over the members plus
// a selection (std::nth_element, linear on average) for the median. Not thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "footing/obstacles/obstacle_model.hpp"

namespace footing::objects {

// Paper 003's histogram had B = 14 bins at its best (random forest, 100 trees); ours is 16
// bins of 500 raw units over 0..8000 by default (ObjectFeatureConfig), where the
// simulator's and the fixture's returns lie (a few hundred to ~6000).
inline constexpr std::size_t kIntensityBins = 16;

// Index of each value in the feature vector: first paper 003's vector (eq. 6.11: x, y, z,
// rho, I_min, I_max, I_r, I_mu, I_m, I_sigma, h[1..B]), then ours.
enum class ObjectFeature : std::uint8_t {
  length = 0,          // m, box extent along yaw                      (003: x)
  width = 1,           // m, box extent across yaw (<= length)         (003: y)
  height = 2,          // m, highest member above the ground (or z)    (003: z)
  volume_density = 3,  // points / (length x width x (height - bottom)), 1/m^3, extents
                       // floored at min_extent_m                      (003: rho)
  intensity_min = 4,   // raw UTM-30LX units
  intensity_max = 5,
  intensity_range = 6,  // max - min
  intensity_mean = 7,
  intensity_median = 8,          // the middle value (mean of the two middle ones for an even count)
  intensity_std = 9,             // population standard deviation
  intensity_bin0 = 10,           // 10..25: fraction of the members in each intensity bin (sum 1)
  bottom = 10 + kIntensityBins,  // m, lowest member above the ground (or z)
  points,                        // members
  footprint_density,             // points / (length x width), 1/m^2 (extents floored)
  range,                         // m, mean of the members' range_m (from the sensor)
  soft_share,                    // soft / (soft + hard) members; NaN without kinds or none of either
  red,                           // mean camera colour of the members with a pixel, 0..255; NaN
  green,                         //   without an image or when no member has a pixel
  blue,
  // The 3-D spread of the members (eigenvalues l1 >= l2 >= l3 of their covariance, e1 and
  // e3 the first and last axes): what the x-y box and the height do not say about shape.
  // All 0 for members at one point.
  linearity,    // (l1 - l2) / l1: 1 for a line of points (a post seen edge-on), 0 for a ball
  planarity,    // (l2 - l3) / l1: 1 for a plane (a wall, a seat), 0 for a line or a ball
  scattering,   // l3 / l1: 1 for a ball of points (a bush), 0 for a line or a plane
  verticality,  // abs(e1.z): 1 when the main axis stands upright (post, trunk), 0 lying
  normal_z,     // abs(e3.z): 1 for a horizontal plane (a seat, a rock's top), 0 for an upright one
};
inline constexpr std::size_t kObjectFeatureCount = static_cast<std::size_t>(ObjectFeature::normal_z) + 1U;

[[nodiscard]] constexpr std::size_t feature_index(ObjectFeature f) noexcept {
  return static_cast<std::size_t>(f);
}

// The names of the vector's values in its order ("length_m", ..., "intensity_bin0", ...):
// the object trainer's CSV header.
[[nodiscard]] const std::array<std::string_view, kObjectFeatureCount>& object_feature_names() noexcept;

struct ObjectBox {
  float centre_x_m = 0.0F, centre_y_m = 0.0F;  // robot frame
  float yaw_rad = 0.0F;                        // of the length axis, [-pi/2, pi/2)
  float length_m = 0.0F, width_m = 0.0F;       // length_m >= width_m
};

struct ObjectFeatures {
  ObjectBox box;
  float height_m = 0.0F, bottom_m = 0.0F;
  std::uint32_t points = 0;
  float footprint_density_per_m2 = 0.0F;
  float volume_density_per_m3 = 0.0F;
  float intensity_min = 0.0F, intensity_max = 0.0F;
  float intensity_mean = 0.0F, intensity_median = 0.0F, intensity_std = 0.0F;
  std::array<float, kIntensityBins> intensity_histogram{};  // fractions, sum 1
  float range_m = 0.0F;
  float soft_share = 0.0F;                      // NaN: no kinds
  float red = 0.0F, green = 0.0F, blue = 0.0F;  // NaN: no colour
  float linearity = 0.0F, planarity = 0.0F, scattering = 0.0F, verticality = 0.0F, normal_z = 0.0F;

  // The values in ObjectFeature's order.
  [[nodiscard]] std::array<float, kObjectFeatureCount> vector() const noexcept;
};

struct ObjectFeatureConfig {
  std::size_t max_points = 32768;  // the largest cluster (the median's scratch)
  // The histogram's range (raw units; UTM-30LX intensities are 0..~16000): kIntensityBins
  // equal bins, values below the first or above the last counted in the end bins.
  float histogram_min = 0.0F;
  float histogram_max = 8000.0F;
  // The densities floor each box extent at this, so a flat or one-line cluster has a
  // finite density.
  float min_extent_m = 0.05F;
};

struct ObjectFeatureInput {
  const PointCloud* cloud = nullptr;
  std::span<const std::uint32_t> members;           // the cluster's point indices
  const obstacles::Plane* ground = nullptr;         // optional: heights above it (else z)
  std::span<const obstacles::ObstacleKind> kind{};  // optional, parallel to the cloud
  const ImageRgb8* image = nullptr;                 // optional, with pixel_of_point
  std::span<const std::int32_t> pixel_of_point{};   // parallel to the cloud
};

class ObjectFeatureExtractor {
 public:
  // Allocates the median's scratch (max_points floats): start-up only.
  explicit ObjectFeatureExtractor(const ObjectFeatureConfig& config);

  // invalid_argument: no cloud, no members, a member outside the cloud, kind or
  // pixel_of_point given but not parallel to the cloud, histogram_max <= histogram_min,
  // min_extent_m not > 0; capacity_exceeded: more than max_points members.
  [[nodiscard]] Result<ObjectFeatures> compute(const ObjectFeatureInput& input) noexcept;

  [[nodiscard]] const ObjectFeatureConfig& config() const noexcept { return config_; }

 private:
  ObjectFeatureConfig config_;
  std::vector<float> scratch_;  // the members' intensities, for the median
};

}  // namespace footing::objects
