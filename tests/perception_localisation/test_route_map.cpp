// The route map (route_map.hpp) and the filter's observation from the terrain map
// (terrain_observation.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/localisation/route_map.hpp"
#include "footing/localisation/terrain_observation.hpp"
#include "footing/mapping/terrain_map.hpp"

using namespace footing;
using namespace footing::localisation;

namespace {

constexpr float kPi = 3.14159265F;

mapping::TerrainMapConfig small_config() {
  mapping::TerrainMapConfig cfg;
  cfg.cell_m = 0.1F;
  cfg.cells = 32;
  return cfg;
}

// Four readings of one spot at height z (enough to observe the cell), the robot at `robot`.
void hit(mapping::TerrainMap& tm, float x, float y, float z, const Eigen::Vector3f& robot) {
  PointCloud cloud;
  cloud.reserve(4);
  for (int k = 0; k < 4; ++k) {
    Point p{};
    p.x_m = x - robot.x();
    p.y_m = y - robot.y();
    p.z_m = z;
    p.range_m = 0.6F;
    p.stamp_ns = 1000;
    REQUIRE(cloud.push_back(p));
  }
  mapping::ScanInput in;
  in.cloud = &cloud;
  in.odom_from_robot = Eigen::Translation3f(robot.x(), robot.y(), 0.0F) * Eigen::Isometry3f::Identity();
  in.sensor_origin_robot_m = Eigen::Vector3f(0.0F, 0.0F, 0.4F);
  tm.add_scan(in);
}

Eigen::Isometry3f pose(float x, float y, float z, float yaw) {
  return Eigen::Translation3f(x, y, z) * Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ());
}

}  // namespace

TEST_CASE("make_route_map puts its origin on the terrain map's cell grid and refuses what it cannot hold") {
  const auto m = make_route_map({-1.03, 0.05, 1.99, 1.0, 0.04F});
  REQUIRE(m);
  CHECK(m->origin_x_m == Approx(-1.04));  // floor(-1.03 / 0.04) = -26 cells
  CHECK(m->origin_y_m == Approx(0.04));
  CHECK(m->width == 76);   // cells -26 .. 49
  CHECK(m->height == 25);  // cells 1 .. 25
  REQUIRE(check_saved_map(*m));
  for (const std::uint8_t f : m->flags) REQUIRE(f == 0);

  CHECK(make_route_map({0, 0, 1, 1, 0.0F}).error().message.find("cell_m") != std::string::npos);
  CHECK(make_route_map({1, 0, 1, 1, 0.04F}).error().message.find("x_max_m") != std::string::npos);
  CHECK(make_route_map({0, 2, 1, 1, 0.04F}).error().message.find("y_max_m") != std::string::npos);
  CHECK(make_route_map({0, 0, NAN, 1, 0.04F}).error().code == Error::invalid_argument);
  const auto huge = make_route_map({0, 0, 200, 200, 0.04F});  // 5001 x 5001 cells
  REQUIRE_FALSE(huge);
  CHECK(huge.error().code == Error::capacity_exceeded);
}

TEST_CASE("paste_terrain_window keeps what earlier windows saw and counts cells outside the route") {
  mapping::TerrainMap tm(small_config());  // a 3.2 m window
  tm.move_to(Eigen::Vector3f(0.0F, 0.0F, 0.0F));
  hit(tm, 0.55F, 0.25F, 0.12F, Eigen::Vector3f::Zero());
  auto route = make_route_map({-2.0, -2.0, 11.99, 1.99, 0.1F});
  REQUIRE(route);
  const PasteCounts first = paste_terrain_window(tm, 1000, *route);
  CHECK(first.observed == 1);
  CHECK(first.outside == 0);

  // The window walks 10 m on: the first spot leaves it, a second one is seen.
  const Eigen::Vector3f far(10.0F, 0.0F, 0.0F);
  for (float x = 1.0F; x <= 10.0F; x += 1.0F) tm.move_to(Eigen::Vector3f(x, 0.0F, 0.0F));
  hit(tm, 10.35F, 0.15F, -0.05F, far);
  const PasteCounts second = paste_terrain_window(tm, 1000, *route);
  CHECK(second.observed == 1);

  const auto a = route->cell_at(0.55, 0.25), b = route->cell_at(10.35, 0.15);
  REQUIRE(a);
  REQUIRE(b);
  CHECK((route->flags[*a] & kCellObserved) != 0);
  CHECK(route->elevation_m[*a] == Approx(0.12F).margin(1e-4));
  CHECK((route->flags[*b] & kCellObserved) != 0);
  CHECK(route->elevation_m[*b] == Approx(-0.05F).margin(1e-4));
  std::size_t observed = 0;
  for (const std::uint8_t f : route->flags) observed += (f & kCellObserved) != 0 ? 1U : 0U;
  CHECK(observed == 2);

  // A route that ends before the second spot, and one of other cells: counted, not copied.
  auto short_route = make_route_map({-2.0, -2.0, 5.0, 2.0, 0.1F});
  REQUIRE(short_route);
  CHECK(paste_terrain_window(tm, 1000, *short_route).outside == 1);
  auto other_cells = make_route_map({-2.0, -2.0, 12.0, 2.0, 0.05F});
  REQUIRE(other_cells);
  const PasteCounts other = paste_terrain_window(tm, 1000, *other_cells);
  CHECK(other.observed == 0);
  CHECK(other.outside == 1);
}

