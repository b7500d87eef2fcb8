// footing-world-truth: the ground truth a terrain map is scored against (issue 14): per map
// cell height, material and negotiability, and the scene's steps and gaps, as CSV.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "footing/sim/world/truth.hpp"
#include "footing/tool/run_tool.hpp"

namespace fw = footing::sim::world;

namespace {

struct Options {
  std::string scenario;
  double cell_m = 0.05;
  std::vector<double> region;  // x0 y0 x1 y1
  std::optional<std::string> cells;
  std::optional<std::string> features;
  std::optional<std::string> returns;  // issue 15: per laser return
  double seconds = 2.0;
  double from_s = 0.0;
};

// What a return came from, by name: ground, none, or the obstacle's shape / vegetation kind.
std::string object_name(const fw::Scene& s, const fw::SimReturn& r) {
  if (r.kind == fw::ReturnKind::hard) {
    static constexpr std::array<const char*, 8> kShapes = {"box",  "cylinder", "rock",  "post",
                                                           "wall", "trunk",    "bench", "fence"};
    return kShapes[static_cast<std::size_t>(s.obstacles[static_cast<std::size_t>(r.object)].shape)];
  }
  if (r.kind == fw::ReturnKind::soft)
    return s.vegetation[static_cast<std::size_t>(r.object)].kind == fw::VegetationKind::bush ? "bush"
                                                                                             : "grass";
  return std::string(fw::to_string(r.kind));
}

void define_options(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario,
                 "built-in scenario (sidewalk1 ... outdoor3, kerb_road, ...) or a scene YAML file")
      ->type_name("NAME|FILE")
      ->required();
  app.add_option("--cell", o.cell_m, "map cell side in metres")
      ->type_name("M")
      ->check(CLI::Range(0.005, 5.0))
      ->capture_default_str();
  app.add_option(
         "--region", o.region,
         "world x/y box of the grid (default: the relief and obstacles plus 1 m, or 10 m around the start)")
      ->type_name("X0 Y0 X1 Y1")
      ->expected(4);
  app.add_option(
         "--cells", o.cells,
         "every cell: x_m,y_m,height_m,min_height_m,max_height_m,step_m,slope_rad,material,negotiability")
      ->type_name("CELLS.csv");
  app.add_option("--features", o.features,
                 "the steps and gaps: kind,relief,edge,ax_m,ay_m,bx_m,by_m,height_m,width_m")
      ->type_name("FEATURES.csv");
  app.add_option("--returns", o.returns,
                 "every laser step of --seconds of the scenario (40 scans/s, the scene's tilt and path): "
                 "t_s,step,range_mm_or_code,intensity,x_m,y_m,z_m,kind,object,object_name,object_class")
      ->type_name("RETURNS.csv");
  app.add_option("--seconds", o.seconds, "simulated time for --returns")
      ->type_name("S")
      ->check(CLI::Range(0.025, 3600.0))
      ->capture_default_str();
  app.add_option("--from", o.from_s, "scene time of the first scan for --returns")
      ->type_name("S")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
}

std::array<double, 4> default_region(const fw::Scene& s) {
  std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
  const auto add = [&b](double x, double y, double r) {
    b = {std::min(b[0], x - r), std::min(b[1], y - r), std::max(b[2], x + r), std::max(b[3], y + r)};
  };
  for (const auto& r : s.relief) {
    for (const auto& p : r.polygon) add(p.x, p.y, 1.0);
  }
  for (const auto& o : s.obstacles)
    add(o.center_m.x, o.center_m.y, 1.0 + std::max({o.size_m.x, o.size_m.y, o.radius_m}));
  for (const auto& v : s.vegetation)
    add(v.center_m.x, v.center_m.y, 1.0 + std::max({v.size_m.x, v.size_m.y, v.radius_m}));
  add(s.robot.start_m.x, s.robot.start_m.y, b[0] > b[2] ? 5.0 : 1.0);
  // A map's window, not the planet: at most 100 m a side around the start.
  const double cx = s.robot.start_m.x, cy = s.robot.start_m.y;
  return {std::max(b[0], cx - 50.0), std::max(b[1], cy - 50.0), std::min(b[2], cx + 50.0),
          std::min(b[3], cy + 50.0)};
}

