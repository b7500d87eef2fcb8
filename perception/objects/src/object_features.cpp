#include "footing/objects/object_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace footing::objects {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

constexpr std::array<std::string_view, kObjectFeatureCount> kNames = {
    "length_m",
    "width_m",
    "height_m",
    "volume_density_per_m3",
    "intensity_min",
    "intensity_max",
    "intensity_range",
    "intensity_mean",
    "intensity_median",
    "intensity_std",
    "intensity_bin0",
    "intensity_bin1",
    "intensity_bin2",
    "intensity_bin3",
    "intensity_bin4",
    "intensity_bin5",
    "intensity_bin6",
    "intensity_bin7",
    "intensity_bin8",
    "intensity_bin9",
    "intensity_bin10",
    "intensity_bin11",
    "intensity_bin12",
    "intensity_bin13",
    "intensity_bin14",
    "intensity_bin15",
    "bottom_m",
    "points",
    "footprint_density_per_m2",
    "range_m",
    "soft_share",
    "red",
    "green",
    "blue",
    "linearity",
    "planarity",
    "scattering",
    "verticality",
    "normal_z",
};
static_assert(kIntensityBins == 16, "kNames lists sixteen intensity bins");

}  // namespace

const std::array<std::string_view, kObjectFeatureCount>& object_feature_names() noexcept {
  return kNames;
}

std::array<float, kObjectFeatureCount> ObjectFeatures::vector() const noexcept {
  std::array<float, kObjectFeatureCount> v{};
  v[feature_index(ObjectFeature::length)] = box.length_m;
  v[feature_index(ObjectFeature::width)] = box.width_m;
  v[feature_index(ObjectFeature::height)] = height_m;
  v[feature_index(ObjectFeature::bottom)] = bottom_m;
  v[feature_index(ObjectFeature::points)] = static_cast<float>(points);
  v[feature_index(ObjectFeature::footprint_density)] = footprint_density_per_m2;
  v[feature_index(ObjectFeature::volume_density)] = volume_density_per_m3;
  v[feature_index(ObjectFeature::intensity_min)] = intensity_min;
  v[feature_index(ObjectFeature::intensity_max)] = intensity_max;
  v[feature_index(ObjectFeature::intensity_range)] = intensity_max - intensity_min;
  v[feature_index(ObjectFeature::intensity_mean)] = intensity_mean;
  v[feature_index(ObjectFeature::intensity_median)] = intensity_median;
  v[feature_index(ObjectFeature::intensity_std)] = intensity_std;
  for (std::size_t b = 0; b < kIntensityBins; ++b)
    v[feature_index(ObjectFeature::intensity_bin0) + b] = intensity_histogram[b];
  v[feature_index(ObjectFeature::range)] = range_m;
  v[feature_index(ObjectFeature::soft_share)] = soft_share;
  v[feature_index(ObjectFeature::red)] = red;
  v[feature_index(ObjectFeature::green)] = green;
  v[feature_index(ObjectFeature::blue)] = blue;
  v[feature_index(ObjectFeature::linearity)] = linearity;
  v[feature_index(ObjectFeature::planarity)] = planarity;
  v[feature_index(ObjectFeature::scattering)] = scattering;
  v[feature_index(ObjectFeature::verticality)] = verticality;
  v[feature_index(ObjectFeature::normal_z)] = normal_z;
  return v;
}

ObjectFeatureExtractor::ObjectFeatureExtractor(const ObjectFeatureConfig& config)
    : config_(config), scratch_(config.max_points) {}

