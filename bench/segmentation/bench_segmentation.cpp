// bench_segmentation: Felzenszwalb on a 640x480 photo, batch Algorithm 1 (image + 25,000
// points) and one streaming scan-line update (1081 points).
//
// Every benchmark also reports vs_baseline = its time / the time of a plain comparison-sort
// Felzenszwalb (the structure of the authors' program: float edges, std::sort, union by
// rank) on the same image, measured at start-up of the same run, and budget = its time /
// its target (10 ms, 15 ms, 1 ms on one core here). These counters use the thread's CPU
// time, like the targets (one core): on the shared machine wall time also counts the
// time other processes hold the core.
//
// Image: FOOTING_BENCH_IMAGE or scikit-image's astronaut.png when installed (scaled to
// cover 640x480, centre-cropped), else a synthetic image of noisy blocks.
#include <benchmark/benchmark.h>

#include "footing/bench/cpu_timer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "footing/core/laser_scan.hpp"
#include "footing/intensity/train.hpp"
#include "footing/pipeline/batch.hpp"
#include "footing/pipeline/intensity_classifier.hpp"
#include "footing/pipeline/streaming.hpp"
#include "footing/platform/image_io.hpp"

using namespace footing;

namespace {

constexpr int kW = 640, kH = 480;

ImageRgb8 bench_image() {
  const char* env = std::getenv("FOOTING_BENCH_IMAGE");
  const std::string path = env ? env : "/usr/lib/python3/dist-packages/skimage/data/astronaut.png";
  ImageRgb8 out;
  out.resize(kW, kH);
  if (auto img = platform::read_image(path)) {
    const double s = std::max(double(kW) / img->width, double(kH) / img->height);
    const double ox = (img->width * s - kW) / 2, oy = (img->height * s - kH) / 2;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const int sx = std::min(img->width - 1, int((x + ox) / s));
        const int sy = std::min(img->height - 1, int((y + oy) / s));
        std::copy_n(img->pixel(sx, sy), 3, out.pixel(x, y));
      }
    return out;
  }
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> c(0, 255), j(-12, 12);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (int k = 0; k < 3; ++k)
        out.pixel(x, y)[k] = std::uint8_t(std::clamp(((x / 40) * 53 + (y / 30) * 97 + k * 71) % 256 + j(rng), 0, 255));
  return out;
}

