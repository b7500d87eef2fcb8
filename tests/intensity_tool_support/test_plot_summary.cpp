// footing-train's Fig. 2 plot (plot.hpp: a title, labelled axes, the palette's colours for
// materials of a terrain class) and the summary CSV the matplotlib figure is drawn from.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include "footing/core/terrain_palette.hpp"
#include "plot.hpp"
#include "summary.hpp"

using namespace footing;
using namespace footing::intensity;

namespace {

IntensityModel two_materials() {
  IntensityModel m;
  m.range_lo_m = 0.5;
  m.bin_m = 0.5;
  m.bin_count = 4;
  for (const auto& [name, terrain, base] : {std::tuple{"grass", TerrainClass::grass, 4000.0},
                                            std::tuple{"asphalt", TerrainClass::concrete, 2000.0}}) {
    MaterialModel mat;
    mat.name = name;
    mat.terrain = terrain;
    mat.bins.resize(4);
    for (std::uint32_t b = 0; b < 4; ++b) {
      mat.bins[b].valid = b != 2;  // a gap: the curve breaks
      mat.bins[b].n_fit = 500;
      mat.bins[b].mean = base / (1.0 + b);
      mat.bins[b].stddev = 100.0;
    }
    m.materials.push_back(mat);
  }
  return m;
}

bool has_colour(const ImageRgb8& img, Rgb8 c) {
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      if (p[0] == c.r && p[1] == c.g && p[2] == c.b) return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("the Fig. 2 plot draws materials of a terrain class in the palette's colours, with a title",
          "[tools][plot][palette]") {
  const ImageRgb8 img = tools::plot_curves(two_materials());
  REQUIRE((img.width == 960 && img.height == 600));
  CHECK(has_colour(img, terrain_colour(TerrainClass::grass)));
  CHECK(has_colour(img, terrain_colour(TerrainClass::concrete)));  // asphalt is concrete
  CHECK_FALSE(has_colour(img, terrain_colour(TerrainClass::metal)));
  bool title = false;  // black text in the top rows, above the plot area
  for (int y = 8; y < 26 && !title; ++y) {
    for (int x = 0; x < img.width && !title; ++x) title = img.pixel(x, y)[0] == 0 && img.pixel(x, y)[1] == 0;
  }
  CHECK(title);
}

TEST_CASE("the summary CSV has one row per fitted bin with its sd and terrain class", "[tools][summary]") {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("footing-summary-" + std::to_string(::getpid()) + ".csv");
  REQUIRE(tools::write_model_summary(p.string(), two_materials()));
  std::ifstream f(p);
  std::string header, line;
  std::getline(f, header);
  CHECK(header == "material,bin_lo_m,bin_hi_m,n,mean,family,p1,p2,ks,sd,terrain");
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  CHECK(rows == 6);  // 3 fitted bins of each material
  std::ifstream g(p);
  std::stringstream all;
  all << g.rdbuf();
  CHECK_THAT(all.str(), Catch::Contains("\ngrass,0.5000,1.0000,500,4000,normal,") &&
                            Catch::Contains(",100,grass\n") && Catch::Contains(",100,concrete\n"));
  std::filesystem::remove(p);
  CHECK_FALSE(tools::write_model_summary("/nonexistent-dir/x.csv", two_materials()));
}
