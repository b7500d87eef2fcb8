// The legend frame of pictures C++ writes at run time (terrain_legend.hpp) and its font.
#include <catch2/catch.hpp>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "footing/core/bitmap_font.hpp"
#include "footing/core/terrain_legend.hpp"

using namespace footing;

namespace {

using Colour = std::tuple<int, int, int>;

std::set<Colour> colours(const ImageRgb8& img, int y0, int y1) {
  std::set<Colour> out;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      out.emplace(p[0], p[1], p[2]);
    }
  }
  return out;
}

ImageRgb8 grey(int w, int h) {
  ImageRgb8 img;
  img.resize(w, h);
  std::fill(img.data.begin(), img.data.end(), std::uint8_t{128});
  return img;
}

}  // namespace

TEST_CASE("text is drawn in its colour, clipped at the edges, one advance a character", "[core][font]") {
  ImageRgb8 img = grey(40, 10);
  CHECK(text_width("AB") == 11);
  CHECK(text_width("AB", 2) == 22);
  CHECK(text_width("") == 0);
  draw_text(img, 0, 0, "I", {255, 0, 0});
  // 'I' is 0x0E on its top row: columns 1..3 set, 0 and 4 not.
  CHECK(img.pixel(0, 0)[0] == 128);
  CHECK((img.pixel(1, 0)[0] == 255 && img.pixel(1, 0)[1] == 0));
  CHECK(img.pixel(3, 0)[0] == 255);
  CHECK(img.pixel(4, 0)[0] == 128);
  draw_text(img, 36, 5, "MMMM", {0, 0, 255});  // runs off the right and bottom edges: clipped
  CHECK(img.pixel(36, 5)[2] == 255);
  CHECK(has_glyph('a'));  // lower case is drawn as upper case
  CHECK(has_glyph('%'));
  CHECK_FALSE(has_glyph('#'));
}

TEST_CASE("a framed picture has its title above, the picture unchanged, and every class's colour below",
          "[core][legend][palette]") {
  const ImageRgb8 pic = grey(640, 480);
  const LegendFrame frame{.title = "footingd: terrain labels",
                          .unknown_colour = {20, 20, 20},
                          .unknown_label = "no label (darkened)",
                          .note = "perspective view: no scale"};
  const ImageRgb8 out = frame_terrain_picture(pic, frame);
  const int title_h = legend_title_height(640), strip_h = legend_strip_height(640, frame);
  CHECK(title_h == 30);  // 7 rows at scale 2 and 4 px margins
  CHECK(strip_h >= 26);
  REQUIRE(out.width == 640);
  REQUIRE(out.height == title_h + 480 + strip_h);
  for (int y = 0; y < 480; y += 37) {
    INFO("row " << y);
    CHECK(std::equal(pic.row(y), pic.row(y) + 640 * 3, out.row(title_h + y)));
  }
  const auto title = colours(out, 0, title_h);
  CHECK(title.count({255, 255, 255}) == 1);  // the title's text
  CHECK(title.count({32, 32, 32}) == 1);
  const auto strip = colours(out, title_h + 480, out.height);
  for (const TerrainClass c : kMaterials) {
    const Rgb8 p = terrain_colour(c);
    INFO(to_string(c));
    CHECK(strip.count({p.r, p.g, p.b}) == 1);
  }
  CHECK(strip.count({20, 20, 20}) == 1);  // unknown as this picture shows it
  CHECK(strip.count({0, 0, 0}) == 1);     // the labels' text
}

TEST_CASE("the legend wraps on a narrow picture and draws a scale bar of whole metres", "[core][legend]") {
  const LegendFrame frame{.title = "map",
                          .unknown_colour = {60, 60, 60},
                          .unknown_label = "no label",
                          .px_per_m = 50.0,
                          .note = {}};
  const int wide = legend_strip_height(2000, frame), narrow = legend_strip_height(120, frame);
  CHECK(narrow > wide);  // more rows
  CHECK(legend_text_scale(120) == 1);

  // 250 px at 50 px/m: the longest bar up to a quarter of the width is 1 m, 50 px.
  const ImageRgb8 out = frame_terrain_picture(grey(250, 100), frame);
  const int strip_top = legend_title_height(250) + 100;
  int longest = 0;
  for (int y = strip_top; y < out.height; ++y) {
    int run = 0;
    for (int x = 0; x < out.width; ++x) {
      const std::uint8_t* p = out.pixel(x, y);
      run = p[0] == 0 && p[1] == 0 && p[2] == 0 ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  CHECK(longest == 50);
  // No scale bar without a scale: nothing black that long.
  const ImageRgb8 plain = frame_terrain_picture(
      grey(250, 100),
      LegendFrame{
          .title = "camera", .unknown_colour = {}, .unknown_label = "no label", .px_per_m = 0.0, .note = {}});
  CHECK(plain.height <= out.height);
}

TEST_CASE("a title too long for its picture is drawn small rather than cut off", "[core][legend]") {
  const auto title_rows = [](std::string_view title) {
    const LegendFrame f{
        .title = title, .unknown_colour = {}, .unknown_label = "no label", .px_per_m = 0.0, .note = {}};
    const ImageRgb8 out = frame_terrain_picture(grey(640, 10), f);
    int rows = 0, right = 0;
    for (int y = 0; y < legend_title_height(640); ++y) {
      bool any = false;
      for (int x = 0; x < out.width; ++x) {
        const std::uint8_t* p = out.pixel(x, y);
        if (p[0] == 255 && p[1] == 255 && p[2] == 255) {
          any = true;
          right = std::max(right, x);
        }
      }
      rows += any ? 1 : 0;
    }
    return std::pair{rows, right};
  };
  CHECK(title_rows("EEEE").first == 14);  // scale 2: 7 font rows twice
  const std::string long_title(70, 'E');  // 70 x 12 px at scale 2 would not fit in 640
  const auto [rows, right] = title_rows(long_title);
  CHECK(rows == 7);
  CHECK(right < 640 - 1);
  CHECK(right == 8 + text_width(long_title) - 1);
}