// The baseline: Felzenszwalb as the authors' program does it.
std::size_t reference_felzenszwalb(const ImageRgb8& img, float sigma, float k, int min_size) {
  const int w = img.width, h = img.height;
  const int len = int(std::ceil(sigma * 4.0F)) + 1;
  std::vector<float> mask(static_cast<std::size_t>(len));
  float sum = 0;
  for (int i = 0; i < len; ++i) {
    mask[std::size_t(i)] = std::exp(-0.5F * (float(i) / sigma) * (float(i) / sigma));
    sum += i == 0 ? mask[0] : 2 * mask[std::size_t(i)];
  }
  for (auto& m : mask) m /= sum;
  std::vector<float> ch[3], tmp(std::size_t(w * h));
  for (int c = 0; c < 3; ++c) {
    ch[c].resize(std::size_t(w * h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float v = mask[0] * img.pixel(x, y)[c];
        for (int i = 1; i < len; ++i)
          v += mask[std::size_t(i)] * (img.pixel(std::max(x - i, 0), y)[c] + img.pixel(std::min(x + i, w - 1), y)[c]);
        tmp[std::size_t(y * w + x)] = v;
      }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float v = mask[0] * tmp[std::size_t(y * w + x)];
        for (int i = 1; i < len; ++i)
          v += mask[std::size_t(i)] * (tmp[std::size_t(std::max(y - i, 0) * w + x)] + tmp[std::size_t(std::min(y + i, h - 1) * w + x)]);
        ch[c][std::size_t(y * w + x)] = v;
      }
  }
  struct Edge {
    float w;
    int a, b;
  };
  std::vector<Edge> edges;
  edges.reserve(std::size_t(w * h * 4));
  auto diff = [&](int a, int b) {
    float s = 0;
    for (int c = 0; c < 3; ++c) {
      const float d = ch[c][std::size_t(a)] - ch[c][std::size_t(b)];
      s += d * d;
    }
    return std::sqrt(s);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int p = y * w + x;
      if (x < w - 1) edges.push_back({diff(p, p + 1), p, p + 1});
      if (y < h - 1) edges.push_back({diff(p, p + w), p, p + w});
      if (x < w - 1 && y < h - 1) edges.push_back({diff(p, p + w + 1), p, p + w + 1});
      if (x < w - 1 && y > 0) edges.push_back({diff(p, p - w + 1), p, p - w + 1});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.w < b.w; });
  const auto n = std::size_t(w * h);
  std::vector<int> parent(n), rank(n, 0), size(n, 1);
  std::vector<float> thr(n, k);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    int y = x;
    while (y != parent[std::size_t(y)]) y = parent[std::size_t(y)];
    parent[std::size_t(x)] = y;
    return y;
  };
  auto join = [&](int a, int b) {
    if (rank[std::size_t(a)] > rank[std::size_t(b)]) std::swap(a, b);
    parent[std::size_t(a)] = b;
    size[std::size_t(b)] += size[std::size_t(a)];
    if (rank[std::size_t(a)] == rank[std::size_t(b)]) ++rank[std::size_t(b)];
    return b;
  };
  std::size_t count = n;
  for (const auto& e : edges) {
    const int a = find(e.a), b = find(e.b);
    if (a != b && e.w <= thr[std::size_t(a)] && e.w <= thr[std::size_t(b)]) {
      const int c = join(a, b);
      thr[std::size_t(c)] = e.w + k / float(size[std::size_t(c)]);
      --count;
    }
  }
  for (const auto& e : edges) {
    const int a = find(e.a), b = find(e.b);
    if (a != b && (size[std::size_t(a)] < min_size || size[std::size_t(b)] < min_size)) {
      join(a, b);
      --count;
    }
  }
  return count;
}

const ImageRgb8& image() {
  static const ImageRgb8 img = bench_image();
  return img;
}

// The comparison-sort Felzenszwalb's time: the median of 5 runs.
double reference_ms() {
  static const double ms = footing::bench::median_cpu_ms(
      5, [] { benchmark::DoNotOptimize(reference_felzenszwalb(image(), 0.8F, 300.0F, 50)); });
  return ms;
}

// ms, vs_baseline, baseline_ms and budget from the thread CPU time inside the loop body.
struct Timer : footing::bench::CpuTimer {
  Timer(benchmark::State& s, double budget_ms) : CpuTimer(s, budget_ms, reference_ms(), "baseline") {}
};

geometry::CameraModel bench_camera() {
  geometry::CameraIntrinsics in;
  in.width_px = kW;
  in.height_px = kH;
  in.fx_px = in.fy_px = 525.0;
  in.cx_px = 319.5;
  in.cy_px = 239.5;
  in.distortion = {-0.2, 0.05, 0.0, 0.0, 0.0};
  return geometry::CameraModel::create(in).value();
}

// 50 scan lines x 500 steps of points spread over the image at 2..4 m (robot frame =
// camera frame); intensity from the pixel's green channel so segments differ.
PointCloud bench_sweep(int lines, int steps, int first_line = 0) {
  const auto cam = bench_camera();
  PointCloud c;
  c.reserve(std::size_t(lines * steps));
  for (int l = first_line; l < first_line + lines; ++l)
    for (int s = 0; s < steps; ++s) {
      const float u = (float(s) + 0.5F) * kW / float(steps), v = (float(l % 50) + 0.5F) * kH / 50.0F;
      const float depth = 2.0F + 2.0F * v / kH;
      const Eigen::Vector3f p = cam.unproject({u, v}) * depth;
      Point pt;
      pt.x_m = p.x();
      pt.y_m = p.y();
      pt.z_m = p.z();
      pt.range_m = p.norm();
      pt.intensity = 500.0F + 10.0F * float(image().pixel(int(u), int(v))[1]);
      pt.scan_index = std::uint32_t(l);
      pt.step_index = std::uint16_t(s);
      c.push_back(pt);
    }
  return c;
}

