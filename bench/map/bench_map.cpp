// bench_map: the terrain map's costs on one core (thread CPU time).
//
//   ScanUpdate     add_scan of one UTM-30LX scan (1081 points on the ground)   target 0.3 ms
//   Geometry       update_geometry (slope, roughness, step, negotiability, gaps) over the
//                  whole 200 x 200 window, every cell known
//   Spatial/<s>    spatial_step over the whole window, every cell a CRF node, solver s  target 3 ms
//   WholeStep/0    one scan + spatial step (ICM): paper 003's spatio-temporal step  target 5 ms
//   WholeStep/1    the same with update_geometry between them
//   GibbsReference the spatial step with paper 000's solver (Gibbs sampling, annealed)
//
// Every benchmark reports ms, vs_gibbs = its time / GibbsReference's (measured at start-up
// of the same run: the machine is shared, ratios are what compare), budget = its time /
// its target; the spatial ones also the CRF energy reached (energy) and energy_vs_gibbs =
// (E - E_gibbs) / |E_gibbs| (negative: lower than the reference) on the same map as the
// reference. memory_bytes is the map's.
//
// The window's class evidence is a patchwork of 0.8 m blocks of the four classes with 20 %
// of the cells voting for a wrong class (the cell-wise classifier's error, paper 003: 82 %).
#include <benchmark/benchmark.h>

#include "footing/bench/cpu_timer.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <random>
#include <vector>

#include "footing/mapping/terrain_map.hpp"

using namespace footing;
using namespace footing::mapping;

namespace {

constexpr int kScanSteps = 1081;
constexpr float kSensorHeight_m = 0.38F;
constexpr Nanoseconds kScan_ns = 25 * kNsPerMs;

using footing::bench::thread_cpu_ms;

float ground(float x, float y) {
  // Gentle undulation plus a 12 cm kerb at x = 1.5 m and a rock.
  float z = 0.01F * std::sin(3.0F * x) * std::cos(2.0F * y) + (x >= 1.5F ? 0.12F : 0.0F);
  if ((x - 2.2F) * (x - 2.2F) + (y + 0.6F) * (y + 0.6F) < 0.04F) z += 0.15F;
  return z;
}

// One scan line of the tilted laser on flat-ish ground: a line across the robot's path
// at distance d ahead (a 2D scanner pitched down cuts the ground along such a line), the
// 1081 steps spread over the +-67 deg that land inside the window.
PointCloud scan_line(float d, std::mt19937& rng, Nanoseconds stamp_ns) {
  PointCloud c;
  c.reserve(kScanSteps);
  std::normal_distribution<float> n(0.0F, 0.01F);
  for (int i = 0; i < kScanSteps; ++i) {
    const float a = (-67.5F + 135.0F * float(i) / float(kScanSteps - 1)) * 3.14159265F / 180.0F;
    Point p;
    p.x_m = d;
    p.y_m = std::clamp(d * std::tan(a), -3.5F, 3.5F);
    p.z_m = ground(p.x_m, p.y_m) + n(rng);
    p.range_m = std::hypot(d, p.y_m, kSensorHeight_m);
    p.stamp_ns = stamp_ns;
    c.push_back(p);
  }
  return c;
}

ScanInput input_for(const PointCloud& c, const std::vector<TerrainClass>& labels,
                    const std::vector<float>& conf) {
  ScanInput in;
  in.cloud = &c;
  in.sensor_origin_robot_m = Eigen::Vector3f(0.0F, 0.0F, kSensorHeight_m);
  in.tilt_pivot_robot_m = in.sensor_origin_robot_m;
  in.pose_covariance.cov.diagonal() = Eigen::Vector3f(1e-6F, 1e-6F, 1e-6F);
  in.labels = labels.data();
  in.confidence = conf.data();
  return in;
}

// A map whose every cell is known and carries class evidence.
struct Fixture {
  TerrainMap map;
  std::vector<PointCloud> scans;
  std::vector<TerrainClass> labels;
  std::vector<float> conf;

