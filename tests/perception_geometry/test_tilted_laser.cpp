#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "footing/geometry/tilted_laser.hpp"

using namespace footing;
using namespace footing::geometry;

namespace {

LaserScan one_step_scan(float angle_rad, float range_m, Nanoseconds t_ns) {
  LaserScan s;
  s.host_stamp_ns = t_ns;
  s.step_period_ns = 25 * kNsPerUs;
  s.scan_index = 7;
  s.steps.push_back({angle_rad, range_m, 1234.0F, 540, 0});
  return s;
}

// Scanner 0.38 m above the robot origin, on a servo that pitches about y.
TiltedLaserMount cart_mount() {
  TiltedLaserMount m;
  m.robot_from_tilt_base = Eigen::Isometry3f(Eigen::Translation3f(0.0F, 0.0F, 0.38F));
  return m;
}

struct Straight final : PoseSource {
  float speed_mps = 1.0F;
  std::optional<Eigen::Isometry3f> world_from_robot(Nanoseconds t) const noexcept override {
    if (t < 0) return std::nullopt;
    return Eigen::Isometry3f(Eigen::Translation3f(speed_mps * static_cast<float>(t) * 1e-9F, 0.0F, 0.0F));
  }
};

}  // namespace

TEST_CASE("tilt profile interpolates linearly and does not extrapolate") {
  TiltHistory p(8);
  CHECK_FALSE(p.tilt_at(0));
  REQUIRE(p.add(1000, 0.0F));
  REQUIRE(p.add(2000, 1.0F));
  REQUIRE(p.add(4000, -1.0F));
  CHECK(*p.tilt_at(1000) == 0.0F);
  CHECK(*p.tilt_at(1500) == Approx(0.5F));
  CHECK(*p.tilt_at(3000) == Approx(0.0F));
  CHECK(*p.tilt_at(4000) == -1.0F);
  CHECK_FALSE(p.tilt_at(999));
  CHECK_FALSE(p.tilt_at(4001));
  CHECK(p.add(4000, 0.0F).error() == Error::invalid_argument);  // stamps must grow
  CHECK(p.size() == 3);
}

TEST_CASE("tilt profile ring keeps the newest samples") {
  TiltHistory p(3);
  for (int i = 0; i < 5; ++i) REQUIRE(p.add(i * 100, static_cast<float>(i)));
  CHECK(p.size() == 3);
  CHECK_FALSE(p.tilt_at(150));
  CHECK(*p.tilt_at(250) == Approx(2.5F));
  CHECK(*p.tilt_at(400) == 4.0F);
}

TEST_CASE("a step straight ahead with the scanner pitched down hits the ground where expected") {
  TiltHistory tilt(4);
  const float pitch = 0.3F;
  REQUIRE(tilt.add(0, pitch));
  REQUIRE(tilt.add(kNsPerS, pitch));
  PointCloud cloud;
  cloud.reserve(4);
  const float r = 0.38F / std::sin(pitch);
  const auto counts = scan_to_points(one_step_scan(0.0F, r, 1000), tilt, cart_mount(), nullptr, 0, cloud);
  REQUIRE(counts.appended == 1);
  const Point p = cloud.at(0);
  CHECK(p.x_m == Approx(r * std::cos(pitch)));
  CHECK(p.y_m == Approx(0.0F).margin(1e-6));
  CHECK(p.z_m == Approx(0.0F).margin(1e-5));
  CHECK(p.tilt_rad == pitch);
  CHECK(p.stamp_ns == 1000);
  CHECK(p.scan_index == 7);
  CHECK(p.step_index == 540);
  CHECK(p.intensity == 1234.0F);
}

TEST_CASE("each step takes the tilt at its own time") {
  TiltHistory tilt(4);
  REQUIRE(tilt.add(0, 0.0F));
  REQUIRE(tilt.add(1000 * kNsPerUs, 1.0F));  // 1 rad per ms
  LaserScan s;
  s.host_stamp_ns = 0;
  s.step_period_ns = 100 * kNsPerUs;
  for (std::uint16_t i = 0; i < 5; ++i) s.steps.push_back({0.0F, 2.0F, 0.0F, i, 0});
  PointCloud cloud;
  cloud.reserve(8);
  TiltedLaserMount m;
  REQUIRE(scan_to_points(s, tilt, m, nullptr, 0, cloud).appended == 5);
  for (std::size_t i = 0; i < 5; ++i) {
    const float t = 0.1F * static_cast<float>(i);
    CHECK(cloud.tilt_rad[i] == Approx(t));
    CHECK(cloud.x_m[i] == Approx(2.0F * std::cos(t)));
    CHECK(cloud.z_m[i] == Approx(-2.0F * std::sin(t)).margin(1e-6));
    CHECK(cloud.stamp_ns[i] == static_cast<Nanoseconds>(i) * 100 * kNsPerUs);
  }
}

TEST_CASE("steps are dropped and counted for each reason") {
  TiltHistory tilt(4);
  REQUIRE(tilt.add(0, 0.0F));
  REQUIRE(tilt.add(300 * kNsPerUs, 0.0F));
  LaserScan s;
  s.host_stamp_ns = 0;
  s.step_period_ns = 100 * kNsPerUs;
  s.steps.push_back({0.0F, std::nanf(""), 0.0F, 0, 10});  // sensor error
  s.steps.push_back({0.0F, 0.05F, 0.0F, 1, 0});           // too near
  s.steps.push_back({0.0F, 1.0F, 0.0F, 2, 0});            // good
  s.steps.push_back({0.0F, 1.0F, 0.0F, 3, 0});            // good, but the cloud is full
  s.steps.push_back({0.0F, 1.0F, 0.0F, 4, 0});            // after the tilt profile
  PointCloud cloud;
  cloud.reserve(1);
  const auto c = scan_to_points(s, tilt, TiltedLaserMount{}, nullptr, 0, cloud);
  CHECK(c.sensor_error == 1);
  CHECK(c.out_of_range == 1);
  CHECK(c.appended == 1);
  CHECK(c.cloud_full == 1);
  CHECK(c.no_tilt == 1);
  CHECK(cloud.size() == 1);
}

TEST_CASE("with a pose source, points are carried to the robot frame at the reference time") {
  TiltHistory tilt(4);
  REQUIRE(tilt.add(0, 0.0F));
  REQUIRE(tilt.add(10 * kNsPerS, 0.0F));
  Straight motion;  // 1 m/s forward
  PointCloud cloud;
  cloud.reserve(4);
  // Measured 0.5 s before the reference: the robot has since moved 0.5 m forward, so the
  // point is 0.5 m nearer in the reference frame.
  const auto c = scan_to_points(one_step_scan(0.0F, 3.0F, 2 * kNsPerS), tilt, TiltedLaserMount{}, &motion,
                                2 * kNsPerS + kNsPerS / 2, cloud);
  REQUIRE(c.appended == 1);
  CHECK(cloud.x_m[0] == Approx(2.5F));
  // No pose at the step's time: dropped and counted.
  const auto c2 = scan_to_points(one_step_scan(0.0F, 3.0F, -5), tilt, TiltedLaserMount{}, &motion, 0, cloud);
  CHECK(c2.appended == 0);
  CHECK(c2.no_tilt + c2.no_pose == 1);
}
