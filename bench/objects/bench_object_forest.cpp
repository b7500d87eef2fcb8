// bench_object_forest: the object classifier's random forest (perception/objects, issue 19) on
// one core (thread CPU time), per object, for the paper's tree counts.
//
//   NearestMean      the baseline: the nearest class mean (squared distance over the same
//                    features), the cheapest classifier of a feature vector
//   Forest/T         RandomForest::predict with T = 10, 100, 200 trees     target 0.05 ms
//
// The forests are grown here, without sklearn, on a seeded synthetic table (6 classes x
// 8 Gaussian features; the same class means as tests/perception_objects/synthetic_objects.py)
// by random splits: each node a random feature at a random value between its rows' minimum
// and maximum, until its rows are of one class (as extremely randomised trees grow), so
// their depth and paths are those of trees fitted to such a table. FOOTING_OBJECT_FOREST=
// FILE.ftrf (a footing_train_objects.py forest of 8 features) replaces Forest/100's forest.
// The objects classified are the table's rows, in turn.
//
// Counters: us (per object), vs_nearest_mean = its time / NearestMean's (measured at
// start-up of the same run: the machine is shared, ratios are what compare), budget = its
// time / 0.05 ms (the target for features and classification together: the
// features are not in this figure), nodes, depth, accuracy on the table's rows (the
// synthetic forests' training rows: it says the forest is wired right, not how good it is).
#include <benchmark/benchmark.h>

#include "footing/bench/cpu_timer.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "footing/objects/random_forest.hpp"

using namespace footing;
using namespace footing::objects;

