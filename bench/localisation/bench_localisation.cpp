// bench_localisation: one update of the particle filter (perception/localisation, issue 19)
// on one core (thread CPU time), 2000 particles (paper 003's count), on the synthetic site
// of tests/perception_localisation/synthetic_site.hpp.
//
//   Naive/C     the baseline: the same weights computed straightforwardly, per particle and
//               observed cell an Eigen 2D rotation, SavedMap::cell_at (double division and
//               floor), the map's probability layer read and normalised, occupancy from the
//               elevation minus a ground layer (precomputed once, as the filter does), then
//               the weights normalised and the ESS summed; no resampling
//   Update/C    ParticleFilter::update (intake of the observation, weights, normalisation,
//               ESS, resampling when it falls below half)          target 5 ms (003: 29.9 ms)
//   Predict     ParticleFilter::predict of one 0.25 m step (3 Gaussian draws a particle)
//   Resample    ParticleFilter::resample (low-variance) after an update
//   Cycle/C     predict + update + report, what one sweep costs
//
// C = observed cells: 256 (16 x 16, 0.12 m apart over the laser's 1.8 m x 1.8 m footprint;
// a sweep covers about 2,000 cells of the terrain map's 4 cm) and 1024 (32 x 32). The
// particles are redrawn around the truth (0.5 m, 0.2 rad) before each timed update, outside
// the timing, so every update sees a spread cloud (a converged one would hit the same cache
// lines and be faster).
//
// Counters: ms (per update), vs_naive = its time / Naive's at the same C (measured at
// start-up of the same run: the machine is shared, ratios are what compare), naive_ms,
// budget = its time / 5 ms.
#include <benchmark/benchmark.h>

#include "footing/bench/cpu_timer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "footing/localisation/particle_filter.hpp"
#include "synthetic_site.hpp"

using namespace footing;
using namespace footing::localisation;
namespace site = footing::localisation::test_site;

namespace {

constexpr double kTargetMs = 5.0;
constexpr std::size_t kParticles = 2000;

struct Scene {
  site::Site s{true, true};
  SavedMap map = s.saved_map();
  std::vector<float> ground;  // the naive baseline's ground layer, the filter's rule
  Pose2 truth = site::path()[40];
  Scene() {
    const int r = 10;  // 1 m window at 5 cm
    const int w = int(map.width), h = int(map.height);
    ground.assign(map.cells(), std::numeric_limits<float>::infinity());
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        float m = std::numeric_limits<float>::infinity();
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy) {
          for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) {
            m = std::min(m, map.elevation_m[map.index(std::uint32_t(xx), std::uint32_t(yy))]);
          }
        }
        ground[map.index(std::uint32_t(x), std::uint32_t(y))] = m;
      }
    }
  }
  std::vector<ObservedCell> observation(int side) const {
    std::mt19937 g(19);
    std::vector<ObservedCell> obs;
    s.observe(truth, g, obs, side);
    return obs;
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

ParticleFilter make_filter() {
  ParticleFilterConfig c;
  c.particles = kParticles;
  auto f = ParticleFilter::create(scene().map, c);
  if (!f) {
    std::fprintf(stderr, "bench_localisation: %s\n", f.error().message.c_str());
    std::exit(1);
  }
  return std::move(*f);
}

// The straightforward update (003's cost model): no precomputed tables, no scaling.
struct Naive {
  std::vector<Eigen::Vector3f> particles;  // x, y, yaw
  std::vector<double> weights;
  double update(const std::vector<ObservedCell>& obs, float kappa, float tau) {
    const SavedMap& m = scene().map;
    double total = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      const Eigen::Rotation2Df rot(particles[i].z());
      const Eigen::Vector2f pos = particles[i].head<2>();
      double st = 0.0, sh = 0.0;
      int nt = 0, nh = 0;
      for (const ObservedCell& o : obs) {
        const Eigen::Vector2f p = pos + rot * Eigen::Vector2f(o.x_m, o.y_m);
        const auto cell = m.cell_at(double(p.x()), double(p.y()));
        double sum = 0.0;
        for (const float q : o.probability) sum += double(q);
        if (sum > 0.0) {
          ++nt;
          double dot = 0.25;
          if (cell && (m.flags[*cell] & kCellLabelled) != 0) {
            dot = 0.0;
            for (std::size_t k = 0; k < 4; ++k)
              dot += double(o.probability[k]) / sum * double(m.probability[*cell][k]);
          }
          st += dot;
        }
        if (std::isfinite(o.height_m) && o.height_m > tau) {
          ++nh;
          double occ = 0.5;
          if (cell && (m.flags[*cell] & kCellObserved) != 0)
            occ = m.elevation_m[*cell] - scene().ground[*cell] > tau ? 1.0 : 0.0;
          sh += occ;
        }
      }
      const double wt = nt > 0 ? st / nt : 0.0, wh = nh > 0 ? sh / nh : 0.0;
      weights[i] *= double(kappa) * wt + (1.0 - double(kappa)) * wh;
      total += weights[i];
    }
    double sq = 0.0;
    for (double& w : weights) {
      w /= total;
      sq += w * w;
    }
    return 1.0 / sq;
  }
};

