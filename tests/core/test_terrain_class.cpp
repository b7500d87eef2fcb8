#include <catch2/catch.hpp>

#include "footing/core/error.hpp"
#include "footing/core/terrain_class.hpp"

using footing::TerrainClass;

TEST_CASE("terrain class names round-trip and keep their wire values") {
  for (std::uint8_t i = 0; i < footing::kTerrainClassCount; ++i) {
    const auto c = static_cast<TerrainClass>(i);
    REQUIRE(footing::terrain_class_from_string(footing::to_string(c)) == c);
  }
  CHECK(static_cast<int>(TerrainClass::metal) == 4);
  CHECK_FALSE(footing::terrain_class_from_string("gravel").has_value());
}

TEST_CASE("errors are values") {
  footing::Result<int> r = footing::fail(footing::Error::timeout);
  REQUIRE_FALSE(r.has_value());
  CHECK(footing::to_string(r.error()) == "timeout");
}