  Fixture() {
    std::mt19937 rng(5);
    map.move_to(Eigen::Vector3f::Zero());
    const float cell = map.config().cell_m;
    const int n = map.config().cells;
    const auto [ox, oy] = map.origin_cell();
    std::uniform_real_distribution<float> u01(0.0F, 1.0F);
    std::normal_distribution<float> noise(0.0F, 0.005F);
    PointCloud all;
    all.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    for (int wy = 0; wy < n; ++wy)
      for (int wx = 0; wx < n; ++wx) {
        const float x = (float(ox + wx) + 0.5F) * cell, y = (float(oy + wy) + 0.5F) * cell;
        Point p;
        p.x_m = x;
        p.y_m = y;
        p.z_m = ground(x, y) + noise(rng);
        all.push_back(p);
        const int block = (int(std::floor(x / 0.8F)) + 3 * int(std::floor(y / 0.8F))) & 3;
        const int vote = u01(rng) < 0.2F ? (block + 1 + int(rng() % 3)) % 4 : block;
        std::array<float, 4> pr{};
        pr[static_cast<std::size_t>(vote)] = 1.0F;
        map.add_class_evidence(x, y, pr, 0.8F, 0);
      }
    ScanInput in;
    in.cloud = &all;
    in.sensor_origin_robot_m = Eigen::Vector3f(0.0F, 0.0F, kSensorHeight_m);
    map.add_scan(in);
    for (int k = 0; k < 64; ++k)
      scans.push_back(scan_line(0.4F + 2.1F * float(k) / 63.0F, rng, k * kScan_ns));
    labels.assign(kScanSteps, TerrainClass::grass);
    conf.assign(kScanSteps, 0.8F);
  }
};

// The spatial and geometry benchmarks and the Gibbs reference share this map (so their
// energies are of the same problem); the scan benchmarks change their map, so they get
// their own.
Fixture& fixture() {
  static Fixture f;
  return f;
}

Fixture& scan_fixture() {
  static Fixture f;
  return f;
}

CrfParams params(CrfSolver s) {
  CrfParams p = fixture().map.config().crf;
  p.solver = s;
  return p;
}

struct Reference {
  double ms = 0;
  double energy = 0;
};

const Reference& gibbs() {
  static const Reference r = [] {
    Reference out;
    std::vector<double> t;
    for (int i = 0; i < 3; ++i) {
      const double t0 = thread_cpu_ms();
      (void)fixture().map.spatial_step(0, params(CrfSolver::gibbs));
      out.energy = fixture().map.spatial_energy();
      t.push_back(thread_cpu_ms() - t0);
    }
    std::sort(t.begin(), t.end());
    out.ms = t[1];
    return out;
  }();
  return r;
}

// ms, vs_gibbs, gibbs_ms and budget from the thread CPU time inside the loop body.
struct Timer : footing::bench::CpuTimer {
  Timer(benchmark::State& s, double budget_ms) : CpuTimer(s, budget_ms, gibbs().ms, "gibbs") {}
  ~Timer() { state.counters["memory_bytes"] = double(fixture().map.memory_bytes()); }
};

void report_energy(benchmark::State& state, double e) {
  state.counters["energy"] = e;
  state.counters["gibbs_energy"] = gibbs().energy;
  state.counters["energy_vs_gibbs"] = (e - gibbs().energy) / std::abs(gibbs().energy);
}

void BM_GibbsReference(benchmark::State& state) {
  Fixture& f = fixture();
  Timer t{state, 0.0};
  double e = 0;
  for (auto _ : state) {
    t.start();
    (void)f.map.spatial_step(0, params(CrfSolver::gibbs));
    t.stop();
    e = f.map.spatial_energy();
  }
  report_energy(state, e);
}

void BM_ScanUpdate(benchmark::State& state) {
  Fixture& f = scan_fixture();
  Timer t{state, 0.3};
  std::size_t i = 0;
  for (auto _ : state) {
    const ScanInput in = input_for(f.scans[i % f.scans.size()], f.labels, f.conf);
    t.start();
    f.map.add_scan(in);
    t.stop();
    ++i;
  }
}

void BM_Geometry(benchmark::State& state) {
  Fixture& f = fixture();
  Timer t{state, 0.0};
  for (auto _ : state) {
    t.start();
    f.map.update_geometry();
    t.stop();
  }
}

void BM_Spatial(benchmark::State& state) {
  Fixture& f = fixture();
  const auto solver = static_cast<CrfSolver>(state.range(0));
  Timer t{state, 3.0};
  double e = 0;
  for (auto _ : state) {
    t.start();
    (void)f.map.spatial_step(0, params(solver));
    t.stop();
    e = f.map.spatial_energy();
  }
  report_energy(state, e);
  state.SetLabel(solver == CrfSolver::icm ? "icm" : "mean_field+icm");
}

// Paper 003's spatio-temporal step (its 23.9 ms: temporal update + spatial CRF + elevation):
// one scan fused, then the spatial step. with_geometry adds update_geometry (slope,
// roughness, step, negotiability, gaps over the whole window), which 003 does not have.
void BM_WholeStep(benchmark::State& state) {
  Fixture& f = scan_fixture();
  const bool with_geometry = state.range(0) != 0;
  Timer t{state, 5.0};
  std::size_t i = 0;
  double e = 0;
  for (auto _ : state) {
    const ScanInput in = input_for(f.scans[i % f.scans.size()], f.labels, f.conf);
    t.start();
    f.map.add_scan(in);
    if (with_geometry) f.map.update_geometry();
    (void)f.map.spatial_step(0, params(CrfSolver::icm));
    t.stop();
    e = f.map.spatial_energy();
    ++i;
  }
  state.counters["energy"] = e;  // of its own map, which the scans changed: not comparable
  state.SetLabel(with_geometry ? "scan+geometry+spatial" : "scan+spatial (003's step)");
}

}  // namespace

BENCHMARK(BM_GibbsReference)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ScanUpdate)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_Geometry)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Spatial)
    ->Arg(static_cast<int>(CrfSolver::icm))
    ->Arg(static_cast<int>(CrfSolver::mean_field))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);
BENCHMARK(BM_WholeStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK_MAIN();
