// Intensity model benchmarks. Every time is also reported as a ratio against a baseline
// measured in the same run (a trivial pass over the same data) and against its target:
//   classify: 25,000 points within 1 ms on one core;  train: 4 x 3M readings within 30 s.
// Accuracy benchmarks (one iteration) report which classifier wins on synthetic segments
// and how the likelihood margin threshold trades coverage for accuracy.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <ctime>

#include "footing/intensity/classifier.hpp"
#include "footing/intensity/train.hpp"
#include "synthetic.hpp"

using namespace footing::intensity;
using namespace footing::intensity::tools;

namespace {

constexpr std::size_t kPoints = 25000;

// Thread CPU time in seconds: the targets are "on one core", and the machine is shared,
// so wall time would charge us for other processes.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
constexpr std::size_t kSegmentSize = 20;

const std::vector<std::string>& names() {
  static const std::vector<std::string> n(kSyntheticMaterials.begin(), kSyntheticMaterials.end());
  return n;
}

const IntensityModel& model() {
  static const IntensityModel m = [] {
    const SyntheticReadings r = make_synthetic(400000, 1, 7);
    return train(TrainingInput{r.range_m, r.intensity, r.material, names()}, TrainingOptions{}).value();
  }();
  return m;
}

// Test readings: segments of kSegmentSize of one material, drawn with another seed.
const SyntheticReadings& test_points() {
  static const SyntheticReadings r = make_synthetic(kPoints / 4, kSegmentSize, 99);
  return r;
}

// Trivial pass over the same data: the floor any per-point work sits on.
double trivial_ns_per_point() {
  static const double ns = [] {
    const auto& t = test_points();
    double best = 1e300;
    for (int rep = 0; rep < 200; ++rep) {
      const double a = cpu_now();
      float s = 0.0F;
      for (std::size_t i = 0; i < t.range_m.size(); ++i) s += t.range_m[i] * 0.01F + t.intensity[i];
      benchmark::DoNotOptimize(s);
      best = std::min(best, (cpu_now() - a) * 1e9);
    }
    return best / static_cast<double>(t.range_m.size());
  }();
  return ns;
}

void BM_TrivialPass(benchmark::State& state) {
  const auto& t = test_points();
  for (auto _ : state) {
    float s = 0.0F;
    for (std::size_t i = 0; i < t.range_m.size(); ++i) s += t.range_m[i] * 0.01F + t.intensity[i];
    benchmark::DoNotOptimize(s);
  }
  state.counters["points"] = static_cast<double>(t.range_m.size());
}
BENCHMARK(BM_TrivialPass);

void report_classify(benchmark::State& state, double seconds_per_iteration) {
  const double ns_point = seconds_per_iteration * 1e9 / static_cast<double>(kPoints);
  state.counters["ns_per_point"] = ns_point;
  state.counters["x_trivial_pass"] = ns_point / trivial_ns_per_point();
  state.counters["x_1ms_target"] = seconds_per_iteration / 1e-3;  // <= 1 meets the target
}

void BM_ClassifyPoints(benchmark::State& state) {
  const auto method = static_cast<Method>(state.range(0));
  const Classifier c(model());
  const auto& t = test_points();
  std::vector<PointLabel> out(t.range_m.size());
  double total = 0.0;
  for (auto _ : state) {
    const double a = cpu_now();
    c.classify_points(t.range_m, t.intensity, method, out);
    benchmark::DoNotOptimize(out.data());
    total += cpu_now() - a;
  }
  state.SetLabel(std::string(to_string(method)));
  report_classify(state, total / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_ClassifyPoints)->Arg(static_cast<int>(Method::simple))->Arg(static_cast<int>(Method::probability));

void BM_ClassifySegments(benchmark::State& state) {
  const auto method = static_cast<Method>(state.range(0));
  const Classifier c(model());
  const auto& t = test_points();
  const std::span<const float> r(t.range_m), x(t.intensity);
  double total = 0.0;
  for (auto _ : state) {
    const double a = cpu_now();
    for (std::size_t s = 0; s + kSegmentSize <= r.size(); s += kSegmentSize) {
      benchmark::DoNotOptimize(c.classify_segment(r.subspan(s, kSegmentSize), x.subspan(s, kSegmentSize), method));
    }
    total += cpu_now() - a;
  }
  state.SetLabel(std::string(to_string(method)) + ", segments of " + std::to_string(kSegmentSize));
  report_classify(state, total / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_ClassifySegments)
    ->Arg(static_cast<int>(Method::majority))
    ->Arg(static_cast<int>(Method::probability_vote))
    ->Arg(static_cast<int>(Method::likelihood));

// Training on the paper's collection size. Generation is outside the timed region.
void BM_Train(benchmark::State& state) {
  const auto per = static_cast<std::size_t>(state.range(0));
  const SyntheticReadings r = make_synthetic(per, 1, 3);
  double seconds = 0.0;
  for (auto _ : state) {
    const double a = cpu_now();
    auto m = train(TrainingInput{r.range_m, r.intensity, r.material, names()}, TrainingOptions{});
    seconds += cpu_now() - a;
    benchmark::DoNotOptimize(m);
  }
  seconds /= static_cast<double>(state.iterations());
  const double readings = static_cast<double>(r.range_m.size());
  state.counters["readings"] = readings;
  state.counters["seconds"] = seconds;
  state.counters["ns_per_reading"] = seconds * 1e9 / readings;
  state.counters["x_trivial_pass"] = (seconds * 1e9 / readings) / trivial_ns_per_point();
  // The target is 30 s for 12M readings; scaled linearly for smaller runs.
  state.counters["x_30s_target"] = seconds / (30.0 * readings / 12e6);
}
BENCHMARK(BM_Train)->Arg(3000000)->Iterations(1)->Unit(benchmark::kSecond);

// Accuracy of every method on 20-point segments (the per-point methods are per point).
// Likelihood at threshold 0, so that it never abstains and all methods answer for every
// segment; BM_LikelihoodThreshold shows what the threshold buys.
void BM_Accuracy(benchmark::State& state) {
  ClassifierOptions never_abstain;
  never_abstain.min_likelihood_margin_nats = 0.0;
  const Classifier c(model(), never_abstain);
  const SyntheticReadings t = make_synthetic(20000, kSegmentSize, 1234);
  const std::span<const float> r(t.range_m), x(t.intensity);
  for (auto _ : state) {
    for (const Method m : {Method::simple, Method::probability}) {
      std::size_t ok = 0;
      for (std::size_t i = 0; i < r.size(); ++i) ok += c.classify_point(r[i], x[i], m).material == t.material[i];
      state.counters["point_" + std::string(to_string(m))] = static_cast<double>(ok) / static_cast<double>(r.size());
    }
    for (const Method m : {Method::majority, Method::probability_vote, Method::likelihood}) {
      std::size_t ok = 0, n = 0;
      for (std::size_t s = 0; s + kSegmentSize <= r.size(); s += kSegmentSize, ++n) {
        ok += c.classify_segment(r.subspan(s, kSegmentSize), x.subspan(s, kSegmentSize), m).material == t.material[s];
      }
      state.counters["seg_" + std::string(to_string(m))] = static_cast<double>(ok) / static_cast<double>(n);
    }
  }
}
BENCHMARK(BM_Accuracy)->Iterations(1)->Unit(benchmark::kMillisecond);

// Likelihood margin threshold: fraction of segments labelled and accuracy among them.
void BM_LikelihoodThreshold(benchmark::State& state) {
  ClassifierOptions o;
  o.min_likelihood_margin_nats = static_cast<double>(state.range(0));
  const Classifier c(model(), o);
  const SyntheticReadings t = make_synthetic(20000, kSegmentSize, 4321);
  const std::span<const float> r(t.range_m), x(t.intensity);
  for (auto _ : state) {
    std::size_t ok = 0, labelled = 0, n = 0;
    for (std::size_t s = 0; s + kSegmentSize <= r.size(); s += kSegmentSize, ++n) {
      const auto l = c.classify_segment(r.subspan(s, kSegmentSize), x.subspan(s, kSegmentSize), Method::likelihood);
      if (l.material < 0) continue;
      ++labelled;
      ok += l.material == t.material[s];
    }
    state.counters["coverage"] = static_cast<double>(labelled) / static_cast<double>(n);
    state.counters["accuracy_labelled"] = labelled ? static_cast<double>(ok) / static_cast<double>(labelled) : 0.0;
    state.counters["accuracy_all"] = static_cast<double>(ok) / static_cast<double>(n);
  }
}
BENCHMARK(BM_LikelihoodThreshold)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(5)->Arg(8)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