// Issue 15: the truth of every laser return (what it came from: ground, soft or hard, and
// which object), as footing-bench's simulated Hokuyo casts it (World::scan, 40 scans a second,
// the scene's tilt at each scan's start).
int write_returns(const fw::World& world, const std::string& path, double seconds, double from_s) {
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (out == nullptr) {
    std::fprintf(stderr, "footing-world-truth: %s: cannot open for writing\n", path.c_str());
    return 1;
  }
  std::fputs("t_s,step,range_mm_or_code,intensity,x_m,y_m,z_m,kind,object,object_name,object_class\n", out);
  const fw::ScanGeometry geometry;
  std::vector<fw::SimReturn> steps(geometry.step_count());
  const auto scans = static_cast<long>(std::ceil(seconds * 40.0));
  const auto first = static_cast<long>(std::llround(from_s * 40.0));
  std::array<unsigned long long, 4> kinds{};
  std::vector<unsigned long long> per_obstacle(world.scene().obstacles.size());
  std::vector<unsigned long long> per_vegetation(world.scene().vegetation.size());
  std::array<unsigned long long, footing::kObjectClassCount> per_class{};  // issue 19
  for (long k = first; k < first + scans; ++k) {
    const footing::Nanoseconds t = k * geometry.scan_period_ns;
    (void)world.scan(t, static_cast<float>(world.tilt_at_rad(t)), steps, geometry);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto& r = steps[i];
      ++kinds[static_cast<std::size_t>(r.kind)];
      if (r.kind == fw::ReturnKind::hard) ++per_obstacle[static_cast<std::size_t>(r.object)];
      if (r.kind == fw::ReturnKind::soft) ++per_vegetation[static_cast<std::size_t>(r.object)];
      ++per_class[static_cast<std::size_t>(r.object_class)];
      std::fprintf(
          out, "%.6f,%zu,%u,%u,%.4f,%.4f,%.4f,%s,%d,%s,%s\n",
          static_cast<double>(t + static_cast<footing::Nanoseconds>(i) * geometry.step_period_ns()) * 1e-9,
          i + geometry.first_step, r.range_mm_or_code, r.intensity, static_cast<double>(r.x_m),
          static_cast<double>(r.y_m), static_cast<double>(r.z_m), std::string(fw::to_string(r.kind)).c_str(),
          r.object, object_name(world.scene(), r).c_str(),
          std::string(footing::to_string(r.object_class)).c_str());
    }
  }
  if (std::fclose(out) != 0) {
    std::fprintf(stderr, "footing-world-truth: %s: write failed\n", path.c_str());
    return 1;
  }
  std::printf("returns: %ld scans x %zu steps\n", scans, steps.size());
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    std::printf("%-8s %9llu returns\n", std::string(fw::to_string(static_cast<fw::ReturnKind>(k))).c_str(),
                kinds[k]);
  }
  for (std::size_t k = 0; k < per_class.size(); ++k) {
    std::printf("class %-8s %9llu returns\n",
                std::string(footing::to_string(static_cast<footing::ObjectClass>(k))).c_str(), per_class[k]);
  }
  for (std::size_t i = 0; i < per_obstacle.size(); ++i) {
    if (per_obstacle[i] == 0) continue;
    fw::SimReturn r;
    r.kind = fw::ReturnKind::hard;
    r.object = static_cast<std::int32_t>(i);
    std::printf("hard obstacles[%zu] %-8s %9llu returns\n", i, object_name(world.scene(), r).c_str(),
                per_obstacle[i]);
  }
  for (std::size_t i = 0; i < per_vegetation.size(); ++i) {
    if (per_vegetation[i] == 0) continue;
    fw::SimReturn r;
    r.kind = fw::ReturnKind::soft;
    r.object = static_cast<std::int32_t>(i);
    std::printf("soft vegetation[%zu] %-7s %9llu returns\n", i, object_name(world.scene(), r).c_str(),
                per_vegetation[i]);
  }
  return 0;
}

