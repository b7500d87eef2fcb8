// footing-render: renders the simulated camera's view of a scenario (and its ground-truth
// labels) to PNG.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>

#include "args.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/sim/world/world.hpp"

namespace fw = footing::sim::world;

namespace {

constexpr const char* kUsage = R"(usage: footing-render --scenario NAME|FILE --out FRAME.png [options]

Renders the camera image the simulated world shows at a time, with lens distortion,
procedural textures and the scene's sun and shade.

  --scenario NAME|FILE  built-in scenario (sidewalk1, sidewalk2, outdoor1, outdoor2,
                        outdoor3) or a scene YAML file
  --out FRAME.png       rendered colour image (PNG)
  --labels LABELS.png   ground truth per pixel, paper colours: green grass, yellow sand,
                        blue concrete, red metal, black unknown (sky)
  --label-ids IDS.pgm   ground truth as TerrainClass values (16-bit PGM, 0..4)
  --time S              scene time in seconds (default 0)
  --frames N            render N frames from --time on, --fps apart (default 1); the
                        files get -000, -001, ... before their extension
  --fps F               frames per second of scene time for --frames (default 5)
  --seed S              override the scene's seed
  --threads N           render with N threads (default 1; the image is the same)
  --help                this text

Prints the render time. Exit status 0 on success, 1 on a bad scene or file, 2 on bad usage.
)";

void paint_label(footing::TerrainClass c, std::uint8_t* px) {
  switch (c) {
    case footing::TerrainClass::grass: px[0] = 0; px[1] = 200; px[2] = 0; break;
    case footing::TerrainClass::sand: px[0] = 240; px[1] = 220; px[2] = 0; break;
    case footing::TerrainClass::concrete: px[0] = 0; px[1] = 80; px[2] = 255; break;
    case footing::TerrainClass::metal: px[0] = 230; px[1] = 0; px[2] = 0; break;
    case footing::TerrainClass::unknown: px[0] = 0; px[1] = 0; px[2] = 0; break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  fw::tools::Args args(argc, argv, {"--scenario", "--out", "--labels", "--label-ids", "--time", "--seed", "--frames", "--fps", "--threads"}, {});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const double time_s = args.number<double>("--time", 0.0);
  const auto seed = args.number<std::uint64_t>("--seed", 0);
  const int frames = args.number<int>("--frames", 1);
  const unsigned threads = args.number<unsigned>("--threads", 1U);
  const double fps = args.number<double>("--fps", 5.0);
  if (args.error().empty() && (frames < 1 || !(fps > 0.0))) {
    std::fprintf(stderr, "footing-render: --frames must be >= 1 and --fps > 0\n");
    return 2;
  }
  if (!args.error().empty() || !args.has("--scenario") || !args.has("--out")) {
    std::fprintf(stderr, "footing-render: %s\n%s", args.error().empty() ? "--scenario and --out are required"
                                                                         : args.error().c_str(), kUsage);
    return 2;
  }
  auto scene = fw::load_scenario(args.get("--scenario"));
  if (!scene) {
    std::fprintf(stderr, "footing-render: %s\n", scene.error().message.c_str());
    return 1;
  }
  if (args.has("--seed")) scene->seed = seed;
  const fw::World world(std::move(*scene));
  footing::ImageRgb8 image;
  fw::LabelImage labels;
  // FRAME.png -> FRAME-007.png when rendering several frames.
  auto numbered = [&](const std::string& path, int i) {
    if (frames == 1) return path;
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "-%03d", i);
    const auto dot = path.find_last_of('.');
    const auto slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix;
    return path.substr(0, dot) + suffix + path.substr(dot);
  };
  for (int i = 0; i < frames; ++i) {
    const double frame_s = time_s + static_cast<double>(i) / fps;
    const auto t_ns = static_cast<footing::Nanoseconds>(frame_s * 1e9);
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    world.render(t_ns, image, &labels, threads);
    const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const auto ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    image.sequence = static_cast<std::uint64_t>(i);
    std::printf("rendered %s at t=%.3f s: %dx%d in %.1f ms (%.1f ms CPU)\n", world.scene().name.c_str(), frame_s,
                image.width, image.height, ms, cpu_ms);
    if (auto r = footing::platform::write_png(numbered(args.get("--out"), i), image); !r) {
      std::fprintf(stderr, "footing-render: %s\n", r.error().message.c_str());
      return 1;
    }
    if (args.has("--labels")) {
      footing::ImageRgb8 colour;
      colour.resize(labels.width, labels.height);
      for (int y = 0; y < labels.height; ++y)
        for (int x = 0; x < labels.width; ++x) paint_label(labels.at(x, y), colour.pixel(x, y));
      if (auto r = footing::platform::write_png(numbered(args.get("--labels"), i), colour); !r) {
        std::fprintf(stderr, "footing-render: %s\n", r.error().message.c_str());
        return 1;
      }
    }
    if (args.has("--label-ids")) {
      footing::platform::ImageU16 ids{labels.width, labels.height, {}};
      for (auto c : labels.labels) ids.data.push_back(static_cast<std::uint16_t>(c));
      if (auto r = footing::platform::write_pgm16(numbered(args.get("--label-ids"), i), ids); !r) {
        std::fprintf(stderr, "footing-render: %s\n", r.error().message.c_str());
        return 1;
      }
    }
  }
  return 0;
}
