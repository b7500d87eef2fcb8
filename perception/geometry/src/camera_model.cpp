#include "footing/geometry/camera_model.hpp"

#include <cmath>

namespace footing::geometry {

Result<CameraModel> CameraModel::create(const CameraIntrinsics& in) noexcept {
  if (in.width_px <= 0 || in.height_px <= 0) return fail(Error::invalid_argument);
  if (!(in.fx_px > 0.0 && in.fy_px > 0.0) || !std::isfinite(in.fx_px) || !std::isfinite(in.fy_px) ||
      !std::isfinite(in.cx_px) || !std::isfinite(in.cy_px)) {
    return fail(Error::invalid_argument);
  }
  for (double d : in.distortion) {
    if (!std::isfinite(d)) return fail(Error::invalid_argument);
  }
  return CameraModel(in);
}

CameraModel::CameraModel(const CameraIntrinsics& in) noexcept
    : in_(in),
      fx_(static_cast<float>(in.fx_px)),
      fy_(static_cast<float>(in.fy_px)),
      cx_(static_cast<float>(in.cx_px)),
      cy_(static_cast<float>(in.cy_px)),
      k1_(static_cast<float>(in.distortion[0])),
      k2_(static_cast<float>(in.distortion[1])),
      p1_(static_cast<float>(in.distortion[2])),
      p2_(static_cast<float>(in.distortion[3])),
      k3_(static_cast<float>(in.distortion[4])) {}

Eigen::Vector2f CameraModel::distort(const Eigen::Vector2f& n) const noexcept {
  const float x = n.x(), y = n.y();
  const float r2 = x * x + y * y;
  const float radial = 1.0F + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
  return {x * radial + 2.0F * p1_ * x * y + p2_ * (r2 + 2.0F * x * x),
          y * radial + p1_ * (r2 + 2.0F * y * y) + 2.0F * p2_ * x * y};
}

Eigen::Vector2f CameraModel::undistort(const Eigen::Vector2f& d) const noexcept {
  // x = (xd - tangential(x)) / radial(x), iterated from x = xd (OpenCV's method).
  Eigen::Vector2f n = d;
  for (int i = 0; i < 20; ++i) {
    const float x = n.x(), y = n.y();
    const float r2 = x * x + y * y;
    const float radial = 1.0F + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    const float tx = 2.0F * p1_ * x * y + p2_ * (r2 + 2.0F * x * x);
    const float ty = p1_ * (r2 + 2.0F * y * y) + 2.0F * p2_ * x * y;
    n = {(d.x() - tx) / radial, (d.y() - ty) / radial};
  }
  return n;
}

std::optional<Eigen::Vector2f> CameraModel::project(const Eigen::Vector3f& p) const noexcept {
  if (!(p.z() > kMinDepth_m)) return std::nullopt;
  const Eigen::Vector2f d = distort({p.x() / p.z(), p.y() / p.z()});
  return Eigen::Vector2f{fx_ * d.x() + cx_, fy_ * d.y() + cy_};
}

Eigen::Vector3f CameraModel::unproject(const Eigen::Vector2f& px) const noexcept {
  const Eigen::Vector2f n = undistort({(px.x() - cx_) / fx_, (px.y() - cy_) / fy_});
  return {n.x(), n.y(), 1.0F};
}

bool CameraModel::in_image(const Eigen::Vector2f& px) const noexcept {
  // Pixel i covers [i - 0.5, i + 0.5).
  return px.x() >= -0.5F && px.y() >= -0.5F && px.x() < static_cast<float>(in_.width_px) - 0.5F &&
         px.y() < static_cast<float>(in_.height_px) - 0.5F;
}

}  // namespace footing::geometry
