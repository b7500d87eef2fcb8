// Issue 15's hard obstacles as surfaces: posts, trunks, walls and irregular rocks are hit where
// the analytic geometry says, with their surface (the laser's and the camera's material).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using Eigen::Vector3d;
using footing::TerrainClass;

namespace {

World world_with(const std::string& extra) { return World(test::parse_or_die(test::flat_yaml(extra))); }

}  // namespace

TEST_CASE("a post and a trunk are hit on their side and top at the analytic range", "[world][cast][obstacles]") {
  const World w = world_with(R"(
obstacles:
  - {shape: post, material: concrete, center_m: [5, 0], radius_m: 0.1, height_m: 1.2}
  - {shape: trunk, material: sand, center_m: [3, 2], radius_m: 0.25, height_m: 4.0}
)");
  auto hit = w.cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(4.9).margin(1e-12));
  CHECK(hit->normal.x() == Approx(-1.0));
  CHECK(hit->obstacle == 0);
  CHECK(hit->surface == Surface::wood);
  CHECK(hit->material == TerrainClass::concrete);
  hit = w.cast({5.0, 0.05, 2.0}, {0.0, 0.0, -1.0});  // onto the post's top
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(0.8).margin(1e-12));
  CHECK(hit->normal.z() == Approx(1.0));
  hit = w.cast({0.0, 0.0, 1.0}, {3.0, 2.0, 0.0});  // at the trunk's axis
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(std::hypot(3.0, 2.0) - 0.25).margin(1e-12));
  CHECK(hit->obstacle == 1);
  CHECK(hit->surface == Surface::bark);
  CHECK(hit->incidence_rad == Approx(0.0).margin(1e-6));
}

TEST_CASE("a wall is a box along its centre line, its thickness either side", "[world][cast][obstacles]") {
  const World w = world_with(R"(
obstacles:
  - {shape: wall, material: concrete, from_m: [4, -2], to_m: [4, 2], thickness_m: 0.3, height_m: 1.5}
)");
  auto hit = w.cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.85).margin(1e-12));
  CHECK(hit->normal.x() == Approx(-1.0));
  CHECK(hit->surface == Surface::masonry);
  CHECK_FALSE(w.cast({0.0, 0.0, 1.6}, {1.0, 0.0, 0.0}));   // over it
  CHECK_FALSE(w.cast({0.0, 2.1, 0.5}, {1.0, 0.0, 0.0}));   // past its end
  // The top, seen from above, is 1.5 m up.
  hit = w.cast({4.1, 0.0, 3.0}, {0.0, 0.0, -1.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(1.5).margin(1e-12));
  CHECK(w.surface_height_m(4.1, 0.0) == Approx(1.5));

  const World d = world_with(R"(
obstacles:
  - {shape: wall, material: concrete, from_m: [0, 3], to_m: [3, 0], thickness_m: 0.2, height_m: 1.0, surface: stone}
)");
  // The centre line x + y = 3 is 3 / sqrt(2) from the origin; the near face 0.1 closer.
  hit = d.cast({0.0, 0.0, 0.5}, {1.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.0 / std::sqrt(2.0) - 0.1).margin(1e-12));
  CHECK(hit->normal.x() == Approx(-std::sqrt(0.5)));
  CHECK(hit->normal.y() == Approx(-std::sqrt(0.5)));
  CHECK(hit->surface == Surface::stone);
  // Along y = 0 it crosses the face at x = 3 - 0.1 sqrt(2).
  hit = d.cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.0 - 0.1 * std::sqrt(2.0)).margin(1e-12));
}

