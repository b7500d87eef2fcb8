// Felzenszwalb with its smoothing, edge weights and sort split by rows over several
// threads (FelzenszwalbParams::threads): the labels must be those of one thread, for any
// thread count and whatever runs the tasks (in order, reversed, or on real threads).
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "footing/core/parallel.hpp"
#include "footing/segmentation/felzenszwalb.hpp"
#include "segment_checks.hpp"

using namespace footing;
using namespace footing::segmentation;
using namespace footing::segmentation::test;

namespace {

// Runs the tasks last first.
class ReversedRunner final : public ParallelRunner {
 public:
  [[nodiscard]] int concurrency() const noexcept override { return 1; }
  void run(int count, TaskRef task) noexcept override {
    ++runs;
    for (int i = count - 1; i >= 0; --i) task(i);
  }
  int runs = 0;
};

// Every task on a thread of its own, all at once (a test may allocate; the daemon's
// WorkerPool does not).
class ThreadPerTaskRunner final : public ParallelRunner {
 public:
  [[nodiscard]] int concurrency() const noexcept override { return 8; }
  void run(int count, TaskRef task) noexcept override {
    std::vector<std::thread> threads;
    for (int i = 0; i < count; ++i) threads.emplace_back([task, i] { task(i); });
    for (auto& t : threads) t.join();
  }
};

SegmentLabels run(const ImageRgb8& img, FelzenszwalbParams p, int threads, ParallelRunner* runner = nullptr) {
  p.threads = threads;
  FelzenszwalbSegmenter seg(img.width, img.height, threads, runner);
  auto labels = seg.make_labels();
  REQUIRE(seg.segment(img, p, labels));
  return labels;
}

// Large smooth regions (so segments cross the tasks' row boundaries) with noise, and small
// noisy blocks on the right half (so many edges have nearly equal weights: their order in
// the sort decides merges).
ImageRgb8 mixed(int w, int h, unsigned seed) {
  ImageRgb8 img = noisy_blocks(w, h, seed, 24, 6);
  const ImageRgb8 fine = noisy_blocks(w, h, seed + 100, 3, 30);
  for (int y = 0; y < h; ++y)
    for (int x = w / 2; x < w; ++x)
      for (int c = 0; c < 3; ++c) img.pixel(x, y)[c] = fine.pixel(x, y)[c];
  return img;
}

}  // namespace

TEST_CASE("threads give the one-thread labels for every thread count and runner") {
  ReversedRunner reversed;
  ThreadPerTaskRunner threaded;
  for (const auto& [w, h] : {std::pair{160, 120}, std::pair{97, 61}, std::pair{640, 480}}) {
    const ImageRgb8 img = mixed(w, h, static_cast<unsigned>(w));
    for (float sigma : {0.0F, 0.5F, 0.8F, 2.0F}) {
      const FelzenszwalbParams p{sigma, 300.0F, 20};
      const auto one = run(img, p, 1);
      REQUIRE(one.segment_count > 10);
      for (int threads = 2; threads <= kMaxBands; ++threads) {
        INFO(w << "x" << h << " sigma " << sigma << " threads " << threads);
        const auto serial = run(img, p, threads);
        CHECK(serial.segment_count == one.segment_count);
        CHECK(serial.label == one.label);
        CHECK(run(img, p, threads, &reversed).label == one.label);
        CHECK(run(img, p, threads, &threaded).label == one.label);
      }
    }
  }
  CHECK(reversed.runs > 0);
}

TEST_CASE("threads keep the labels at segment scale 0.5 and above 2^19 pixels") {
  ThreadPerTaskRunner threaded;
  FelzenszwalbParams half{0.8F, 300.0F, 50};
  half.scale = 0.5F;
  const ImageRgb8 img = mixed(200, 150, 5);
  CHECK(run(img, half, 3, &threaded).label == run(img, half, 1).label);
  // 1024 x 520 pixels: more than 2^19, so the sort uses 64-bit elements.
  const ImageRgb8 big = mixed(1024, 520, 9);
  const FelzenszwalbParams p{0.8F, 300.0F, 50};
  CHECK(run(big, p, 2, &threaded).label == run(big, p, 1).label);
}

TEST_CASE("more threads than rows, and one row, give the one-thread labels") {
  const ImageRgb8 img = noisy_blocks(40, 3, 2);
  CHECK(run(img, {0.8F, 300.0F, 5}, 8).label == run(img, {0.8F, 300.0F, 5}, 1).label);
  const ImageRgb8 row = noisy_blocks(40, 1, 3);
  CHECK(run(row, {0.8F, 300.0F, 5}, 4).label == run(row, {0.8F, 300.0F, 5}, 1).label);
}

TEST_CASE("threads outside 1..kMaxBands or above the segmenter's capacity are refused") {
  const ImageRgb8 img = noisy_blocks(32, 24, 1);
  FelzenszwalbSegmenter two(32, 24, 2);
  auto labels = two.make_labels();
  FelzenszwalbParams p{0.8F, 300.0F, 20};
  p.threads = 0;
  CHECK(two.segment(img, p, labels).error() == Error::invalid_argument);
  p.threads = kMaxBands + 1;
  CHECK(two.segment(img, p, labels).error() == Error::invalid_argument);
  p.threads = 3;
  CHECK(two.segment(img, p, labels).error() == Error::capacity_exceeded);
  p.threads = 2;
  CHECK(two.segment(img, p, labels));
}
