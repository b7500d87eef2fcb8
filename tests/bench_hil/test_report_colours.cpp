// The bench report draws its class colours from the one terrain palette.
#include <catch2/catch.hpp>

#include "footing/bench/hil/report.hpp"
#include "footing/core/terrain_palette.hpp"

using namespace footing;

TEST_CASE("the bench report's class colours are the terrain palette's", "[hil][palette]") {
  for (const TerrainClass c : kMaterials) {
    const Rgb8 want = terrain_colour(c);
    const auto got = bench::hil::class_colour(c, {1, 2, 3});
    INFO(to_string(c));
    CHECK((got[0] == want.r && got[1] == want.g && got[2] == want.b));
  }
  // Unknown: each picture's own choice, so that "no label" shows on it.
  const auto unknown = bench::hil::class_colour(TerrainClass::unknown, {60, 60, 60});
  CHECK((unknown[0] == 60 && unknown[1] == 60 && unknown[2] == 60));
}
