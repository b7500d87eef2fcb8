// bench_obstacles: the ground and the per-point features of perception/obstacles (issue 15)
// on one core (thread CPU time), on a synthetic sweep of ~25,000 returns made here
// (tests/perception_obstacles/synthetic_sweep.hpp: flat ground with 1 cm range noise, a
// rock, a post and a wall as solid boxes, tall grass and a bush as porous ones).
//
//   LeastSquaresAll  the baseline: one least-squares plane through every point, then the
//                    points labelled against it (no RANSAC, no seed)
//   Ground/1         GroundEstimator::estimate with the previous sweep's plane as the seed
//                    (the steady state: two noise realisations alternate)   target 1 ms
//   Ground/0         the same with reset() before each sweep: full RANSAC   target 1 ms
//   Ground/2         seeded, with local planes on 1 m patches               target 1 ms
//   Features/0       PointFeatures::compute on the obstacle points, boxes as voxel blocks
//                                                                           target 4 ms
//   Features/1       the same for every point (all_points)
//   Features/2       obstacle points with the paper's exact boxes (BoxSearch::exact)
//   Classify/0       ObstacleClassifier::classify_sweep (rbf SVM) on the obstacle points'
//                    features, the features already computed
//   Classify/1       the same with a linear SVM
//   Classify/2       features and rbf classification together               target 4 ms
//
// The classifiers are trained here with LIBSVM (perception/obstacles/tools) on the other
// sweep's obstacle points (truth soft/hard from the fixture), on 001's realistic vector
// without the two ground-plane positions (f1..f19, f22, f23; docs/obstacles.md); the
// environment variable FOOTING_OBSTACLE_MODEL=FILE.fobs (a footing-train-obstacles model,
// e.g. trained on the bench's scenarios, of either kernel) replaces the rbf one of
// Classify/0 and /2, so the cost is that model's (its support vectors; its accuracy on
// this fixture, which is not the simulator and has no colour, says little). Counters: sv (support vectors), accuracy / recall_soft /
// recall_hard of the timed sweep's obstacle points against the fixture's truth.
//
// Every benchmark reports ms (per sweep), vs_lsq = its time / LeastSquaresAll's (measured at
// start-up of the same run: the machine is shared, ratios are what compare), budget = its
// time / its target. The ground benchmarks also score the labels against the sweep's truth:
// ground_kept = true ground returns labelled ground, obstacle_rejected = obstacle returns
// labelled obstacle, obstacle_rejected_above = the same for obstacle returns more than
// twice the band above the ground (those within the band are ground by definition), and
// the same three for the baseline (lsq_*). The 4 ms target of the issue is features and
// classification: Classify/2.
#include <benchmark/benchmark.h>

#include "footing/bench/cpu_timer.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include <Eigen/Eigenvalues>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include "feature_table.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "footing/obstacles/obstacle_classifier.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/obstacles/point_features.hpp"
#include "svm_training.hpp"
#include "synthetic_sweep.hpp"

using namespace footing;
using namespace footing::obstacles;
using footing::test::SweepTruth;