namespace {

constexpr std::size_t kFeatures = 8;
constexpr std::size_t kRowsPerClass = 500;
constexpr double kTargetUs = 50.0;

double thread_cpu_us() { return 1e3 * footing::bench::thread_cpu_ms(); }

// mean, sd per feature (height_m, width_m, depth_m, points, intensity_mean, intensity_std,
// linearity, planarity) for post, trunk, bush, bench, wall, rock.
constexpr double kStats[6][kFeatures][2] = {
    {{1.2, 0.4},
     {0.10, 0.04},
     {0.10, 0.04},
     {60, 25},
     {0.60, 0.10},
     {0.08, 0.03},
     {0.85, 0.08},
     {0.10, 0.06}},
    {{1.6, 0.5},
     {0.35, 0.12},
     {0.35, 0.12},
     {150, 60},
     {0.40, 0.10},
     {0.12, 0.04},
     {0.70, 0.10},
     {0.20, 0.08}},
    {{0.9, 0.3},
     {1.00, 0.35},
     {0.90, 0.30},
     {300, 120},
     {0.30, 0.08},
     {0.25, 0.06},
     {0.25, 0.10},
     {0.25, 0.10}},
    {{0.8, 0.1},
     {1.60, 0.25},
     {0.55, 0.10},
     {250, 80},
     {0.50, 0.12},
     {0.15, 0.05},
     {0.45, 0.12},
     {0.45, 0.12}},
    {{1.3, 0.5},
     {3.00, 1.20},
     {0.25, 0.10},
     {500, 200},
     {0.55, 0.12},
     {0.10, 0.04},
     {0.30, 0.12},
     {0.80, 0.08}},
    {{0.4, 0.15},
     {0.60, 0.25},
     {0.55, 0.22},
     {120, 50},
     {0.45, 0.10},
     {0.12, 0.04},
     {0.30, 0.10},
     {0.30, 0.10}},
};

struct Table {
  std::vector<float> x;        // rows x kFeatures
  std::vector<std::size_t> y;  // 0..5 (post..rock)
  std::size_t rows() const { return y.size(); }
};

const Table& table() {
  static const Table t = [] {
    Table out;
    std::mt19937 rng(19);
    for (std::size_t c = 0; c < 6; ++c) {
      for (std::size_t r = 0; r < kRowsPerClass; ++r) {
        for (std::size_t j = 0; j < kFeatures; ++j) {
          std::normal_distribution<double> g(kStats[c][j][0], kStats[c][j][1]);
          out.x.push_back(static_cast<float>(std::max(0.0, g(rng))));
        }
        out.y.push_back(c);
      }
    }
    // Shuffle the rows so that consecutive objects take different paths.
    std::vector<std::size_t> order(out.rows());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    Table s;
    for (const std::size_t i : order) {
      s.x.insert(s.x.end(), out.x.begin() + static_cast<long>(i * kFeatures),
                 out.x.begin() + static_cast<long>((i + 1) * kFeatures));
      s.y.push_back(out.y[i]);
    }
    return s;
  }();
  return t;
}

// Grows one tree on a bootstrap sample of the table by random splits.
void grow(ForestTree& tree, std::uint32_t node, std::vector<std::size_t>& rows, std::size_t begin,
          std::size_t end, std::mt19937& rng, int depth) {
  const Table& t = table();
  std::array<double, 6> count{};
  for (std::size_t i = begin; i < end; ++i) count[t.y[rows[i]]] += 1.0;
  std::size_t classes_present = 0;
  for (const double c : count) classes_present += c > 0 ? 1U : 0U;
  const auto make_leaf = [&] {
    tree.nodes[node] =
        ForestNode{kLeafFeature, 0.0F, static_cast<std::uint32_t>(tree.leaf_probability.size() / 6), 0};
    for (const double c : count) tree.leaf_probability.push_back(static_cast<float>(c / double(end - begin)));
  };
  if (classes_present <= 1 || end - begin < 2 || depth >= 40) return make_leaf();
  // Extremely randomised trees: 3 (about sqrt(8)) random (feature, threshold) candidates,
  // the one of least Gini impurity kept.
  std::uint16_t best_f = 0;
  float best_t = 0.0F;
  double best_gini = 2.0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const auto f =
        static_cast<std::uint16_t>(std::uniform_int_distribution<std::size_t>(0, kFeatures - 1)(rng));
    float lo = t.x[rows[begin] * kFeatures + f], hi = lo;
    for (std::size_t i = begin; i < end; ++i) {
      lo = std::min(lo, t.x[rows[i] * kFeatures + f]);
      hi = std::max(hi, t.x[rows[i] * kFeatures + f]);
    }
    if (!(lo < hi)) continue;
    const float threshold = std::uniform_real_distribution<float>(lo, hi)(rng);
    std::array<double, 6> left{}, right{};
    for (std::size_t i = begin; i < end; ++i) {
      (t.x[rows[i] * kFeatures + f] <= threshold ? left : right)[t.y[rows[i]]] += 1.0;
    }
    const auto impurity = [](const std::array<double, 6>& c, double& n) {
      n = 0.0;
      for (const double v : c) n += v;
      double g = 1.0;
      for (const double v : c) g -= (v / std::max(n, 1.0)) * (v / std::max(n, 1.0));
      return g;
    };
    double nl = 0.0, nr = 0.0;
    const double gl = impurity(left, nl), gr = impurity(right, nr);
    if (nl == 0.0 || nr == 0.0) continue;
    const double gini = (nl * gl + nr * gr) / (nl + nr);
    if (gini < best_gini) best_gini = gini, best_f = f, best_t = threshold;
  }
  if (best_gini > 1.0) return make_leaf();
  const auto mid = static_cast<std::size_t>(
      std::partition(rows.begin() + static_cast<long>(begin), rows.begin() + static_cast<long>(end),
                     [&](std::size_t r) { return t.x[r * kFeatures + best_f] <= best_t; }) -
      rows.begin());
  const auto left = static_cast<std::uint32_t>(tree.nodes.size());
  tree.nodes.emplace_back();
  grow(tree, left, rows, begin, mid, rng, depth + 1);
  const auto right = static_cast<std::uint32_t>(tree.nodes.size());
  tree.nodes.emplace_back();
  grow(tree, right, rows, mid, end, rng, depth + 1);
  tree.nodes[node] = ForestNode{best_f, best_t, left, right};
}

ForestModel synthetic_forest(std::size_t trees) {
  ForestModel m;
  m.feature_names = {"height_m",       "width_m",       "depth_m",   "points",
                     "intensity_mean", "intensity_std", "linearity", "planarity"};
  m.classes = {ObjectClass::post,  ObjectClass::trunk, ObjectClass::bush,
               ObjectClass::bench, ObjectClass::wall,  ObjectClass::rock};
  std::mt19937 rng(static_cast<std::uint32_t>(trees));
  const std::size_t n = table().rows();
  for (std::size_t k = 0; k < trees; ++k) {
    std::vector<std::size_t> rows(n);
    for (auto& r : rows) r = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    ForestTree t;
    t.nodes.emplace_back();
    grow(t, 0, rows, 0, n, rng, 0);
    m.trees.push_back(std::move(t));
  }
  return m;
}

RandomForest make_forest(std::size_t trees) {
  if (trees == 100) {
    if (const char* path = std::getenv("FOOTING_OBJECT_FOREST")) {
      std::ifstream f(path, std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                            std::istreambuf_iterator<char>());
      auto forest = RandomForest::load(bytes);
      if (!forest) {
        std::fprintf(stderr, "bench_object_forest: %s: %s\n", path, forest.error().message.c_str());
        std::exit(1);
      }
      return std::move(*forest);
    }
  }
  auto forest = RandomForest::create(synthetic_forest(trees));
  if (!forest) {
    std::fprintf(stderr, "bench_object_forest: synthetic forest: %s\n", forest.error().message.c_str());
    std::exit(1);
  }
  return std::move(*forest);
}

