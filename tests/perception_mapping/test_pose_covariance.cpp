#include <catch2/catch.hpp>

#include "footing/geometry/tilted_laser.hpp"
#include "footing/mapping/height_noise.hpp"

using namespace footing;

namespace {

struct Fixed final : geometry::PoseSource {
  [[nodiscard]] std::optional<Eigen::Isometry3f> world_from_robot(Nanoseconds) const noexcept override {
    return Eigen::Isometry3f::Identity();
  }
};

struct WithCovariance final : geometry::PoseSource {
  [[nodiscard]] std::optional<Eigen::Isometry3f> world_from_robot(Nanoseconds) const noexcept override {
    return Eigen::Isometry3f::Identity();
  }
  [[nodiscard]] std::optional<Eigen::Matrix<float, 6, 6>> pose_covariance(
      Nanoseconds) const noexcept override {
    Eigen::Matrix<float, 6, 6> c = Eigen::Matrix<float, 6, 6>::Identity() * 1e-4F;
    c(2, 3) = c(3, 2) = 2e-5F;  // z with roll
    return c;
  }
};

}  // namespace

TEST_CASE("a pose source without a covariance says so; one with it feeds the map's height noise") {
  const Fixed fixed;
  CHECK_FALSE(fixed.pose_covariance(0).has_value());
  const WithCovariance src;
  const auto c = src.pose_covariance(0);
  REQUIRE(c.has_value());
  const auto h = mapping::PoseHeightCovariance::from_6x6(*c);
  CHECK(h.cov(0, 0) == Approx(1e-4F));  // z
  CHECK(h.cov(0, 1) == Approx(2e-5F));  // z-roll
  CHECK(h.cov(2, 2) == Approx(1e-4F));  // pitch
}