namespace {

using footing::bench::thread_cpu_ms;

struct Fixture {
  std::vector<footing::test::Sweep> sweeps;
  Fixture() {
    auto spec = footing::test::obstacle_scene();
    for (std::uint32_t s = 0; s < 2; ++s) {
      spec.seed = 11 + s;
      sweeps.push_back(footing::test::make_sweep(spec));
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

struct Score {
  double ground_kept = 0, obstacle_rejected = 0, obstacle_rejected_above = 0;
};

Score score(const footing::test::Sweep& s, std::span<const GroundLabel> labels, float band_m) {
  std::size_t g = 0, gk = 0, o = 0, orj = 0, oa = 0, oar = 0;
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    if (s.truth[i] == SweepTruth::ground) {
      ++g;
      gk += labels[i] == GroundLabel::ground ? 1U : 0U;
      continue;
    }
    const bool rejected = labels[i] == GroundLabel::obstacle;
    ++o;
    orj += rejected ? 1U : 0U;
    if (s.cloud.z_m[i] > 2.0F * band_m) {
      ++oa;
      oar += rejected ? 1U : 0U;
    }
  }
  return {double(gk) / double(g), double(orj) / double(o), double(oar) / double(oa)};
}

// The baseline: least squares through every point (obstacles pull it up), then labels.
void least_squares_all(const PointCloud& c, float band_m, std::vector<GroundLabel>& labels) {
  double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto x = static_cast<double>(c.x_m[i]), y = static_cast<double>(c.y_m[i]), z = static_cast<double>(c.z_m[i]);
    n += 1; sx += x; sy += y; sz += z;
    sxx += x * x; sxy += x * y; sxz += x * z; syy += y * y; syz += y * z; szz += z * z;
  }
  const Eigen::Vector3d m(sx / n, sy / n, sz / n);
  Eigen::Matrix3d cov;
  cov << sxx / n - m.x() * m.x(), sxy / n - m.x() * m.y(), sxz / n - m.x() * m.z(),
      sxy / n - m.x() * m.y(), syy / n - m.y() * m.y(), syz / n - m.y() * m.z(),
      sxz / n - m.x() * m.z(), syz / n - m.y() * m.z(), szz / n - m.z() * m.z();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Eigen::Vector3f normal = eig.eigenvectors().col(0).cast<float>();
  if (normal.z() < 0.0F) normal = -normal;
  const float d = -normal.dot(m.cast<float>());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const float h = normal.x() * c.x_m[i] + normal.y() * c.y_m[i] + normal.z() * c.z_m[i] + d;
    labels[i] = std::fabs(h) <= band_m ? GroundLabel::ground : GroundLabel::obstacle;
  }
}

struct Reference {
  double ms = 0;
  Score score;
};

const Reference& lsq() {
  static const Reference r = [] {
    Reference out;
    const auto& s = fixture().sweeps[0];
    std::vector<GroundLabel> labels(s.cloud.size());
    std::vector<double> t;
    for (int i = 0; i < 21; ++i) {
      const double t0 = thread_cpu_ms();
      least_squares_all(s.cloud, GroundConfig{}.inlier_band_m, labels);
      benchmark::DoNotOptimize(labels.data());
      t.push_back(thread_cpu_ms() - t0);
    }
    std::sort(t.begin(), t.end());
    out.ms = t[t.size() / 2];
    out.score = score(s, labels, GroundConfig{}.inlier_band_m);
    return out;
  }();
  return r;
}

// ms, vs_lsq, lsq_ms and budget from the thread CPU time inside the loop body.
struct Timer : footing::bench::CpuTimer {
  Timer(benchmark::State& s, double budget_ms) : CpuTimer(s, budget_ms, lsq().ms, "lsq") {}
};

void report(benchmark::State& state, const Score& s) {
  state.counters["ground_kept"] = s.ground_kept;
  state.counters["obstacle_rejected"] = s.obstacle_rejected;
  state.counters["obstacle_rejected_above"] = s.obstacle_rejected_above;
  state.counters["lsq_ground_kept"] = lsq().score.ground_kept;
  state.counters["lsq_obstacle_rejected"] = lsq().score.obstacle_rejected;
  state.counters["lsq_obstacle_rejected_above"] = lsq().score.obstacle_rejected_above;
}

void BM_LeastSquaresAll(benchmark::State& state) {
  const auto& f = fixture();
  std::vector<GroundLabel> labels(f.sweeps[0].cloud.size());
  Timer t{state, 0.0};
  for (auto _ : state) {
    t.start();
    least_squares_all(f.sweeps[0].cloud, GroundConfig{}.inlier_band_m, labels);
    benchmark::DoNotOptimize(labels.data());
    t.stop();
  }
  report(state, score(f.sweeps[0], labels, GroundConfig{}.inlier_band_m));
  state.counters["points"] = double(f.sweeps[0].cloud.size());
}

void BM_Ground(benchmark::State& state) {
  const auto& f = fixture();
  const bool seeded = state.range(0) != 0;
  GroundConfig config;
  config.local.enabled = state.range(0) == 2;
  GroundEstimator g(config);
  (void)g.estimate(f.sweeps[1].cloud);  // the previous sweep
  Timer t{state, 1.0};
  std::size_t i = 0, failures = 0, from_seed = 0;
  double iterations = 0;
  Score last;
  for (auto _ : state) {
    const auto& s = f.sweeps[i % 2];
    if (!seeded) g.reset();
    t.start();
    const auto fit = g.estimate(s.cloud);
    t.stop();
    if (!fit) {
      ++failures;
    } else {
      from_seed += fit->from_seed ? 1U : 0U;
      iterations += double(fit->iterations);
    }
    if (i < 2) last = score(s, g.labels(), g.config().inlier_band_m);
    ++i;
  }
  report(state, last);
  state.counters["refused"] = double(failures);
  state.counters["from_seed"] = double(from_seed) / double(std::max<std::size_t>(i, 1));
  state.counters["ransac_iterations"] = iterations / double(std::max<std::size_t>(i, 1));
  state.SetLabel(state.range(0) == 2 ? "seeded, local planes (1 m patches)"
                 : seeded            ? "seeded from the previous sweep"
                                     : "full RANSAC every sweep");
}

void BM_Features(benchmark::State& state) {
  const auto& f = fixture();
  FeatureConfig fc;
  fc.all_points = state.range(0) == 1;
  if (state.range(0) == 2) fc.box_search = BoxSearch::exact;
  GroundEstimator g[2] = {GroundEstimator(GroundConfig{}), GroundEstimator(GroundConfig{})};
  FeatureInput in[2];
  for (std::size_t k = 0; k < 2; ++k) {
    const auto fit = g[k].estimate(f.sweeps[k].cloud);
    if (!fit) {
      state.SkipWithError("no ground");
      return;
    }
    in[k].cloud = &f.sweeps[k].cloud;
    in[k].ground = g[k].labels();
    in[k].height_m = g[k].height_m();
    in[k].plane = fit->plane;
  }
  PointFeatures features(fc);
  Timer t{state, 4.0};
  std::size_t i = 0;
  FeatureSummary summary;
  for (auto _ : state) {
    t.start();
    const auto s = features.compute(in[i % 2]);
    t.stop();
    if (s) summary = *s;
    ++i;
  }
  state.counters["featured"] = double(summary.featured);
  state.counters["points"] = double(summary.points);
  state.counters["box_truncated"] = double(summary.box_truncated);
  state.counters["voxels"] = double(summary.voxels);
  state.SetLabel(state.range(0) == 0 ? "obstacle points, voxel blocks"
                 : state.range(0) == 1 ? "every point, voxel blocks"
                                       : "obstacle points, exact boxes");
}

// Both sweeps' ground and features (obstacle points, voxel blocks), once.
struct Featured {
  GroundEstimator g[2] = {GroundEstimator(GroundConfig{}), GroundEstimator(GroundConfig{})};
  FeatureInput in[2];
  std::unique_ptr<PointFeatures> features[2];
  bool ok = true;
  Featured() {
    const auto& f = fixture();
    for (std::size_t k = 0; k < 2; ++k) {
      const auto fit = g[k].estimate(f.sweeps[k].cloud);
      if (!fit) {
        ok = false;
        return;
      }
      in[k].cloud = &f.sweeps[k].cloud;
      in[k].ground = g[k].labels();
      in[k].height_m = g[k].height_m();
      in[k].plane = fit->plane;
      features[k] = std::make_unique<PointFeatures>(FeatureConfig{});
      ok = ok && features[k]->compute(in[k]).has_value();
    }
  }
};

const Featured& featured() {
  static const Featured f;
  return f;
}

// An SVM trained with LIBSVM on sweep 1's obstacle points; or FOOTING_OBSTACLE_MODEL's.
std::optional<ObstacleModel> model(KernelKind kernel) {
  if (const char* file = std::getenv("FOOTING_OBSTACLE_MODEL"); file != nullptr && kernel == KernelKind::rbf) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto m = decode_obstacle_model(bytes);
    if (!m) return std::nullopt;
    return *m;
  }
  const auto& fx = featured();
  const auto& sweep = fixture().sweeps[1];
  tools::FeatureTable table;
  table.scenarios = {"synthetic"};
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    if (fx.in[1].ground[i] != GroundLabel::obstacle || sweep.truth[i] == SweepTruth::ground) continue;
    tools::FeatureRow r;
    r.kind = sweep.truth[i] == SweepTruth::hard ? ObstacleKind::hard : ObstacleKind::soft;
    for (std::size_t f = 1; f <= kFeatureCount; ++f) r.f[f - 1] = fx.features[1]->feature(static_cast<Feature>(f))[i];
    table.rows.push_back(r);
  }
  tools::TrainingOptions o;
  o.features = *tools::parse_feature_list("f1,f2,f3,f4,f5,f6,f7,f8,f9,f10,f11,f12,f13,f14,f15,f16,f17,f18,f19,f22,f23");
  o.kernel = kernel;
  o.costs = {kernel == KernelKind::rbf ? 10.0 : 1.0};
  o.folds = 0;
  tools::TrainingReport report;
  auto m = tools::train_obstacle_model(table, {}, o, report);
  if (!m) return std::nullopt;
  return *m;
}

