// The bench report's data files, what report_figures.py draws from (docs/bench.md,
// "The report"), and render_figures()' outcomes on a machine without Python,
// without matplotlib or with a failing script.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "footing/bench/hil/report.hpp"
#include "footing/core/terrain_legend.hpp"
#include "footing/platform/image_io.hpp"

using namespace footing;
using namespace footing::bench::hil;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

ScenarioResult small_result() {
  ScenarioResult r;
  r.scenario = "tiny";
  r.overlay_image.resize(8, 6);
  r.overlay_points = {{1.0F, 2.0F, TerrainClass::grass, TerrainClass::grass},
                      {5.5F, 4.25F, TerrainClass::unknown, TerrainClass::metal}};
  r.birdseye.width = 3;
  r.birdseye.height = 2;
  r.birdseye.cell_m = 0.5;
  r.birdseye.forward_min_m = -0.5;
  r.birdseye.left_max_m = 0.5;
  r.birdseye.map = {TerrainClass::unknown,  TerrainClass::grass, TerrainClass::sand,
                    TerrainClass::concrete, TerrainClass::metal, TerrainClass::unknown};
  r.birdseye.truth = {TerrainClass::grass,    TerrainClass::grass, TerrainClass::sand,
                      TerrainClass::concrete, TerrainClass::metal, TerrainClass::metal};
  r.model.bin_m = 0.1;
  r.model.bin_count = 2;
  intensity::MaterialModel m;
  m.name = "asphalt";
  m.terrain = TerrainClass::concrete;
  m.bins.resize(2);
  m.bins[1].valid = true;
  m.bins[1].n_fit = 600;
  m.bins[1].mean = 1500.0;
  m.bins[1].stddev = 250.0;
  r.model.materials.push_back(m);
  return r;
}

}  // namespace

TEST_CASE("the report writes what the figures are drawn from", "[hil][report][figures]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-report-data-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  BenchOptions o;
  o.segmenters = {};
  o.classifiers = {};
  REQUIRE(write_report(dir.string(), {small_result()}, o).has_value());

  CHECK(slurp(dir / "birdseye.csv") ==
        "scenario,map_file,truth_file,width_px,height_px,cell_m,forward_min_m,left_max_m\n"
        "tiny,birdseye_tiny_map.pgm,birdseye_tiny_truth.pgm,3,2,0.5000,-0.5000,0.5000\n");
  const auto map = platform::read_pgm((dir / "birdseye_tiny_map.pgm").string());
  const auto truth = platform::read_pgm((dir / "birdseye_tiny_truth.pgm").string());
  REQUIRE(map.has_value());
  REQUIRE(truth.has_value());
  CHECK((map->width == 3 && map->height == 2));
  CHECK(map->data == std::vector<std::uint16_t>{0, 1, 2, 3, 4, 0});  // TerrainClass values, row-major
  CHECK(truth->data == std::vector<std::uint16_t>{1, 1, 2, 3, 4, 4});

  CHECK(slurp(dir / "overlay_tiny.csv") ==
        "u_px,v_px,label,truth\n1.00,2.00,grass,grass\n5.50,4.25,unknown,metal\n");
  const auto camera = platform::read_image((dir / "camera_tiny.png").string());
  REQUIRE(camera.has_value());
  CHECK((camera->width == 8 && camera->height == 6));
  CHECK(camera->data == small_result().overlay_image.data);  // the camera image, no points on it

  const std::string curves = slurp(dir / "curves_tiny.csv");
  CHECK(curves.starts_with("material,bin_lo_m,bin_hi_m,n,mean,family,p1,p2,ks,sd,terrain\n"));
  CHECK(curves.find("\nasphalt,0.1000,0.2000,600,1500,normal,") != std::string::npos);
  CHECK(curves.ends_with(",250,concrete\n"));

  // The quick looks are there before (or without) the figures.
  for (const char* f : {"chart.png", "overlay_tiny.png", "birdseye_tiny.png", "metrics.csv", "table.md"}) {
    INFO(f);
    CHECK(fs::exists(dir / f));
  }
  // The bird's-eye quick look: map and truth side by side, 4 px apart, under a title line
  // and over the palette's legend (terrain_legend.hpp).
  const auto quick = platform::read_image((dir / "birdseye_tiny.png").string());
  REQUIRE(quick.has_value());
  CHECK(quick->width == 2 * 3 + 4);
  CHECK(quick->height > legend_title_height(10) + 2);
  const int top = legend_title_height(10);
  const std::uint8_t* unknown = quick->pixel(0, top);  // map cell (0, 0): unknown, grey
  CHECK((unknown[0] == 60 && unknown[1] == 60 && unknown[2] == 60));
  const std::uint8_t* grass = quick->pixel(3 + 4 + 1, top);  // truth cell (1, 0)
  CHECK((grass[0] == 30 && grass[1] == 200 && grass[2] == 40));
  fs::remove_all(dir);
}

TEST_CASE("render_figures says what it skipped and fails only when the script fails",
          "[hil][report][figures]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-report-fig-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto script = [&](const char* name, const char* body) {
    std::ofstream(dir / name) << body;
    return (dir / name).string();
  };

  const FiguresResult no_python = render_figures(dir.string(), (dir / "no-such-python").string(), "x.py");
  CHECK(no_python.outcome == FiguresOutcome::no_python);
  CHECK_THAT(no_python.message, Catch::Contains("figures skipped") && Catch::Contains("no-such-python"));

  const FiguresResult no_script = render_figures(dir.string(), "/bin/sh", (dir / "missing.py").string());
  CHECK(no_script.outcome == FiguresOutcome::no_script);
  CHECK_THAT(no_script.message, Catch::Contains("missing.py"));

  // The script's exit status 3: matplotlib is not installed.
  const FiguresResult no_mpl = render_figures(dir.string(), "/bin/sh", script("three.sh", "exit 3\n"));
  CHECK(no_mpl.outcome == FiguresOutcome::no_matplotlib);
  CHECK_THAT(no_mpl.message, Catch::Contains("python3-matplotlib") && Catch::Contains("draw them later"));

  const FiguresResult failed = render_figures(dir.string(), "/bin/sh", script("one.sh", "exit 1\n"));
  CHECK(failed.outcome == FiguresOutcome::failed);
  CHECK_THAT(failed.message, Catch::Contains("exit status 1"));

  // The directory reaches the script as one argument, spaces and all.
  const fs::path spaced = dir / "a report dir";
  fs::create_directories(spaced);
  const FiguresResult ok =
      render_figures(spaced.string(), "/bin/sh", script("touch.sh", "touch \"$1/drawn\"\n"));
  CHECK(ok.outcome == FiguresOutcome::rendered);
  CHECK(fs::exists(spaced / "drawn"));
  fs::remove_all(dir);
}
