// bench_object_clusters: the Euclidean clustering and the per-object features of perception/objects
// (issue 19) on one core (thread CPU time), on the synthetic sweeps of the obstacle
// benchmark (tests/perception_obstacles/synthetic_sweep.hpp: ~25,000 returns, flat ground
// with 1 cm range noise, a rock, a post and a wall as solid boxes, tall grass and a bush as
// porous ones), the ground labelled by obstacles::GroundEstimator (default configuration).
// Two sweeps (two noise realisations) alternate.
//
//   BruteForce        the baseline: the same region growing with a linear scan of every
//                     selected point per grown point, O(n^2), on the obstacle points
//   Cluster/0/0       EuclideanClusterer, kd_tree (nanoflann), obstacle points  target 1 ms
//   Cluster/1/0       the same with cell_grid                                   target 1 ms
//   Cluster/0/1, /1/1 every point of the sweep selected (a worst case: ~25,000 points)
//   Centroid          the features' baseline: one pass over each cluster's members
//                     summing x and y (the least any per-object feature must read)
//   Features          ObjectFeatureExtractor::compute for every cluster of the sweep, with
//                     the ground plane and per-point soft/hard kinds (the fixture's truth)
//                                                                   target 0.05 ms per object
//
// Counters: ms (per sweep), vs_brute = ms / BruteForce's ms (measured once at start-up of
// the same run: the machine is shared, ratios are what compare), budget = ms / target,
// selected, clusters, tree_heap_bytes (nanoflann's node pool per sweep). Features: ms per
// sweep, ms_per_object, vs_centroid = its time / Centroid's, budget per object.
#include <benchmark/benchmark.h>

#include "footing/bench/cpu_timer.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include "footing/objects/euclidean_clusters.hpp"
#include "footing/objects/object_features.hpp"
#include "synthetic_sweep.hpp"

using namespace footing;
using namespace footing::objects;
using footing::test::SweepTruth;