Result<ObjectFeatures> ObjectFeatureExtractor::compute(const ObjectFeatureInput& in) noexcept {
  const ObjectFeatureConfig& cfg = config_;
  if (in.cloud == nullptr || in.members.empty() || !(cfg.histogram_max > cfg.histogram_min) ||
      !(cfg.min_extent_m > 0.0F))
    return fail(Error::invalid_argument);
  if (in.members.size() > scratch_.size()) return fail(Error::capacity_exceeded);
  const PointCloud& c = *in.cloud;
  const std::size_t n = c.size();
  if ((!in.kind.empty() && in.kind.size() != n) ||
      (!in.pixel_of_point.empty() && in.pixel_of_point.size() != n))
    return fail(Error::invalid_argument);
  for (const std::uint32_t i : in.members)
    if (i >= n) return fail(Error::invalid_argument);

  const bool colour = in.image != nullptr && !in.image->empty() && !in.pixel_of_point.empty();
  const std::int64_t pixels = colour ? std::int64_t{in.image->width} * in.image->height : 0;
  const float bin_scale = static_cast<float>(kIntensityBins) / (cfg.histogram_max - cfg.histogram_min);

  // Pass 1: means, heights, histogram, kinds, colour.
  ObjectFeatures out;
  double sx = 0.0, sy = 0.0, sz = 0.0, si = 0.0, sr = 0.0;
  float top = -std::numeric_limits<float>::infinity(), bottom = std::numeric_limits<float>::infinity();
  std::array<std::uint32_t, kIntensityBins> bins{};
  float imin = std::numeric_limits<float>::infinity(), imax = -imin;
  std::size_t m = 0;
  std::uint32_t soft = 0, hard = 0, coloured = 0;
  double sred = 0.0, sgreen = 0.0, sblue = 0.0;
  for (const std::uint32_t i : in.members) {
    const float x = c.x_m[i], y = c.y_m[i], z = c.z_m[i];
    sx += double{x};
    sy += double{y};
    sz += double{z};
    si += double{c.intensity[i]};
    sr += double{c.range_m[i]};
    const float h = in.ground != nullptr ? in.ground->height_m(x, y, z) : z;
    if (!std::isnan(c.intensity[i])) {  // a NaN would break the selection's ordering
      imin = std::min(imin, c.intensity[i]);
      imax = std::max(imax, c.intensity[i]);
      scratch_[m++] = c.intensity[i];
    }
    top = std::max(top, h);
    bottom = std::min(bottom, h);
    const float b = std::floor((c.intensity[i] - cfg.histogram_min) * bin_scale);
    // NaN intensity lands in bin 0 (the comparison is false), as a below-range value.
    const std::size_t bin =
        b >= 0.0F ? std::min(static_cast<std::size_t>(std::min(b, 1e6F)), kIntensityBins - 1U) : 0U;
    ++bins[bin];
    if (!in.kind.empty()) {
      if (in.kind[i] == obstacles::ObstacleKind::soft) ++soft;
      if (in.kind[i] == obstacles::ObstacleKind::hard) ++hard;
    }
    if (colour) {
      const std::int32_t px = in.pixel_of_point[i];
      if (px >= 0 && px < pixels) {
        const std::uint8_t* rgb = in.image->pixel(px % in.image->width, px / in.image->width);
        sred += rgb[0];
        sgreen += rgb[1];
        sblue += rgb[2];
        ++coloured;
      }
    }
  }
  const auto count = static_cast<double>(in.members.size());
  const double mx = sx / count, my = sy / count, mz = sz / count, mi = si / count;

  // Pass 2: the covariance and the intensity's spread, about the means.
  double cxx = 0.0, cxy = 0.0, cyy = 0.0, cxz = 0.0, cyz = 0.0, czz = 0.0, vi = 0.0;
  for (const std::uint32_t i : in.members) {
    const double dx = double{c.x_m[i]} - mx, dy = double{c.y_m[i]} - my, dz = double{c.z_m[i]} - mz,
                 di = double{c.intensity[i]} - mi;
    cxx += dx * dx;
    cxy += dx * dy;
    cyy += dy * dy;
    cxz += dx * dz;
    cyz += dy * dz;
    czz += dz * dz;
    vi += di * di;
  }
  {
    // The 3-D shape: Eigen's closed-form 3x3 solver (fixed size, no allocation).
    Eigen::Matrix3d cov;
    cov << cxx, cxy, cxz, cxy, cyy, cyz, cxz, cyz, czz;
    cov /= count;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    const Eigen::Vector3d l = es.eigenvalues();  // ascending
    if (es.info() == Eigen::Success && l(2) > 1e-12) {
      out.linearity = static_cast<float>((l(2) - l(1)) / l(2));
      out.planarity = static_cast<float>((l(1) - std::max(l(0), 0.0)) / l(2));
      out.scattering = static_cast<float>(std::max(l(0), 0.0) / l(2));
      out.verticality = static_cast<float>(std::fabs(es.eigenvectors()(2, 2)));
      out.normal_z = static_cast<float>(std::fabs(es.eigenvectors()(2, 0)));
    }
  }
  double yaw = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);

  // Pass 3: extents along the principal axis (u) and across it (v).
  double cu = std::cos(yaw), su = std::sin(yaw);
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, vmin = umin, vmax = -umin;
  for (const std::uint32_t i : in.members) {
    const double dx = double{c.x_m[i]} - mx, dy = double{c.y_m[i]} - my;
    const double u = cu * dx + su * dy, v = -su * dx + cu * dy;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  double length = umax - umin, width = vmax - vmin;
  const double uc = 0.5 * (umin + umax), vc = 0.5 * (vmin + vmax);
  out.box.centre_x_m = static_cast<float>(mx + cu * uc - su * vc);
  out.box.centre_y_m = static_cast<float>(my + su * uc + cu * vc);
  if (width > length) {  // the spread's axis is not the longer extent: turn the box
    std::swap(length, width);
    yaw += 0.5 * std::numbers::pi;
  }
  if (yaw >= 0.5 * std::numbers::pi) yaw -= std::numbers::pi;
  if (yaw < -0.5 * std::numbers::pi) yaw += std::numbers::pi;
  out.box.yaw_rad = static_cast<float>(yaw);
  out.box.length_m = static_cast<float>(length);
  out.box.width_m = static_cast<float>(width);

  out.height_m = top;
  out.bottom_m = bottom;
  out.points = static_cast<std::uint32_t>(in.members.size());
  const double e = cfg.min_extent_m;
  const double footprint = std::max(length, e) * std::max(width, e);
  out.footprint_density_per_m2 = static_cast<float>(count / footprint);
  out.volume_density_per_m3 =
      static_cast<float>(count / (footprint * std::max(double{top} - double{bottom}, e)));
  out.intensity_mean = static_cast<float>(mi);
  out.intensity_std = static_cast<float>(std::sqrt(vi / count));
  out.intensity_min = imin;
  out.intensity_max = imax;
  // Median: the upper middle value by selection; for an even count, with the largest of
  // the lower half (nth_element leaves it there).
  if (m > 0) {
    const auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(m / 2U);
    std::nth_element(scratch_.begin(), mid, scratch_.begin() + static_cast<std::ptrdiff_t>(m));
    out.intensity_median = *mid;
    if (m % 2U == 0U)
      out.intensity_median = 0.5F * (out.intensity_median + *std::max_element(scratch_.begin(), mid));
  } else {
    out.intensity_min = out.intensity_max = out.intensity_median = kNaN;
  }
  for (std::size_t b = 0; b < kIntensityBins; ++b)
    out.intensity_histogram[b] = static_cast<float>(static_cast<double>(bins[b]) / count);
  out.range_m = static_cast<float>(sr / count);
  out.soft_share = soft + hard > 0 ? static_cast<float>(soft) / static_cast<float>(soft + hard) : kNaN;
  if (coloured > 0) {
    out.red = static_cast<float>(sred / coloured);
    out.green = static_cast<float>(sgreen / coloured);
    out.blue = static_cast<float>(sblue / coloured);
  } else {
    out.red = out.green = out.blue = kNaN;
  }
  return out;
}

}  // namespace footing::objects