const intensity::Classifier& classifier() {
  static const intensity::Classifier c = [] {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> range(1.5F, 5.0F);
    const float means[4] = {1200.0F, 2000.0F, 2800.0F, 3600.0F};
    std::vector<float> r, in;
    std::vector<std::uint16_t> m;
    for (std::uint16_t k = 0; k < 4; ++k) {
      std::normal_distribution<float> d(means[k], 250.0F);
      for (int i = 0; i < 20000; ++i) {
        r.push_back(range(rng));
        in.push_back(d(rng));
        m.push_back(k);
      }
    }
    const std::vector<std::string> names = {"grass", "sand", "concrete", "metal"};
    intensity::TrainingOptions opt;
    opt.bin_m = 0.05;
    opt.min_per_bin = 200;
    return intensity::Classifier(intensity::train({r, in, m, names}, opt).value());
  }();
  return c;
}

void BM_Felzenszwalb(benchmark::State& state) {
  segmentation::FelzenszwalbSegmenter seg(kW, kH);
  auto labels = seg.make_labels();
  Timer t{state, 10.0};
  for (auto _ : state) {
    t.start();
    benchmark::DoNotOptimize(seg.segment(image(), {0.8F, 300.0F, 50}, labels));
    t.stop();
  }
  state.counters["segments"] = labels.segment_count;
}

void BM_ReferenceFelzenszwalb(benchmark::State& state) {
  Timer t{state, 10.0};
  for (auto _ : state) {
    t.start();
    benchmark::DoNotOptimize(reference_felzenszwalb(image(), 0.8F, 300.0F, 50));
    t.stop();
  }
}

void BM_BatchColor(benchmark::State& state) {
  pipeline::BatchConfig cfg;
  cfg.max_points = 25000;
  cfg.grid = {64, 512};
  const PointCloud sweep = bench_sweep(50, 500);
  pipeline::BatchTerrainClassifier batch(bench_camera(), cfg);
  pipeline::IntensitySegmentClassifier adapter(classifier(), intensity::Method::likelihood);
  Timer t{state, 15.0};
  for (auto _ : state) {
    t.start();
    benchmark::DoNotOptimize(batch.run(image(), sweep, Eigen::Isometry3f::Identity(), adapter));
    t.stop();
  }
  state.counters["points"] = double(sweep.size());
}

void BM_StreamingLine(benchmark::State& state) {
  pipeline::StreamingConfig cfg;
  cfg.max_points_per_image = 1 << 20;
  pipeline::StreamingTerrainClassifier stream(bench_camera(), cfg);
  pipeline::IntensitySegmentClassifier adapter(classifier(), intensity::Method::likelihood);
  std::vector<PointCloud> lines;
  for (int l = 0; l < 50; ++l)
    lines.push_back(bench_sweep(1, static_cast<int>(footing::kUtm30lxStepCount), l));
  if (!stream.on_image(image())) state.SkipWithError("on_image failed");
  Timer t{state, 1.0};
  std::size_t i = 0;
  for (auto _ : state) {
    if (i > 0 && i % 400 == 0) {  // a new image every 10 s of scans (not timed)
      state.PauseTiming();
      (void)stream.on_image(image());
      state.ResumeTiming();
    }
    t.start();
    benchmark::DoNotOptimize(stream.on_scan_line(lines[i % lines.size()], Eigen::Isometry3f::Identity(), adapter));
    t.stop();
    ++i;
  }
}

}  // namespace

BENCHMARK(BM_ReferenceFelzenszwalb)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Felzenszwalb)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_BatchColor)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_StreamingLine)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK_MAIN();