TEST_CASE("an irregular rock is hit where its perturbed radius says", "[world][cast][obstacles]") {
  const World w = world_with(R"(
obstacles:
  - {shape: rock, material: concrete, center_m: [5, 1], size_m: [1.0, 0.8, 0.5], yaw_rad: 0.4, irregularity: 0.3, surface: stone}
  - {shape: rock, material: concrete, center_m: [9, 1], size_m: [1.0, 0.8, 0.5], yaw_rad: 0.4, irregularity: 0.3}
)");
  const Vector3d axes(0.5, 0.4, 0.5);
  const double c = std::cos(0.4), s = std::sin(0.4);
  // Rays aimed at the centre from above, in many directions: the surface along local
  // direction w (unit) is at rho = (1 + a g(u)) / |w / axes|, u = (w / axes) normalised.
  int n = 0;
  double spread_lo = 1e9, spread_hi = -1e9;
  for (double elev : {0.3, 0.6, 1.0, 1.4}) {
    for (double az = 0.0; az < 6.28; az += 0.5) {
      const Vector3d wl(std::cos(elev) * std::cos(az), std::cos(elev) * std::sin(az), std::sin(elev));
      const Vector3d ww(c * wl.x() - s * wl.y(), s * wl.x() + c * wl.y(), wl.z());  // world
      const Vector3d centre(5.0, 1.0, 0.0);
      const Vector3d origin = centre + 4.0 * ww;
      const Vector3d scaled = wl.cwiseQuotient(axes);
      const double g = w.rock_perturbation(0, scaled.normalized());
      const double rho = (1.0 + 0.3 * g) / scaled.norm();
      auto hit = w.cast(origin, -ww);
      REQUIRE(hit);
      INFO("elev " << elev << " az " << az);
      CHECK(hit->obstacle == 0);
      CHECK(hit->range_m == Approx(4.0 - rho).margin(1e-9));
      CHECK(hit->surface == Surface::stone);
      spread_lo = std::min(spread_lo, g);
      spread_hi = std::max(spread_hi, g);
      ++n;
    }
  }
  CHECK(n == 52);
  CHECK(spread_hi - spread_lo > 0.3);  // it is irregular
  CHECK(spread_lo >= -1.0);
  CHECK(spread_hi <= 1.0);
  // Deterministic from the scene seed, and each rock its own shape.
  const World again = world_with(R"(
obstacles:
  - {shape: rock, material: concrete, center_m: [5, 1], size_m: [1.0, 0.8, 0.5], yaw_rad: 0.4, irregularity: 0.3, surface: stone}
)");
  const Vector3d u = Vector3d(0.3, -0.5, 0.8).normalized();
  CHECK(again.rock_perturbation(0, u) == w.rock_perturbation(0, u));
  CHECK(w.rock_perturbation(1, u) != w.rock_perturbation(0, u));
  // Oblique rays that are not aimed at the centre hit points on the surface (|q| = 1 + a g),
  // with a normal facing the ray.
  for (double y = 0.7; y < 1.3; y += 0.05) {
    for (double z : {0.1, 0.3, 0.5}) {
      auto hit = w.cast({2.0, y, z + 0.4}, {1.0, 0.05, -0.15});
      if (!hit || hit->obstacle != 0) continue;
      const Vector3d p = hit->point - Vector3d(5.0, 1.0, 0.0);
      const Vector3d local(c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z());
      const Vector3d q = local.cwiseQuotient(axes);
      CHECK(q.norm() == Approx(1.0 + 0.3 * w.rock_perturbation(0, q.normalized())).margin(1e-9));
      CHECK(hit->normal.dot(Vector3d(1.0, 0.05, -0.15)) < 0.0);
    }
  }
  // Its top (the truth's surface height) is where a ray down meets it.
  const auto down = w.cast({5.0, 1.0, 3.0}, {0.0, 0.0, -1.0});
  REQUIRE(down);
  CHECK(w.surface_height_m(5.0, 1.0) == Approx(down->point.z()));
  const double g_top = w.rock_perturbation(0, {0.0, 0.0, 1.0});
  CHECK(down->point.z() == Approx(0.5 * (1.0 + 0.3 * g_top)).margin(1e-9));
}

TEST_CASE("the laser's return from a post follows its surface and says which obstacle it is",
          "[world][laser][obstacles][truth]") {
  const World w = world_with(R"(
obstacles:
  - {shape: post, material: concrete, center_m: [2, 0], radius_m: 0.3, height_m: 1.2}
  - {shape: post, material: concrete, center_m: [2, 3], radius_m: 0.3, height_m: 1.2, surface: none}
)");
  const ScanGeometry geometry;
  std::vector<SimReturn> steps(geometry.step_count());
  double wood = 0.0, plain = 0.0, wood_mean = 0.0, plain_mean = 0.0;
  int ground = 0;
  for (int k = 0; k < 40; ++k) {
    REQUIRE(w.scan(k * geometry.scan_period_ns, 0.15F, steps, geometry));  // nose down: ground from 2.5 m
    for (const SimReturn& r : steps) {
      if (r.kind == ReturnKind::ground) ++ground;
      if (r.kind != ReturnKind::hard) continue;
      const auto& model = r.object == 0 ? w.scene().laser.of(Surface::wood) : w.scene().laser.of(TerrainClass::concrete);
      const double mean = mean_intensity(w.scene().laser, model, r.true_range_m, r.incidence_rad);
      (r.object == 0 ? wood : plain) += r.intensity;
      (r.object == 0 ? wood_mean : plain_mean) += mean;
      CHECK(r.truth == TerrainClass::concrete);
    }
  }
  CHECK(ground > 0);
  REQUIRE(wood_mean > 0.0);
  REQUIRE(plain_mean > 0.0);
  CHECK(wood / wood_mean == Approx(1.0).epsilon(0.03));
  CHECK(plain / plain_mean == Approx(1.0).epsilon(0.03));
}
