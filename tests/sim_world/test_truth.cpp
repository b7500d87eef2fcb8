// Ground truth per map cell and the steps and gaps list, on small synthetic scenes.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "footing/sim/world/truth.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;

namespace {

World world_with(const std::string& extra) {
  return World(test::parse_or_die(test::flat_yaml(extra)));
}

}  // namespace

TEST_CASE("cells on either side of a kerb are free at their height; on the edge, a step", "[world][truth]") {
  for (double kerb : {0.08, 0.12, 0.15, 0.20}) {
    INFO("kerb " << kerb << " m");
    const World w = world_with("relief:\n  - {kind: raised, height_m: " + std::to_string(kerb) +
                               ", polygon: [[2, -5], [10, -5], [10, 5], [2, 5]]}\n");
    const GroundTruth t(w);
    const CellTruth road = t.cell(1.5, 0.0, 0.05);
    CHECK(road.height_m == Approx(0.0).margin(1e-12));
    CHECK(road.negotiability == Negotiability::free);
    CHECK(road.material == TerrainClass::concrete);
    const CellTruth pavement = t.cell(3.0, 0.0, 0.05);
    CHECK(pavement.height_m == Approx(kerb));
    CHECK(pavement.negotiability == Negotiability::free);
    // Centred on the edge: half the samples each side; the step is the kerb.
    const CellTruth edge = t.cell(2.0, 0.0, 0.05);
    CHECK(edge.height_m == Approx(0.5 * kerb));
    CHECK(edge.step_m == Approx(kerb));
    // Within the foot radius of the edge, a foot touches it.
    CHECK(t.cell(2.0 - 0.025 - 0.02, 0.0, 0.05).step_m == Approx(kerb));
    CHECK(t.cell(2.0 - 0.025 - 0.04, 0.0, 0.05).step_m == Approx(0.0).margin(1e-12));
    const Negotiability expect =
        kerb <= t.ability().max_step_m ? Negotiability::rough : Negotiability::obstacle;
    CHECK(edge.negotiability == expect);
    // The list: four edges, each a step up into the polygon; the near one 2 m from the start.
    REQUIRE(t.features().size() == 4);
    int near_edges = 0;
    for (const TerrainFeature& f : t.features()) {
      CHECK(f.kind == FeatureKind::step);
      CHECK(f.height_m == Approx(kerb));
      if (t.distance_m(f, {0.0, 0.0}) == Approx(2.0)) ++near_edges;
    }
    CHECK(near_edges == 1);
  }
}

TEST_CASE("a kerb down onto a lowered road and back up is listed once per edge", "[world][truth]") {
  // The road shares its far edge with a raised pavement drawn after it: that edge is listed
  // once, by the later polygon, with the rise crossing into it.
  const World w = world_with(R"(
relief:
  - {kind: lowered, depth_m: 0.12, polygon: [[2, -5], [6, -5], [6, 5], [2, 5]]}
  - {kind: raised, height_m: 0.03, polygon: [[6, -5], [9, -5], [9, 5], [6, 5]]}
)");
  const GroundTruth t(w);
  int at6 = 0;
  for (const TerrainFeature& f : t.features()) {
    if (f.a_m.x == 6.0 && f.b_m.x == 6.0) {
      ++at6;
      CHECK(f.relief == 1);
      CHECK(f.height_m == Approx(0.15));
    }
  }
  CHECK(at6 == 1);
  CHECK(t.cell(4.0, 0.0, 0.05).height_m == Approx(-0.12));
  CHECK(t.cell(4.0, 0.0, 0.05).negotiability == Negotiability::free);
}

