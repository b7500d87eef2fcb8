// footing-collect: labelled laser readings per material, in footing-train's CSV format.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "footing/sim/world/collect.hpp"
#include "footing/tool/run_tool.hpp"

namespace fw = footing::sim::world;

namespace {

struct Options {
  std::string scenario;
  std::string out;
  fw::CollectOptions collect;
  std::optional<std::uint64_t> seed;
  std::string geometry = "ground";
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario, "built-in scenario (sidewalk1 ... outdoor3) or a scene YAML file")
      ->type_name("NAME|FILE")
      ->required();
  app.add_option("--out", o.out, "output file ('-' for standard output)")
      ->type_name("READINGS.csv")
      ->required();
  footing::tool::add_defaulted_option(app, "--per-material", o.collect.per_material,
                                      "valid readings per material", "N");
  app.add_option("--seed", o.seed, "override the scene's seed")->type_name("S");
  footing::tool::add_defaulted_option(app, "--min-range", o.collect.min_range_m, "shortest range in metres",
                                      "M");
  footing::tool::add_defaulted_option(app, "--max-range", o.collect.max_range_m, "longest range in metres",
                                      "M");
  footing::tool::add_defaulted_option(app, "--geometry", o.geometry,
                                      "ground: sensor 0.2 m .. (tilt axis height + 0.12 m) above the ground, "
                                      "so incidence follows range as on "
                                      "the robot; uniform: incidence uniform in 0..85 degrees at every range",
                                      "ground|uniform")
      ->check(footing::tool::one_of({"ground", "uniform"}));
}

int collect(const Options& o) {
  fw::CollectOptions opt = o.collect;
  const std::string& geometry = o.geometry;
  opt.geometry = geometry == "uniform" ? fw::CollectGeometry::uniform : fw::CollectGeometry::ground;
  auto scene = fw::load_scenario(o.scenario);
  if (!scene) {
    std::fprintf(stderr, "footing-collect: %s\n", scene.error().message.c_str());
    return 1;
  }
  opt.seed = o.seed ? *o.seed : scene->seed;
  opt.max_height_m = scene->sensor.tilt_axis_m.z + 0.12;
  opt.min_height_m = std::min(0.2, opt.min_range_m);
  const std::string& out_path = o.out;
  std::FILE* out = out_path == "-" ? stdout : std::fopen(out_path.c_str(), "wb");
  if (out == nullptr) {
    std::fprintf(stderr, "footing-collect: %s: cannot open for writing\n", out_path.c_str());
    return 1;
  }
  std::fprintf(out, "%.*s\n", static_cast<int>(fw::kReadingsCsvHeader.size()), fw::kReadingsCsvHeader.data());
  char line[80];
  const auto start = std::chrono::steady_clock::now();
  fw::CollectStats stats;
  const auto status = fw::collect_readings(
      scene->laser, opt,
      [&](const fw::Reading& r) {
        const std::size_t n = fw::format_reading_csv(r, line);
        line[n] = '\n';
        std::fwrite(line, 1, n + 1, out);
      },
      &stats);
  const bool write_failed = std::ferror(out) != 0;
  if (out != stdout && std::fclose(out) != 0) {
    std::fprintf(stderr, "footing-collect: %s: write failed\n", out_path.c_str());
    return 1;
  }
  if (!status) {
    std::fprintf(stderr,
                 "footing-collect: invalid range or height interval (min-range %.3f, max-range %.3f)\n",
                 opt.min_range_m, opt.max_range_m);
    return 2;
  }
  if (write_failed) {
    std::fprintf(stderr, "footing-collect: %s: write failed\n", out_path.c_str());
    return 1;
  }
  const auto s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (auto m : footing::kMaterials) {
    const auto i = static_cast<std::size_t>(m);
    std::fprintf(stderr, "%-8s %10llu readings, %8llu dropped as error codes\n",
                 std::string(to_string(m)).c_str(), static_cast<unsigned long long>(stats.readings[i]),
                 static_cast<unsigned long long>(stats.dropped[i]));
  }
  std::fprintf(stderr, "footing-collect: %s in %.2f s\n", out_path.c_str(), s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-collect",
      "Simulates the paper's data collection: for each of grass, sand, concrete and metal, a UTM-30LX over a "
      "large patch of that material reports readings across ranges and incidence angles. The scenario "
      "supplies "
      "the laser model, the sensor height and the seed. Output: CSV with header "
      "range_m,intensity,material,incidence_rad (docs/file-formats.md).",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return collect(o); });
}
