#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "footing/platform/image_io.hpp"
#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// Concrete with a grass square ahead-left and a metal disc-ish square ahead-right.
std::string two_patch_yaml() {
  return test::flat_yaml(R"(patches:
  - {material: grass, polygon: [[0.6, 0.05], [3.0, 0.05], [3.0, 2.0], [0.6, 2.0]]}
  - {material: metal, polygon: [[0.8, -0.6], [1.4, -0.6], [1.4, -0.1], [0.8, -0.1]]}
  - {material: sand, polygon: [[1.6, -2.0], [3.0, -2.0], [3.0, -0.1], [1.6, -0.1]]}
)");
}

}  // namespace

TEST_CASE("plumb_bob distortion and its inverse agree", "[world][camera]") {
  const Distortion d{-0.12, 0.03, 0.0005, -0.0003, 0.0};
  for (double x = -0.6; x <= 0.6; x += 0.1) {
    for (double y = -0.45; y <= 0.45; y += 0.1) {
      const Vector2d p(x, y);
      CHECK((undistort_normalized(d, distort_normalized(d, p)) - p).norm() < 1e-9);
    }
  }
  // Barrel distortion (k1 < 0) pulls a corner point toward the centre.
  CHECK(distort_normalized(d, {0.5, 0.4}).norm() < Vector2d(0.5, 0.4).norm());
}

TEST_CASE("a ground point projects to the expected pixel and label", "[world][camera]") {
  const World w(test::parse_or_die(two_patch_yaml()));
  const auto& cam = w.scene().sensor.camera;
  // The camera at (0, 0, 0.40) pitched 0.5 rad down: the optical axis meets the ground
  // 0.40 / tan(0.5) ahead, on the principal point (distortion is zero there).
  const Vector3d on_axis(0.40 / std::tan(0.5), 0.0, 0.0);
  const auto px = w.project(on_axis, 0);
  REQUIRE(px);
  CHECK(px->x() == Approx(cam.cx).margin(1e-6));
  CHECK(px->y() == Approx(cam.cy).margin(1e-6));
  // A point 0.3 m to the left on the ground: left of centre (u smaller), ray back
  // through that pixel returns to the point.
  const Vector3d left(1.2, 0.3, 0.0);
  const auto pl = w.project(left, 0);
  REQUIRE(pl);
  CHECK(pl->x() < cam.cx);
  const Vector3d ray = w.camera_pose(0).linear() * w.pixel_ray(pl->x(), pl->y());
  const auto hit = w.cast(w.camera_pose(0).translation(), ray);
  REQUIRE(hit);
  CHECK((hit->point - left).norm() < 1e-6);
  // Behind the camera: no pixel.
  CHECK_FALSE(w.project(Vector3d(-1.0, 0.0, 0.0), 0));

  footing::ImageRgb8 image;
  LabelImage labels;
  w.render(0, image, &labels);
  REQUIRE(image.width == 160);
  REQUIRE(labels.height == 120);
  auto label_at = [&](const Vector3d& p) {
    const auto q = w.project(p, 0);
    REQUIRE(q);
    return labels.at(static_cast<int>(std::lround(q->x())), static_cast<int>(std::lround(q->y())));
  };
  CHECK(label_at({1.5, 0.8, 0.0}) == TerrainClass::grass);
  CHECK(label_at({1.1, -0.35, 0.0}) == TerrainClass::metal);
  CHECK(label_at({2.2, -0.8, 0.0}) == TerrainClass::sand);
  CHECK(label_at({0.5, -0.2, 0.0}) == TerrainClass::concrete);
  // The top rows look above the horizon? Not with 0.5 rad pitch and this lens: ground.
  CHECK(labels.at(80, 119) == TerrainClass::concrete);
}

TEST_CASE("materials render with different colours; same seed, same image", "[world][camera]") {
  const World w(test::parse_or_die(two_patch_yaml()));
  footing::ImageRgb8 image, again;
  LabelImage labels;
  w.render(0, image, &labels);
  w.render(0, again);
  CHECK(image.data == again.data);
  w.render(0, again, nullptr, 3);  // bands of rows on three threads: the same image
  CHECK(image.data == again.data);

  std::array<Eigen::Vector3d, footing::kTerrainClassCount> sum{};
  std::array<int, footing::kTerrainClassCount> count{};
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto c = static_cast<std::size_t>(labels.at(x, y));
      const auto* p = image.pixel(x, y);
      sum[c] += Eigen::Vector3d(p[0], p[1], p[2]);
      ++count[c];
    }
  }
  for (auto m : footing::kMaterials) REQUIRE(count[static_cast<std::size_t>(m)] > 50);
  auto mean = [&](TerrainClass m) { return Eigen::Vector3d(sum[static_cast<std::size_t>(m)] / count[static_cast<std::size_t>(m)]); };
  const auto g = mean(TerrainClass::grass), s = mean(TerrainClass::sand), c = mean(TerrainClass::concrete),
             me = mean(TerrainClass::metal);
  CHECK(g.y() > g.x() + 15);  // grass is green
  CHECK(s.x() > s.z() + 25);  // sand is yellow-brown
  CHECK(std::abs(c.x() - c.z()) < 15);  // concrete is grey
  CHECK(me.norm() < c.norm() - 40);     // cast iron is darker than concrete
  for (const auto& [a, b] : {std::pair{g, s}, std::pair{g, c}, std::pair{g, me}, std::pair{s, c}, std::pair{s, me},
                             std::pair{c, me}})
    CHECK((a - b).norm() > 30.0);

  // Textured, not flat: concrete pixels vary.
  double var = 0;
  const auto cm = mean(TerrainClass::concrete);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (labels.at(x, y) == TerrainClass::concrete) {
        const auto* p = image.pixel(x, y);
        var += (Eigen::Vector3d(p[0], p[1], p[2]) - cm).squaredNorm();
      }
  CHECK(std::sqrt(var / count[static_cast<std::size_t>(TerrainClass::concrete)]) > 3.0);

  // Through PNG and back unchanged.
  const auto path = (std::filesystem::temp_directory_path() / "footing_world_render_test.png").string();
  REQUIRE(footing::platform::write_png(path, image));
  const auto back = footing::platform::read_image(path);
  REQUIRE(back);
  CHECK(back->data == image.data);
  std::filesystem::remove(path);
}

TEST_CASE("shade darkens the ground", "[world][camera]") {
  const World w(test::parse_or_die(test::flat_yaml(R"(lighting:
  sun_elevation_rad: 0.8
  shade:
    - {polygon: [[0.0, 0.0], [5.0, 0.0], [5.0, 3.0], [0.0, 3.0]], strength: 0.8}
)")));
  const Vector3d up(0, 0, 1);
  const double sunny = w.irradiance({1.0, -1.0, 0.0}, up, 0);
  const double shaded = w.irradiance({1.0, 1.0, 0.0}, up, 0);
  const auto& l = w.scene().lighting;
  CHECK(sunny == Approx(l.ambient + l.sun_intensity * std::sin(0.8)));
  CHECK(shaded == Approx(l.ambient + 0.2 * l.sun_intensity * std::sin(0.8)));
}