TEST_CASE(
    "observe_terrain_map places the grid by the robot's position and yaw and gives heights above its feet") {
  mapping::TerrainMap tm(small_config());
  tm.move_to(Eigen::Vector3f(0.0F, 0.0F, 0.0F));
  hit(tm, 0.55F, 0.25F, 0.12F, Eigen::Vector3f::Zero());
  tm.add_class_evidence(-0.35F, 0.45F, {0.0F, 1.0F, 0.0F, 0.0F}, 1.0F, 1000);

  ObservationGrid one;  // a single grid point 0.25 m ahead
  one.x_min_m = one.x_max_m = 0.25F;
  one.y_min_m = one.y_max_m = 0.0F;
  one.max_variance_m2 = 1.0F;
  REQUIRE(one.points() == 1);
  std::vector<ObservedCell> out(4);

  // Facing +x from (0.3, 0.25), standing 0.02 m up: the spot is 0.10 m above the feet.
  ObservationCounts c = observe_terrain_map(tm, pose(0.3F, 0.25F, 0.02F, 0.0F), 1000, one, out);
  REQUIRE(c.cells == 1);
  CHECK(out[0].x_m == Approx(0.25F));
  CHECK(out[0].y_m == Approx(0.0F));
  CHECK(out[0].height_m == Approx(0.10F).margin(1e-4));
  CHECK(out[0].probability == std::array<float, 4>{});  // observed, never labelled

  // Facing +y from (0.55, 0.0): the same spot.
  c = observe_terrain_map(tm, pose(0.55F, 0.0F, 0.0F, kPi / 2.0F), 1000, one, out);
  REQUIRE(c.cells == 1);
  CHECK(out[0].height_m == Approx(0.12F).margin(1e-4));

  // Facing -x from the labelled cell's east: classes, no height.
  c = observe_terrain_map(tm, pose(-0.10F, 0.45F, 0.0F, kPi), 1000, one, out);
  REQUIRE(c.cells == 1);
  CHECK(std::isnan(out[0].height_m));
  CHECK(out[0].probability[1] == Approx(0.5F));  // (1 + 0.5) / (1 + 4 x 0.5)

  // Nothing there; no room for it.
  c = observe_terrain_map(tm, pose(1.0F, -1.0F, 0.0F, 0.0F), 1000, one, out);
  CHECK(c.cells == 0);
  CHECK(c.unobserved == 1);
  c = observe_terrain_map(tm, pose(0.3F, 0.25F, 0.0F, 0.0F), 1000, one, std::span<ObservedCell>());
  CHECK(c.cells == 0);
  CHECK(c.truncated == 1);

  // The default grid, without allocating.
  const ObservationGrid wide;
  CHECK(wide.points() == 31 * 33);
  std::vector<ObservedCell> big(wide.points());
  test::AllocationCounter counter;
  c = observe_terrain_map(tm, pose(0.0F, 0.0F, 0.0F, 0.0F), 1000, wide, big);
  CHECK(counter.allocations() == 0);
  CHECK(c.points == wide.points());
  CHECK(c.cells + c.unobserved == c.points);
}