void BM_Classify(benchmark::State& state) {
  const auto& fx = featured();
  const auto& f = fixture();
  const KernelKind kernel = state.range(0) == 1 ? KernelKind::linear : KernelKind::rbf;
  const auto m = fx.ok ? model(kernel) : std::nullopt;
  if (!m) {
    state.SkipWithError("no model (training failed or FOOTING_OBSTACLE_MODEL unreadable)");
    return;
  }
  auto classifier = ObstacleClassifier::create(*m);
  if (!classifier) {
    state.SkipWithError("model refused");
    return;
  }
  const auto& sweep = f.sweeps[0];
  std::vector<ObstacleKind> kind(sweep.cloud.size());
  std::vector<float> margin(sweep.cloud.size());
  PointFeatures features(FeatureConfig{});
  const bool with_features = state.range(0) == 2;
  Timer t{state, with_features ? 4.0 : 0.0};
  ClassificationSummary summary;
  for (auto _ : state) {
    t.start();
    if (with_features) (void)features.compute(fx.in[0]);
    const auto s = classifier->classify_sweep(with_features ? features : *fx.features[0], fx.in[0].ground, kind, margin);
    t.stop();
    if (s) summary = *s;
  }
  std::size_t n[3] = {}, right[3] = {};
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    if (fx.in[0].ground[i] != GroundLabel::obstacle || sweep.truth[i] == SweepTruth::ground) continue;
    const std::size_t k = sweep.truth[i] == SweepTruth::hard ? 2 : 1;
    ++n[k];
    right[k] += static_cast<std::size_t>(kind[i]) == k ? 1U : 0U;
  }
  state.counters["classified"] = double(summary.classified);
  state.counters["sv"] = double(classifier->sv_count());
  state.counters["accuracy"] = double(right[1] + right[2]) / double(std::max<std::size_t>(n[1] + n[2], 1));
  state.counters["recall_soft"] = double(right[1]) / double(std::max<std::size_t>(n[1], 1));
  state.counters["recall_hard"] = double(right[2]) / double(std::max<std::size_t>(n[2], 1));
  const bool from_file = state.range(0) != 1 && std::getenv("FOOTING_OBSTACLE_MODEL") != nullptr;
  std::string label = state.range(0) == 1 ? "linear SVM" : with_features ? "features + rbf SVM" : "rbf SVM";
  if (from_file) {
    label = std::string(with_features ? "features + " : "") + "FOOTING_OBSTACLE_MODEL (" +
            (m->kernel == KernelKind::rbf ? "rbf" : "linear") + ")";
  }
  state.SetLabel(label);
}

}  // namespace

BENCHMARK(BM_LeastSquaresAll)->Unit(benchmark::kMillisecond)->MinTime(0.3);
BENCHMARK(BM_Ground)->Arg(1)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Features)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Classify)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK_MAIN();