struct NearestMean {
  std::array<std::array<float, kFeatures>, 6> mean{};
  std::array<float, kFeatures> inv_sd{};
  std::size_t classify(std::span<const float> x) const noexcept {
    std::size_t best = 0;
    float best_d = 3.4e38F;
    for (std::size_t c = 0; c < 6; ++c) {
      float d = 0.0F;
      for (std::size_t j = 0; j < kFeatures; ++j) {
        const float e = (x[j] - mean[c][j]) * inv_sd[j];
        d += e * e;
      }
      if (d < best_d) best_d = d, best = c;
    }
    return best;
  }
};

NearestMean nearest_mean() {
  NearestMean m;
  for (std::size_t c = 0; c < 6; ++c) {
    for (std::size_t j = 0; j < kFeatures; ++j) m.mean[c][j] = static_cast<float>(kStats[c][j][0]);
  }
  for (std::size_t j = 0; j < kFeatures; ++j) {
    double sd = 0.0;
    for (std::size_t c = 0; c < 6; ++c) sd += kStats[c][j][1] / 6.0;
    m.inv_sd[j] = static_cast<float>(1.0 / sd);
  }
  return m;
}

// One pass of NearestMean over the table in batches of 64, as the benchmarks time the forest.
double nearest_mean_pass_us(const NearestMean& m, std::size_t& right) {
  const Table& t = table();
  double total = 0.0;
  for (std::size_t r = 0; r < t.rows(); r += 64) {
    const double t0 = thread_cpu_us();
    for (std::size_t i = r; i < std::min(r + 64, t.rows()); ++i) {
      const std::size_t c = m.classify(std::span(t.x).subspan(i * kFeatures, kFeatures));
      benchmark::DoNotOptimize(c);
      right += c == t.y[i] ? 1U : 0U;
    }
    total += thread_cpu_us() - t0;
  }
  return total / double(t.rows());
}

double nearest_mean_us() {
  static const double us = [] {
    const NearestMean m = nearest_mean();
    std::vector<double> runs;
    std::size_t right = 0;
    for (int k = 0; k < 21; ++k) runs.push_back(nearest_mean_pass_us(m, right));
    std::sort(runs.begin(), runs.end());
    return runs[runs.size() / 2];
  }();
  return us;
}

void BM_NearestMean(benchmark::State& state) {
  const NearestMean m = nearest_mean();
  std::size_t right = 0, passes = 0;
  double total = 0;
  for (auto _ : state) {
    total += nearest_mean_pass_us(m, right);
    ++passes;
  }
  const double us = total / double(std::max<std::size_t>(passes, 1));
  state.counters["us"] = us;
  state.counters["vs_nearest_mean"] = us / nearest_mean_us();
  state.counters["accuracy"] = double(right) / double(std::max<std::size_t>(passes, 1) * table().rows());
}

void BM_Forest(benchmark::State& state) {
  const Table& t = table();
  const RandomForest forest = make_forest(static_cast<std::size_t>(state.range(0)));
  if (forest.feature_count() != kFeatures) {
    state.SkipWithError("the forest does not have the bench's 8 features");
    return;
  }
  std::size_t r = 0, right = 0, n = 0;
  // Timed per batch of the table's rows: the clock costs more than a 10-tree walk.
  double total = 0;
  for (auto _ : state) {
    const double t0 = thread_cpu_us();
    for (std::size_t i = 0; i < 64; ++i) {
      const auto p = forest.predict(std::span(t.x).subspan(r * kFeatures, kFeatures));
      benchmark::DoNotOptimize(p);
      right += p && static_cast<std::size_t>(p->label) == t.y[r] + 1 ? 1U : 0U;
      ++n;
      r = (r + 1) % t.rows();
    }
    total += thread_cpu_us() - t0;
  }
  const double us = total / double(std::max<std::size_t>(n, 1));
  state.counters["us"] = us;
  state.counters["vs_nearest_mean"] = us / nearest_mean_us();
  state.counters["budget"] = us / kTargetUs;
  state.counters["nodes"] = double(forest.node_count());
  state.counters["depth"] = double(forest.max_depth());
  state.counters["accuracy"] = double(right) / double(std::max<std::size_t>(n, 1));
}

}  // namespace

BENCHMARK(BM_NearestMean)->MinTime(0.2);
BENCHMARK(BM_Forest)->Arg(10)->Arg(100)->Arg(200)->MinTime(0.5);
BENCHMARK_MAIN();
