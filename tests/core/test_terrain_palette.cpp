// The one terrain palette: one colour per class, all distinct, the paper's hues, and the
// two pictures drawn from it (the label view, the overlay). footingd's overlay
// (tests/daemon), the bench report (tests/hil) and footing-render --labels use these.
#include <catch2/catch.hpp>

#include <vector>

#include "footing/core/terrain_palette.hpp"

using namespace footing;

TEST_CASE("the terrain palette has one colour per class, all distinct", "[core][palette]") {
  STATIC_REQUIRE(kTerrainPalette.size() == kTerrainClassCount);
  for (std::size_t i = 0; i < kTerrainClassCount; ++i) {
    const auto c = static_cast<TerrainClass>(i);
    CHECK(terrain_colour(c) == kTerrainPalette[i]);
    for (std::size_t j = i + 1; j < kTerrainClassCount; ++j) {
      INFO(to_string(c) << " and " << to_string(static_cast<TerrainClass>(j)));
      CHECK_FALSE(kTerrainPalette[i] == kTerrainPalette[j]);
    }
  }
  CHECK(terrain_colour(static_cast<TerrainClass>(200)) == terrain_colour(TerrainClass::unknown));
}

TEST_CASE("the palette's hues are the paper's: blue concrete, green grass, yellow sand, red metal",
          "[core][palette]") {
  const Rgb8 concrete = terrain_colour(TerrainClass::concrete);
  CHECK((concrete.b > 200 && concrete.r < 100 && concrete.g < 150));  // blue, not white
  const Rgb8 grass = terrain_colour(TerrainClass::grass);
  CHECK((grass.g > 150 && grass.r < 100 && grass.b < 100));
  const Rgb8 sand = terrain_colour(TerrainClass::sand);
  CHECK((sand.r > 200 && sand.g > 150 && sand.b < 100));
  const Rgb8 metal = terrain_colour(TerrainClass::metal);
  CHECK((metal.r > 200 && metal.g < 100 && metal.b < 100));  // red, not blue
  CHECK(terrain_colour(TerrainClass::unknown) == Rgb8{0, 0, 0});
}

TEST_CASE("the label view paints each pixel its class's colour", "[core][palette]") {
  ImageRgb8 img;
  img.resize(5, 2);
  std::vector<TerrainClass> labels;
  for (int i = 0; i < 10; ++i) labels.push_back(static_cast<TerrainClass>(i % 5));
  REQUIRE(paint_terrain_labels(labels, img));
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 5; ++x) {
      const Rgb8 want = kTerrainPalette[static_cast<std::size_t>(x)];
      const std::uint8_t* p = img.pixel(x, y);
      CHECK((p[0] == want.r && p[1] == want.g && p[2] == want.b));
    }
  }
  labels.pop_back();  // one label short: nothing drawn
  ImageRgb8 untouched;
  untouched.resize(5, 2);
  CHECK_FALSE(paint_terrain_labels(labels, untouched));
  CHECK(untouched.data == std::vector<std::uint8_t>(30, 0));
}

TEST_CASE("the overlay half-tints labelled pixels and darkens unknown ones", "[core][palette]") {
  ImageRgb8 img;
  img.resize(2, 1);
  for (auto& b : img.data) b = 90;
  const std::vector<TerrainClass> labels = {TerrainClass::concrete, TerrainClass::unknown};
  REQUIRE(tint_terrain_labels(labels, img));
  const Rgb8 concrete = terrain_colour(TerrainClass::concrete);
  CHECK(img.pixel(0, 0)[0] == (90 + concrete.r) / 2);
  CHECK(img.pixel(0, 0)[1] == (90 + concrete.g) / 2);
  CHECK(img.pixel(0, 0)[2] == (90 + concrete.b) / 2);
  CHECK(img.pixel(1, 0)[0] == 30);
  CHECK(img.pixel(1, 0)[2] == 30);
  CHECK_FALSE(tint_terrain_labels(std::vector<TerrainClass>(3), img));
}