namespace {

using footing::bench::thread_cpu_ms;

struct LabelledSweep {
  footing::test::Sweep sweep;
  std::vector<obstacles::GroundLabel> obstacle;  // the ground estimator's labels
  std::vector<obstacles::GroundLabel> every;     // every point labelled obstacle
  std::vector<obstacles::ObstacleKind> kind;     // the fixture's truth as soft/hard
  obstacles::Plane plane;
  std::size_t obstacle_points = 0;
};

struct Fixture {
  std::vector<LabelledSweep> sweeps;
  Fixture() {
    auto spec = footing::test::obstacle_scene();
    obstacles::GroundEstimator ground(obstacles::GroundConfig{});
    for (std::uint32_t s = 0; s < 2; ++s) {
      spec.seed = 11 + s;
      LabelledSweep l;
      l.sweep = footing::test::make_sweep(spec);
      const auto fit = ground.estimate(l.sweep.cloud);
      if (fit) l.plane = fit->plane;
      l.obstacle.assign(ground.labels().begin(), ground.labels().end());
      l.every.assign(l.sweep.cloud.size(), obstacles::GroundLabel::obstacle);
      for (const SweepTruth t : l.sweep.truth)
        l.kind.push_back(t == SweepTruth::soft   ? obstacles::ObstacleKind::soft
                         : t == SweepTruth::hard ? obstacles::ObstacleKind::hard
                                                 : obstacles::ObstacleKind::ground);
      l.obstacle_points = static_cast<std::size_t>(
          std::count(l.obstacle.begin(), l.obstacle.end(), obstacles::GroundLabel::obstacle));
      sweeps.push_back(std::move(l));
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// The baseline: region growing in input order, each grown point's neighbours found by a
// scan of every selected point. Returns the clusters found (every size kept).
std::size_t brute_force(const PointCloud& c, std::span<const obstacles::GroundLabel> labels, float radius_m,
                        std::vector<std::uint32_t>& sel, std::vector<std::uint8_t>& visited,
                        std::vector<std::uint32_t>& queue) {
  sel.clear();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (labels[i] == obstacles::GroundLabel::obstacle) sel.push_back(static_cast<std::uint32_t>(i));
  visited.assign(sel.size(), 0);
  queue.clear();
  const float r2 = radius_m * radius_m;
  std::size_t clusters = 0;
  for (std::size_t s = 0; s < sel.size(); ++s) {
    if (visited[s] != 0) continue;
    ++clusters;
    std::size_t head = queue.size();
    visited[s] = 1;
    queue.push_back(static_cast<std::uint32_t>(s));
    while (head < queue.size()) {
      const std::uint32_t p = sel[queue[head++]];
      for (std::size_t k = 0; k < sel.size(); ++k) {
        if (visited[k] != 0) continue;
        const std::uint32_t q = sel[k];
        const float dx = c.x_m[p] - c.x_m[q], dy = c.y_m[p] - c.y_m[q], dz = c.z_m[p] - c.z_m[q];
        if (dx * dx + dy * dy + dz * dz < r2) {
          visited[k] = 1;
          queue.push_back(static_cast<std::uint32_t>(k));
        }
      }
    }
  }
  return clusters;
}

struct Reference {
  double ms = 0;
  std::size_t clusters = 0;
};

template <class F>
double median_ms(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const double t0 = thread_cpu_ms();
    f();
    t.push_back(thread_cpu_ms() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

const Reference& brute() {
  static const Reference r = [] {
    Reference out;
    const auto& s = fixture().sweeps[0];
    std::vector<std::uint32_t> sel, queue;
    std::vector<std::uint8_t> visited;
    sel.reserve(s.sweep.cloud.size());
    queue.reserve(s.sweep.cloud.size());
    out.ms = median_ms(5, [&] {
      out.clusters = brute_force(s.sweep.cloud, s.obstacle, ClusterConfig{}.radius_m, sel, visited, queue);
      benchmark::DoNotOptimize(queue.data());
    });
    return out;
  }();
  return r;
}

void BM_BruteForce(benchmark::State& state) {
  const auto& f = fixture();
  std::vector<std::uint32_t> sel, queue;
  std::vector<std::uint8_t> visited;
  double total = 0;
  std::size_t clusters = 0;
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    clusters = brute_force(f.sweeps[0].sweep.cloud, f.sweeps[0].obstacle, ClusterConfig{}.radius_m, sel,
                           visited, queue);
    benchmark::DoNotOptimize(queue.data());
    total += thread_cpu_ms() - t0;
  }
  state.counters["ms"] = total / double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["selected"] = double(f.sweeps[0].obstacle_points);
  state.counters["clusters_any_size"] = double(clusters);
}

void BM_Cluster(benchmark::State& state) {
  const auto& f = fixture();
  ClusterConfig cfg;
  cfg.search = state.range(0) == 0 ? ClusterSearch::kd_tree : ClusterSearch::cell_grid;
  const bool every = state.range(1) != 0;
  EuclideanClusterer clusterer(cfg);
  double total = 0;
  std::size_t i = 0;
  ClusterSummary last;
  for (auto _ : state) {
    const auto& s = f.sweeps[i++ % f.sweeps.size()];
    const double t0 = thread_cpu_ms();
    const auto r = clusterer.cluster(s.sweep.cloud, every ? s.every : s.obstacle);
    benchmark::DoNotOptimize(clusterer.members().data());
    total += thread_cpu_ms() - t0;
    if (!r) {
      state.SkipWithError("cluster() failed");
      return;
    }
    last = *r;
  }
  const double per = total / double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["ms"] = per;
  state.counters["vs_brute"] = per / brute().ms;
  state.counters["brute_ms"] = brute().ms;
  state.counters["budget"] = per / 1.0;
  state.counters["selected"] = double(last.selected);
  state.counters["clusters"] = double(last.clusters);
  state.counters["small"] = double(last.small_clusters);
  state.counters["tree_heap_bytes"] = double(last.tree_heap_bytes);
  state.counters["cells"] = double(last.cells);
  state.counters["pair_tests"] = double(last.pair_tests);
  state.counters["radius_hits"] = double(last.radius_hits);
}

// Every sweep's clusters (kd_tree, defaults), computed once.
struct Clustered {
  std::vector<std::vector<std::uint32_t>> members;  // per sweep, every cluster's members
  std::vector<std::vector<Cluster>> clusters;
};

const Clustered& clustered() {
  static const Clustered c = [] {
    Clustered out;
    EuclideanClusterer clusterer(ClusterConfig{});
    for (const auto& s : fixture().sweeps) {
      (void)clusterer.cluster(s.sweep.cloud, s.obstacle);
      out.members.emplace_back(clusterer.members().begin(), clusterer.members().end());
      out.clusters.emplace_back(clusterer.clusters().begin(), clusterer.clusters().end());
    }
    return out;
  }();
  return c;
}

double centroid_pass(const PointCloud& cloud, std::span<const std::uint32_t> members) {
  double sx = 0, sy = 0;
  for (const std::uint32_t i : members) {
    sx += double(cloud.x_m[i]);
    sy += double(cloud.y_m[i]);
  }
  return sx + sy;
}

double centroid_ms_per_sweep() {
  static const double ms = [] {
    const auto& s = fixture().sweeps[0];
    const auto& c = clustered();
    return median_ms(201, [&] {
      double acc = 0;
      for (const Cluster& k : c.clusters[0])
        acc += centroid_pass(s.sweep.cloud, std::span(c.members[0]).subspan(k.first, k.count));
      benchmark::DoNotOptimize(acc);
    });
  }();
  return ms;
}

void BM_Centroid(benchmark::State& state) {
  const auto& f = fixture();
  const auto& c = clustered();
  double total = 0;
  std::size_t objects = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.sweeps.size();
    const double t0 = thread_cpu_ms();
    double acc = 0;
    for (const Cluster& cl : c.clusters[k])
      acc += centroid_pass(f.sweeps[k].sweep.cloud, std::span(c.members[k]).subspan(cl.first, cl.count));
    benchmark::DoNotOptimize(acc);
    total += thread_cpu_ms() - t0;
    objects += c.clusters[k].size();
  }
  state.counters["ms"] = total / double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["ms_per_object"] = total / double(std::max<std::size_t>(objects, 1));
}

void BM_Features(benchmark::State& state) {
  const auto& f = fixture();
  const auto& c = clustered();
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  double total = 0;
  std::size_t objects = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.sweeps.size();
    const auto& s = f.sweeps[k];
    const double t0 = thread_cpu_ms();
    float acc = 0;
    for (const Cluster& cl : c.clusters[k]) {
      ObjectFeatureInput in{&s.sweep.cloud, std::span(c.members[k]).subspan(cl.first, cl.count)};
      in.ground = &s.plane;
      in.kind = s.kind;
      const auto r = fx.compute(in);
      if (r) acc += r->box.length_m;
    }
    benchmark::DoNotOptimize(acc);
    total += thread_cpu_ms() - t0;
    objects += c.clusters[k].size();
  }
  const double per_sweep = total / double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  const double per_object = total / double(std::max<std::size_t>(objects, 1));
  state.counters["ms"] = per_sweep;
  state.counters["ms_per_object"] = per_object;
  state.counters["objects"] = double(c.clusters[0].size());
  state.counters["vs_centroid"] = per_sweep / centroid_ms_per_sweep();
  state.counters["budget"] = per_object / 0.05;
}

}  // namespace

BENCHMARK(BM_BruteForce)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Cluster)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);
BENCHMARK(BM_Centroid)->Unit(benchmark::kMicrosecond)->MinTime(0.3);
BENCHMARK(BM_Features)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK_MAIN();
