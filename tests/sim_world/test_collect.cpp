#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "footing/sim/world/collect.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;

TEST_CASE("collection gives readings per material across the range", "[world][collect]") {
  CollectOptions o;
  o.per_material = 5000;
  o.seed = 3;
  std::vector<Reading> readings;
  CollectStats stats;
  REQUIRE(collect_readings(default_laser_model(), o, [&](const Reading& r) { readings.push_back(r); }, &stats));
  REQUIRE(readings.size() == 4 * 5000U);
  std::array<std::array<int, 5>, footing::kTerrainClassCount> per_metre{};
  for (const auto& r : readings) {
    REQUIRE(r.material != TerrainClass::unknown);
    REQUIRE(r.range_m >= 0.25F);
    REQUIRE(r.range_m <= 5.1F);
    REQUIRE(r.incidence_rad >= 0.0F);
    REQUIRE(r.incidence_rad < 1.5708F);
    ++per_metre[static_cast<std::size_t>(r.material)][std::min<std::size_t>(4, static_cast<std::size_t>(r.range_m))];
  }
  for (auto m : footing::kMaterials) {
    CHECK(stats.readings[static_cast<std::size_t>(m)] == 5000U);
    for (int n : per_metre[static_cast<std::size_t>(m)]) CHECK(n > 700);  // about uniform over range
  }
  // Deterministic for a seed.
  std::vector<Reading> again;
  REQUIRE(collect_readings(default_laser_model(), o, [&](const Reading& r) { again.push_back(r); }));
  REQUIRE(again.size() == readings.size());
  CHECK(again.back().intensity == readings.back().intensity);
  CHECK(again[1234].range_m == readings[1234].range_m);
  // Bad options are refused.
  o.max_range_m = 0.1;
  CHECK_FALSE(collect_readings(default_laser_model(), o, [](const Reading&) {}));
}

TEST_CASE("uniform geometry spreads incidence at every range", "[world][collect]") {
  CollectOptions o;
  o.per_material = 4000;
  o.geometry = CollectGeometry::uniform;
  int near_normal_far = 0;  // incidence < 30 degrees beyond 3 m: impossible from 0.5 m up
  REQUIRE(collect_readings(default_laser_model(), o, [&](const Reading& r) {
    if (r.range_m > 3.0F && r.incidence_rad < 0.52F) ++near_normal_far;
  }));
  CHECK(near_normal_far > 200);
}

TEST_CASE("readings format as footing-train CSV", "[world][collect]") {
  char buf[64];
  const auto n = format_reading_csv({1.234F, 2345.0F, TerrainClass::metal, 0.5F}, buf);
  CHECK(std::string(buf, n) == "1.234,2345,metal,0.5000");
  CHECK(kReadingsCsvHeader == "range_m,intensity,material,incidence_rad");
}
