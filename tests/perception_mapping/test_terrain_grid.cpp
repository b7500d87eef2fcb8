#include <catch2/catch.hpp>

#include "footing/mapping/terrain_grid.hpp"

using namespace footing;
using namespace footing::mapping;

namespace {
// Concrete up to x = 1.2 m, grass beyond, everywhere in y.
void paint(TerrainGrid& g, Nanoseconds t) {
  for (float x = -1.0F; x < 4.0F; x += 0.02F)
    for (float y = -1.0F; y < 1.0F; y += 0.02F)
      g.write(x, y, x < 1.2F ? TerrainClass::concrete : TerrainClass::grass, 0.9F, t);
}
}  // namespace

TEST_CASE("zones and the next change are read around the robot's pose") {
  TerrainGrid grid;
  paint(grid, 0);
  ZoneLayout layout;  // hips at 0.15 m, bands 0-0.3-0.6-1.0 m ahead of them
  const Eigen::Isometry3f at_origin = Eigen::Isometry3f::Identity();
  auto z = grid.zones(at_origin, layout, 1'000);
  CHECK(z.zone[0][0].terrain == TerrainClass::concrete);
  CHECK(z.zone[1][1].terrain == TerrainClass::concrete);
  CHECK(z.zone[2][0].terrain == TerrainClass::concrete);  // 0.75..1.15 m
  CHECK(z.zone[0][0].confidence == Approx(0.9F).margin(0.01));
  auto ch = grid.next_change(at_origin, layout, 1'000);
  REQUIRE(ch.found);
  CHECK(ch.current == TerrainClass::concrete);
  CHECK(ch.next == TerrainClass::grass);
  CHECK(ch.distance_m == Approx(1.2F - 0.15F).margin(0.06F));

  // Walk 1 m forward: the far band is now on grass and the change is 0.05 m ahead.
  Eigen::Isometry3f moved = Eigen::Isometry3f::Identity();
  moved.translation() = Eigen::Vector3f(1.0F, 0.0F, 0.0F);
  z = grid.zones(moved, layout, 1'000);
  CHECK(z.zone[0][0].terrain == TerrainClass::grass);  // 1.15..1.45 m: mostly grass
  CHECK(z.zone[2][1].terrain == TerrainClass::grass);
}

TEST_CASE("old labels fade out and the toroidal window does not alias") {
  TerrainGridConfig cfg;
  cfg.cells = 64;  // 3.2 m window
  cfg.max_age_ns = 5 * kNsPerS;
  TerrainGrid grid(cfg);
  grid.write(0.5F, 0.5F, TerrainClass::metal, 1.0F, 0);
  CHECK(grid.read(0.5F, 0.5F, 1) == TerrainClass::metal);
  CHECK(grid.read(0.5F + 3.2F, 0.5F, 1) == TerrainClass::unknown);  // same slot, other cell
  CHECK(grid.read(0.5F, 0.5F, 6 * kNsPerS) == TerrainClass::unknown);  // too old
  grid.write(0.5F, 0.5F, TerrainClass::unknown, 1.0F, 2);  // unknown never overwrites
  CHECK(grid.read(0.5F, 0.5F, 3) == TerrainClass::metal);
  auto z = grid.zones(Eigen::Isometry3f::Identity(), ZoneLayout{}, 10 * kNsPerS);
  CHECK(z.zone[0][0].terrain == TerrainClass::unknown);
  CHECK(z.zone[0][0].cells == 0);
}