TEST_CASE("a wide deep hole is a gap, a narrow or shallow one is not", "[world][truth]") {
  const World w = world_with(R"(
relief:
  - {kind: hole, depth_m: 0.3, polygon: [[3, -0.25], [3.5, -0.25], [3.5, 0.25], [3, 0.25]]}
  - {kind: ditch, depth_m: 0.3, polygon: [[5, -2], [5.2, -2], [5.2, 2], [5, 2]]}
  - {kind: ditch, depth_m: 0.08, polygon: [[7, -2], [7.8, -2], [7.8, 2], [7, 2]]}
)");
  const GroundTruth t(w);
  CHECK(t.cell(3.25, 0.0, 0.05).negotiability == Negotiability::gap);
  CHECK(t.cell(3.25, 0.0, 0.05).height_m == Approx(-0.3));
  // Just outside the hole, within the foot radius: a foot there slips in.
  CHECK(t.cell(2.95, 0.0, 0.05).negotiability == Negotiability::gap);
  CHECK(t.cell(2.9, 0.0, 0.05).negotiability == Negotiability::free);
  // The narrow ditch is stepped across: rough inside, its edges steps too high to climb.
  CHECK(t.cell(5.1, 0.0, 0.05).negotiability == Negotiability::rough);
  CHECK(t.cell(5.0, 0.0, 0.05).negotiability == Negotiability::obstacle);
  // The shallow one is a lowered floor: free inside, rough at its 8 cm edges.
  CHECK(t.cell(7.4, 0.0, 0.05).negotiability == Negotiability::free);
  CHECK(t.cell(7.0, 0.0, 0.05).negotiability == Negotiability::rough);
  int gaps = 0;
  for (const TerrainFeature& f : t.features()) {
    if (f.kind != FeatureKind::gap) continue;
    ++gaps;
    CHECK(f.relief == 0);
    CHECK(f.height_m == Approx(0.3));
    CHECK(f.width_m == Approx(0.5));
    CHECK(t.distance_m(f, {0.0, 0.0}) == Approx(3.0));
    CHECK(t.distance_m(f, {3.2, 0.1}) == 0.0);
  }
  CHECK(gaps == 1);
}

TEST_CASE("slopes: a gentle ramp is free, a steep one rough", "[world][truth]") {
  const World w = world_with(R"(
relief:
  - {kind: ramp, from_m: [0, 0], to_m: [3, 0], from_height_m: 0.0, to_height_m: 0.15,
     polygon: [[0, -1], [3, -1], [3, 1], [0, 1]]}
  - {kind: ramp, from_m: [5, 0], to_m: [5.5, 0], from_height_m: 0.0, to_height_m: 0.15,
     polygon: [[5, -1], [5.5, -1], [5.5, 1], [5, 1]]}
)");
  const GroundTruth t(w);
  const CellTruth gentle = t.cell(1.5, 0.0, 0.05);
  CHECK(gentle.slope_rad == Approx(std::atan(0.05)));
  CHECK(gentle.height_m == Approx(0.075));
  CHECK(gentle.negotiability == Negotiability::free);
  const CellTruth steep = t.cell(5.25, 0.0, 0.05);
  CHECK(steep.slope_rad == Approx(std::atan(0.3)));
  CHECK(steep.negotiability == Negotiability::rough);
}

TEST_CASE("obstacles: a box too high and a low rock, with their materials", "[world][truth]") {
  const World w = world_with(R"(
obstacles:
  - {shape: box, material: metal, center_m: [2, 0], size_m: [0.5, 0.5, 0.3]}
  - {shape: rock, material: sand, center_m: [4, 0], size_m: [0.5, 0.5, 0.1]}
)");
  const GroundTruth t(w);
  const CellTruth top = t.cell(2.0, 0.0, 0.05);
  CHECK(top.height_m == Approx(0.3));
  CHECK(top.step_m == Approx(0.3));  // flat on top, but 0.3 m above the ground
  CHECK(top.material == TerrainClass::metal);
  CHECK(top.obstacle == 0);
  CHECK(top.negotiability == Negotiability::obstacle);
  const CellTruth rock = t.cell(4.0, 0.0, 0.05);
  CHECK(rock.material == TerrainClass::sand);
  CHECK(rock.obstacle == 1);
  CHECK(rock.negotiability == Negotiability::rough);
  CHECK(t.cell(3.0, 0.0, 0.05).negotiability == Negotiability::free);
  CHECK(t.features().empty());  // obstacles are not steps or gaps
}

TEST_CASE("the truth grid is row-major, x fastest, and checks its size", "[world][truth]") {
  const World w = world_with(R"(
relief:
  - {kind: raised, height_m: 0.1, polygon: [[1, -5], [10, -5], [10, 5], [1, 5]]}
)");
  const GroundTruth t(w);
  std::vector<CellTruth> cells(4 * 3);
  REQUIRE(t.grid({0.8, -0.1}, 0.1, 4, 3, cells));
  for (std::size_t j = 0; j < 3; ++j) {
    for (std::size_t i = 0; i < 4; ++i) {
      const CellTruth c =
          t.cell(0.85 + 0.1 * static_cast<double>(i), -0.05 + 0.1 * static_cast<double>(j), 0.1);
      CHECK(cells[j * 4 + i].height_m == c.height_m);
      CHECK(cells[j * 4 + i].negotiability == c.negotiability);
    }
  }
  CHECK(cells[0].height_m == 0.0);
  CHECK(cells[3].height_m == Approx(0.1));
  CHECK_FALSE(t.grid({0, 0}, 0.1, 4, 4, cells));
  CHECK(to_string(Negotiability::gap) == "gap");
}