void redraw(Naive& n, std::mt19937& g) {
  std::normal_distribution<float> d(0.0F, 1.0F);
  const Pose2 t = scene().truth;
  n.particles.resize(kParticles);
  n.weights.assign(kParticles, 1.0 / double(kParticles));
  for (auto& p : n.particles)
    p = Eigen::Vector3f(t.x_m + 0.5F * d(g), t.y_m + 0.5F * d(g), t.yaw_rad + 0.2F * d(g));
}

double naive_ms(int side) {
  static std::map<int, double> cache;
  if (const auto it = cache.find(side); it != cache.end()) return it->second;
  const auto obs = scene().observation(side);
  Naive n;
  std::mt19937 g(1);
  redraw(n, g);
  const double ms = footing::bench::median_cpu_ms(15, [&] {
    const double ess = n.update(obs, 0.5F, 0.15F);
    benchmark::DoNotOptimize(ess);
  });
  cache[side] = ms;
  return ms;
}

void BM_Naive(benchmark::State& state) {
  const int side = int(state.range(0));
  const auto obs = scene().observation(side);
  Naive n;
  std::mt19937 g(1);
  footing::bench::CpuTimer timer(state, kTargetMs, naive_ms(side), "naive");
  for (auto _ : state) {
    redraw(n, g);
    timer.start();
    const double ess = n.update(obs, 0.5F, 0.15F);
    timer.stop();
    benchmark::DoNotOptimize(ess);
  }
  state.counters["cells"] = double(obs.size());
}

void BM_Update(benchmark::State& state) {
  const int side = int(state.range(0));
  const auto obs = scene().observation(side);
  ParticleFilter f = make_filter();
  footing::bench::CpuTimer timer(state, kTargetMs, naive_ms(side), "naive");
  for (auto _ : state) {
    f.reset_gaussian(scene().truth, 0.5F, 0.2F);
    timer.start();
    const Status s = f.update(obs);
    timer.stop();
    benchmark::DoNotOptimize(s);
  }
  state.counters["cells"] = double(obs.size());
  state.counters["resamples"] = double(f.counts().resamples);
}

void BM_Predict(benchmark::State& state) {
  ParticleFilter f = make_filter();
  f.reset_gaussian(scene().truth, 0.5F, 0.2F);
  const OdometryIncrement u{0.25F, 0.0F, 0.05F};
  footing::bench::CpuTimer timer(state, kTargetMs, naive_ms(16), "naive");
  for (auto _ : state) {
    timer.start();
    f.predict(u);
    timer.stop();
  }
}

void BM_Resample(benchmark::State& state) {
  ParticleFilter f = make_filter();
  f.reset_gaussian(scene().truth, 0.5F, 0.2F);
  const auto obs = scene().observation(16);
  footing::bench::CpuTimer timer(state, kTargetMs, naive_ms(16), "naive");
  for (auto _ : state) {
    f.reset_gaussian(scene().truth, 0.5F, 0.2F);
    (void)f.update(obs);  // uneven weights, as resampling meets them
    timer.start();
    f.resample();
    timer.stop();
  }
}

void BM_Cycle(benchmark::State& state) {
  const int side = int(state.range(0));
  const auto obs = scene().observation(side);
  ParticleFilter f = make_filter();
  const OdometryIncrement u{0.25F, 0.0F, 0.05F};
  footing::bench::CpuTimer timer(state, kTargetMs, naive_ms(side), "naive");
  for (auto _ : state) {
    f.reset_gaussian(scene().truth, 0.5F, 0.2F);
    timer.start();
    f.predict(u);
    const Status s = f.update(obs);
    const LocalisationReport r = f.report();
    timer.stop();
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(r);
  }
  state.counters["cells"] = double(obs.size());
}

}  // namespace

BENCHMARK(BM_Naive)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Update)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Resample)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
