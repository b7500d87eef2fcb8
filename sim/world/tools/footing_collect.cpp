// footing-collect: labelled laser readings per material, in footing-train's CSV format.
#include <chrono>
#include <cstdio>
#include <string>

#include "args.hpp"
#include "footing/sim/world/collect.hpp"

namespace fw = footing::sim::world;

namespace {

constexpr const char* kUsage = R"(usage: footing-collect --scenario NAME|FILE --out READINGS.csv [options]

Simulates the paper's data collection: for each of grass, sand, concrete and metal, a
UTM-30LX over a large patch of that material reports readings across ranges and
incidence angles. The scenario supplies the laser model, the sensor height and the seed.
Output: CSV with header range_m,intensity,material,incidence_rad (docs/file-formats.md).

  --scenario NAME|FILE   built-in scenario (sidewalk1 ... outdoor3) or a scene YAML file
  --out READINGS.csv     output file ('-' for standard output)
  --per-material N       valid readings per material (default 1000000)
  --seed S               override the scene's seed
  --min-range M          shortest range in metres (default 0.3)
  --max-range M          longest range in metres (default 5.0)
  --geometry ground|uniform
                         ground (default): sensor 0.2 m .. (tilt axis height + 0.12 m)
                         above the ground, so incidence follows range as on the robot;
                         uniform: incidence uniform in 0..85 degrees at every range
  --help                 this text

Exit status 0 on success, 1 on a bad scene or file, 2 on bad usage.
)";

}  // namespace

int main(int argc, char** argv) {
  fw::tools::Args args(argc, argv,
                       {"--scenario", "--out", "--per-material", "--seed", "--min-range", "--max-range", "--geometry"},
                       {});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  fw::CollectOptions opt;
  opt.per_material = args.number<std::uint64_t>("--per-material", opt.per_material);
  opt.min_range_m = args.number<double>("--min-range", opt.min_range_m);
  opt.max_range_m = args.number<double>("--max-range", opt.max_range_m);
  const auto seed = args.number<std::uint64_t>("--seed", 0);
  const std::string geometry = args.get("--geometry", "ground");
  if (args.error().empty() && geometry != "ground" && geometry != "uniform") {
    std::fprintf(stderr, "footing-collect: --geometry must be ground or uniform, not '%s'\n", geometry.c_str());
    return 2;
  }
  if (!args.error().empty() || !args.has("--scenario") || !args.has("--out")) {
    std::fprintf(stderr, "footing-collect: %s\n%s",
                 args.error().empty() ? "--scenario and --out are required" : args.error().c_str(), kUsage);
    return 2;
  }
  opt.geometry = geometry == "uniform" ? fw::CollectGeometry::uniform : fw::CollectGeometry::ground;
  auto scene = fw::load_scenario(args.get("--scenario"));
  if (!scene) {
    std::fprintf(stderr, "footing-collect: %s\n", scene.error().message.c_str());
    return 1;
  }
  opt.seed = args.has("--seed") ? seed : scene->seed;
  opt.max_height_m = scene->sensor.tilt_axis_m.z + 0.12;
  opt.min_height_m = std::min(0.2, opt.min_range_m);
  const std::string out_path = args.get("--out");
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
    std::fprintf(stderr, "footing-collect: invalid range or height interval (min-range %.3f, max-range %.3f)\n",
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
    std::fprintf(stderr, "%-8s %10llu readings, %8llu dropped as error codes\n", std::string(to_string(m)).c_str(),
                 static_cast<unsigned long long>(stats.readings[i]), static_cast<unsigned long long>(stats.dropped[i]));
  }
  std::fprintf(stderr, "footing-collect: %s in %.2f s\n", out_path.c_str(), s);
  return 0;
}
