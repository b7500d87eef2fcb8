// footing-render: renders the simulated camera's view of a scenario (and its ground-truth
// labels) to PNG.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <optional>
#include <string>

#include "footing/core/terrain_palette.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/sim/world/world.hpp"
#include "footing/tool/run_tool.hpp"

namespace fw = footing::sim::world;

namespace {

struct Options {
  std::string scenario;
  std::string out;
  std::optional<std::string> labels;
  std::optional<std::string> label_ids;
  double time_s = 0.0;
  int frames = 1;
  double fps = 5.0;
  std::optional<std::uint64_t> seed;
  unsigned threads = 1;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option(
         "--scenario", o.scenario,
         "built-in scenario (sidewalk1, sidewalk2, outdoor1, outdoor2, outdoor3) or a scene YAML file")
      ->type_name("NAME|FILE")
      ->required();
  app.add_option("--out", o.out, "rendered colour image (PNG)")->type_name("FRAME.png")->required();
  app.add_option(
         "--labels", o.labels,
         "ground truth per pixel in the terrain palette (docs/architecture.md): green grass, yellow sand, "
         "blue concrete, red metal, black unknown (sky)")
      ->type_name("LABELS.png");
  app.add_option("--label-ids", o.label_ids, "ground truth as TerrainClass values (16-bit PGM, 0..4)")
      ->type_name("IDS.pgm");
  app.add_option("--time", o.time_s, "scene time in seconds")->type_name("S")->capture_default_str();
  app.add_option("--frames", o.frames,
                 "render N frames from --time on, --fps apart; the files get -000, -001, ... before their "
                 "extension")
      ->type_name("N")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--fps", o.fps, "frames per second of scene time for --frames")
      ->type_name("F")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "override the scene's seed")->type_name("S");
  app.add_option("--threads", o.threads, "render with N threads (the image is the same)")
      ->type_name("N")
      ->capture_default_str();
}

int render(const Options& o) {
  const double time_s = o.time_s;
  const int frames = o.frames;
  const unsigned threads = o.threads;
  const double fps = o.fps;
  auto scene = fw::load_scenario(o.scenario);
  if (!scene) {
    std::fprintf(stderr, "footing-render: %s\n", scene.error().message.c_str());
    return 1;
  }
  if (o.seed) scene->seed = *o.seed;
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
    if (auto r = footing::platform::write_png(numbered(o.out, i), image); !r) {
      std::fprintf(stderr, "footing-render: %s\n", r.error().message.c_str());
      return 1;
    }
    if (o.labels) {
      footing::ImageRgb8 colour;
      colour.resize(labels.width, labels.height);
      (void)footing::paint_terrain_labels(labels.labels, colour);  // the one terrain palette
      if (auto r = footing::platform::write_png(numbered(*o.labels, i), colour); !r) {
        std::fprintf(stderr, "footing-render: %s\n", r.error().message.c_str());
        return 1;
      }
    }
    if (o.label_ids) {
      footing::platform::ImageU16 ids{labels.width, labels.height, {}};
      for (auto c : labels.labels) ids.data.push_back(static_cast<std::uint16_t>(c));
      if (auto r = footing::platform::write_pgm16(numbered(*o.label_ids, i), ids); !r) {
        std::fprintf(stderr, "footing-render: %s\n", r.error().message.c_str());
        return 1;
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-render",
      "Renders the camera image the simulated world shows at a time, with lens distortion, procedural "
      "textures "
      "and the scene's sun and shade. Prints the render time.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return render(o); });
}
