// footing-world-scan: runs the simulated laser over a scenario for a while and reports how fast
// it simulates; optionally writes every step with its ground truth as CSV.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "footing/sim/world/world.hpp"
#include "footing/tool/run_tool.hpp"

namespace fw = footing::sim::world;

namespace {

struct Options {
  std::string scenario;
  double seconds = 2.0;
  std::optional<std::string> out;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario, "built-in scenario (sidewalk1 ... outdoor3) or a scene YAML file")
      ->type_name("NAME|FILE")
      ->required();
  app.add_option("--seconds", o.seconds, "simulated time")
      ->type_name("S")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--out", o.out,
                 "every step: t_s,step,tilt_rad,range_mm_or_code,intensity,truth,x_m,y_m,z_m,true_range_m,"
                 "incidence_rad (world frame, ground truth)")
      ->type_name("STEPS.csv");
}

int scan(const Options& o) {
  const double seconds = o.seconds;
  auto scene = fw::load_scenario(o.scenario);
  if (!scene) {
    std::fprintf(stderr, "footing-world-scan: %s\n", scene.error().message.c_str());
    return 1;
  }
  const fw::World world(std::move(*scene));
  std::FILE* out = nullptr;
  if (o.out) {
    out = std::fopen(o.out->c_str(), "wb");
    if (out == nullptr) {
      std::fprintf(stderr, "footing-world-scan: %s: cannot open for writing\n", o.out->c_str());
      return 1;
    }
    std::fputs("t_s,step,tilt_rad,range_mm_or_code,intensity,truth,x_m,y_m,z_m,true_range_m,incidence_rad\n", out);
  }
  const fw::ScanGeometry geometry;
  std::vector<fw::SimReturn> steps(geometry.step_count());
  const auto scans = static_cast<long>(std::ceil(seconds * 40.0));
  std::array<unsigned long long, footing::kTerrainClassCount> valid{}, errors{};
  std::array<double, footing::kTerrainClassCount> intensity_sum{};
  unsigned long long no_object = 0;
  double sim_s = 0.0;
  for (long k = 0; k < scans; ++k) {
    const footing::Nanoseconds t = k * geometry.scan_period_ns;
    const auto tilt = static_cast<float>(world.tilt_at_rad(t));
    const auto start = std::chrono::steady_clock::now();
    (void)world.scan(t, tilt, steps, geometry);
    sim_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto& r = steps[i];
      const auto c = static_cast<std::size_t>(r.truth);
      if (r.truth == footing::TerrainClass::unknown) {
        ++no_object;
      } else if (r.range_mm_or_code >= fw::kScipDminMm) {
        ++valid[c];
        intensity_sum[c] += r.intensity;
      } else {
        ++errors[c];
      }
      if (out != nullptr) {
        std::fprintf(out, "%.6f,%zu,%.5f,%u,%u,%s,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                     static_cast<double>(t + static_cast<footing::Nanoseconds>(i) * geometry.step_period_ns()) * 1e-9,
                     i + geometry.first_step, static_cast<double>(tilt), r.range_mm_or_code, r.intensity,
                     std::string(to_string(r.truth)).c_str(), static_cast<double>(r.x_m), static_cast<double>(r.y_m),
                     static_cast<double>(r.z_m), static_cast<double>(r.true_range_m),
                     static_cast<double>(r.incidence_rad));
      }
    }
  }
  if (out != nullptr && std::fclose(out) != 0) {
    std::fprintf(stderr, "footing-world-scan: write failed\n");
    return 1;
  }
  const double sim_time_s = static_cast<double>(scans) * 0.025;
  std::printf("%s: %ld scans x %zu steps (%.2f s of sensor time) simulated in %.3f s: %.1fx real time, %.1f us/step\n",
              world.scene().name.c_str(), scans, steps.size(), sim_time_s, sim_s, sim_time_s / sim_s,
              sim_s * 1e6 / static_cast<double>(static_cast<std::size_t>(scans) * steps.size()));
  std::printf("no object: %llu steps\n", no_object);
  for (auto m : footing::kMaterials) {
    const auto c = static_cast<std::size_t>(m);
    std::printf("%-8s valid %8llu  error codes %7llu  mean intensity %7.1f\n", std::string(to_string(m)).c_str(),
                valid[c], errors[c], valid[c] ? intensity_sum[c] / static_cast<double>(valid[c]) : 0.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-world-scan",
      "Simulates UTM-30LX scans (1081 steps, 40 scans/s) with the scenario's tilt profile and robot path, "
      "and "
      "prints the simulation speed and per-material statistics.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return scan(o); });
}
