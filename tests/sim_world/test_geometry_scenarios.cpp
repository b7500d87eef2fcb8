// Issue 14's walking scenarios: they load, walk, and hold the geometry they describe.
#include <catch2/catch.hpp>

#include <string>

#include "footing/sim/world/truth.hpp"

using namespace footing::sim::world;

TEST_CASE("the geometry scenarios load and walk over relief", "[world][scene][geometry]") {
  for (auto name : kGeometryScenarios) {
    INFO(name);
    auto s = load_scenario(std::string(name));
    if (!s) FAIL(s.error().message);
    CHECK(s->name == name);
    CHECK(s->robot.speed_mps > 0.0);
    CHECK_FALSE(s->relief.empty());
    CHECK(validate_scene(*s));
  }
}

TEST_CASE("kerb_road has its kerbs where its comments say", "[world][truth][geometry]") {
  auto s = load_scenario("kerb_road");
  REQUIRE(s);
  const World w(std::move(*s));
  const GroundTruth truth(w);
  // On the robot's line (y = 0): down 12 cm at x = 6, up 8 and down 8 at the island, up 15
  // at x = 13.
  int down12 = 0, up8 = 0, down8 = 0, up15 = 0;
  for (const TerrainFeature& f : truth.features()) {
    REQUIRE(f.kind == FeatureKind::step);
    if (truth.distance_m(f, {f.a_m.x, 0.0}) > 1e-9) continue;  // not crossing y = 0
    const double x = f.a_m.x;
    const double rise_along_x = f.height_m * (w.relief_at(x + 0.01, 0.0) == f.relief ? 1.0 : -1.0);
    if (x == 6.0 && rise_along_x == Approx(-0.12)) ++down12;
    if (x == 9.2 && rise_along_x == Approx(0.08)) ++up8;
    if (x == 10.4 && rise_along_x == Approx(-0.08)) ++down8;
    if (x == 13.0 && rise_along_x == Approx(0.15)) ++up15;
  }
  CHECK(down12 == 1);
  CHECK(up8 == 1);
  CHECK(down8 == 1);
  CHECK(up15 == 1);
}

TEST_CASE("park_ditch has a ditch and a hole as gaps, and the gully is not one", "[world][truth][geometry]") {
  auto s = load_scenario("park_ditch");
  REQUIRE(s);
  const World w(std::move(*s));
  const GroundTruth truth(w);
  int gaps = 0;
  for (const TerrainFeature& f : truth.features()) {
    if (f.kind != FeatureKind::gap) continue;
    ++gaps;
    CHECK(f.height_m > 0.2);
  }
  CHECK(gaps == 2);  // the ditch and the hole; the 0.2 m gully is stepped across
  CHECK(truth.cell(8.0, 3.0, 0.05).negotiability == Negotiability::gap);         // the ditch off the bridge
  CHECK(truth.cell(8.0, 0.0, 0.05).negotiability == Negotiability::free);        // on the bridge
  CHECK(truth.cell(12.2, 1.2, 0.05).negotiability == Negotiability::gap);        // the hole
  CHECK(truth.cell(19.1, -2.0, 0.05).negotiability == Negotiability::rough);     // the gully
  CHECK(truth.cell(10.5, -1.5, 0.05).negotiability == Negotiability::obstacle);  // the 30 cm rock
  CHECK(truth.cell(4.5, 1.4, 0.05).negotiability == Negotiability::rough);       // the 10 cm rock
  CHECK(truth.cell(2.0, 0.0, 0.05).negotiability == Negotiability::free);        // the path
}
