// footing-tilt-bias: the laser's point heights against the simulated world's truth, split by
// tilt direction (up sweep: tilt angle growing, the scan plane pitching down) and by range.
// Each scan is cast as the HIL bench's sensor casts it (sim::WorldRangeSource: the tilt at
// the scan's stamp and, with a moving servo, the wave's rate across the scan), then placed
// by the pipeline's geometry (geometry::scan_to_points) with a tilt history sampled every
// millisecond from the commanded wave, in the robot frame at each step's time. The error is
// the placed point's height minus the ray's true hit point's, both in that frame. No time
// sync, no index switch: what is left is geometry and timing within a scan.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "footing/geometry/tilted_laser.hpp"
#include "footing/sim/devices/scene_setup.hpp"
#include "footing/sim/devices/world_range_source.hpp"
#include "footing/sim/world/world.hpp"
#include "footing/tool/run_tool.hpp"

namespace {

namespace fw = footing::sim::world;
using footing::Nanoseconds;

struct Options {
  std::string scenario;
  double seconds = 6.0;
  bool hold_tilt = false;
};

constexpr std::array<double, 6> kRangeEdgesM{0.0, 1.0, 2.0, 3.0, 4.0, 1e9};

struct Bin {
  double sum_m = 0.0, sq_m2 = 0.0;
  std::uint64_t n = 0;
  void add(double e) {
    sum_m += e;
    sq_m2 += e * e;
    ++n;
  }
};

int run(const Options& o) {
  auto scene = fw::load_scenario(o.scenario);
  if (!scene) {
    std::fprintf(stderr, "footing-tilt-bias: %s\n", scene.error().message.c_str());
    return 1;
  }
  const fw::World world(*scene);
  const auto g = footing::sim::scene_geometry(world);
  fw::ScanGeometry geom;
  std::vector<fw::SimReturn> ret(geom.step_count());
  footing::geometry::TiltHistory tilt(100'000);
  const Nanoseconds end_ns = static_cast<Nanoseconds>(o.seconds * 1e9);
  for (Nanoseconds t = 0; t <= end_ns + footing::kNsPerS; t += footing::kNsPerMs) {
    (void)tilt.add(t, static_cast<float>(world.tilt_at_rad(t)));
  }
  footing::PointCloud cloud;
  cloud.reserve(geom.step_count());
  footing::LaserScan scan;
  scan.steps.resize(geom.step_count());
  scan.step_period_ns = geom.step_period_ns();
  std::array<std::array<Bin, kRangeEdgesM.size() - 1>, 2> bins{};  // [up/down][range]
  std::uint64_t index = 0;
  for (Nanoseconds t = geom.scan_period_ns; t <= end_ns; t += geom.scan_period_ns, ++index) {
    const auto tilt_rad = static_cast<float>(world.tilt_at_rad(t));
    geom.tilt_rate_radps = o.hold_tilt ? 0.0 : footing::sim::tilt_rate_radps(world, t);
    if (!world.scan(t, tilt_rad, ret, geom)) continue;
    const bool up = footing::sim::tilt_rate_radps(world, t) > 0.0;
    scan.scan_index = index;
    scan.host_stamp_ns = t;
    for (std::size_t i = 0; i < ret.size(); ++i) {
      auto& s = scan.steps[i];
      s.step = static_cast<std::uint16_t>(geom.first_step + i);
      s.angle_rad = static_cast<float>(geom.step_angle_rad(s.step));
      const bool valid = ret[i].range_mm_or_code >= fw::kScipDminMm && ret[i].kind == fw::ReturnKind::ground;
      s.error_code = valid ? 0 : 1;
      s.range_m = valid ? static_cast<float>(ret[i].range_mm_or_code) * 1e-3F : NAN;
    }
    cloud.clear();
    (void)footing::geometry::scan_to_points(scan, tilt, g.laser_mount, nullptr, 0, cloud);
    for (std::size_t k = 0; k < cloud.size(); ++k) {
      const std::size_t i = cloud.step_index[k] - geom.first_step;
      const Nanoseconds ti = t + static_cast<Nanoseconds>(i) * geom.step_period_ns();
      const Eigen::Vector3d hit(ret[i].x_m, ret[i].y_m, ret[i].z_m);
      const Eigen::Vector3d truth = world.robot_pose(ti).inverse() * hit;
      const double e = static_cast<double>(cloud.z_m[k]) - truth.z();
      const double r = static_cast<double>(ret[i].true_range_m);
      std::size_t b = 0;
      while (b + 2 < kRangeEdgesM.size() && r >= kRangeEdgesM[b + 1]) ++b;
      bins[up ? 0 : 1][b].add(e);
    }
  }
  std::printf("sweep,range_from_m,range_to_m,points,mean_dz_m,rms_dz_m\n");
  for (std::size_t d = 0; d < 2; ++d) {
    for (std::size_t b = 0; b + 1 < kRangeEdgesM.size(); ++b) {
      const Bin& x = bins[d][b];
      if (x.n == 0) continue;
      const double n = static_cast<double>(x.n);
      std::printf("%s,%.1f,%.1f,%llu,%.4f,%.4f\n", d == 0 ? "up" : "down", kRangeEdgesM[b],
                  b + 2 == kRangeEdgesM.size() ? 99.0 : kRangeEdgesM[b + 1], static_cast<unsigned long long>(x.n),
                  x.sum_m / n, std::sqrt(x.sq_m2 / n));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-tilt-bias",
      "Height error of the laser's placed points against the simulated truth, by tilt direction and range "
      "(CSV on stdout: sweep,range_from_m,range_to_m,points,mean_dz_m,rms_dz_m).",
      [&](CLI::App& app) {
        app.add_option("--scenario", o.scenario, "built-in scenario or a scene YAML file")
            ->type_name("NAME|FILE")
            ->required();
        app.add_option("--seconds", o.seconds, "simulated time")->check(CLI::PositiveNumber)->capture_default_str();
        app.add_flag("--hold-tilt", o.hold_tilt, "cast each scan at one tilt angle (the servo frozen for 25 ms)");
      },
      [&] { return run(o); });
}