int run(const Options& o) {
  auto scene = fw::load_scenario(o.scenario);
  if (!scene) {
    std::fprintf(stderr, "footing-world-truth: %s\n", scene.error().message.c_str());
    return 1;
  }
  const fw::World world(std::move(*scene));
  const fw::GroundTruth truth(world);
  std::array<double, 4> r{};
  if (o.region.size() == 4) {
    r = {o.region[0], o.region[1], o.region[2], o.region[3]};
  } else {
    r = default_region(world.scene());
  }
  if (!(r[2] > r[0] && r[3] > r[1])) {
    std::fprintf(stderr, "footing-world-truth: --region: X1 > X0 and Y1 > Y0 needed\n");
    return 1;
  }
  const auto nx = static_cast<std::size_t>(std::ceil((r[2] - r[0]) / o.cell_m));
  const auto ny = static_cast<std::size_t>(std::ceil((r[3] - r[1]) / o.cell_m));
  if (nx * ny > 16'000'000) {
    std::fprintf(stderr, "footing-world-truth: %zu x %zu cells: at most 16 million (a larger --cell?)\n", nx,
                 ny);
    return 1;
  }
  std::vector<fw::CellTruth> cells(nx * ny);
  (void)truth.grid({r[0], r[1]}, o.cell_m, nx, ny, cells);
  std::array<std::size_t, fw::kNegotiabilityCount> count{};
  for (const auto& c : cells) ++count[static_cast<std::size_t>(c.negotiability)];
  std::printf("%s: %zu x %zu cells of %.3f m over x [%.2f, %.2f], y [%.2f, %.2f]\n",
              world.scene().name.c_str(), nx, ny, o.cell_m, r[0], r[2], r[1], r[3]);
  for (std::size_t k = 1; k < fw::kNegotiabilityCount; ++k) {
    std::printf("%-8s %9zu cells\n", std::string(fw::to_string(static_cast<fw::Negotiability>(k))).c_str(),
                count[k]);
  }
  for (const auto& f : truth.features()) {
    std::printf("%-4s relief[%d] (%.2f, %.2f)-(%.2f, %.2f) %s %.3f m, width %.2f m\n",
                f.kind == fw::FeatureKind::step ? "step" : "gap", f.relief, f.a_m.x, f.a_m.y, f.b_m.x,
                f.b_m.y, f.kind == fw::FeatureKind::step ? "rise" : "depth", f.height_m, f.width_m);
  }
  if (o.cells) {
    std::FILE* out = std::fopen(o.cells->c_str(), "wb");
    if (out == nullptr) {
      std::fprintf(stderr, "footing-world-truth: %s: cannot open for writing\n", o.cells->c_str());
      return 1;
    }
    std::fputs("x_m,y_m,height_m,min_height_m,max_height_m,step_m,slope_rad,material,negotiability\n", out);
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const auto& c = cells[j * nx + i];
        std::fprintf(out, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%s,%s\n",
                     r[0] + (static_cast<double>(i) + 0.5) * o.cell_m,
                     r[1] + (static_cast<double>(j) + 0.5) * o.cell_m, c.height_m, c.min_height_m,
                     c.max_height_m, c.step_m, c.slope_rad, std::string(to_string(c.material)).c_str(),
                     std::string(fw::to_string(c.negotiability)).c_str());
      }
    }
    if (std::fclose(out) != 0) {
      std::fprintf(stderr, "footing-world-truth: %s: write failed\n", o.cells->c_str());
      return 1;
    }
  }
  if (o.features) {
    std::FILE* out = std::fopen(o.features->c_str(), "wb");
    if (out == nullptr) {
      std::fprintf(stderr, "footing-world-truth: %s: cannot open for writing\n", o.features->c_str());
      return 1;
    }
    std::fputs("kind,relief,edge,ax_m,ay_m,bx_m,by_m,height_m,width_m\n", out);
    for (const auto& f : truth.features()) {
      std::fprintf(out, "%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                   f.kind == fw::FeatureKind::step ? "step" : "gap", f.relief, f.edge, f.a_m.x, f.a_m.y,
                   f.b_m.x, f.b_m.y, f.height_m, f.width_m);
    }
    if (std::fclose(out) != 0) {
      std::fprintf(stderr, "footing-world-truth: %s: write failed\n", o.features->c_str());
      return 1;
    }
  }
  if (o.returns) return write_returns(world, *o.returns, o.seconds, o.from_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-world-truth",
      "Prints a scenario's ground truth for terrain maps (docs/simulation.md, \"Ground truth for maps\"): "
      "cells per negotiability class and the steps and gaps; optionally every cell and feature as CSV.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return run(o); });
}
