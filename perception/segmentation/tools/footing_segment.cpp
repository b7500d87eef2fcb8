// footing-segment: Felzenszwalb–Huttenlocher segmentation of one image.
//   footing-segment INPUT.png|INPUT.ppm --labels OUT.pgm [--sigma 0.8] [--k 300]
//                   [--min-size 50] [--overlay OUT.png] [--repeat N] [--threads N] [--bands N]
// Writes segment ids as a 16-bit PGM (docs/file-formats.md); --repeat N segments N times
// and prints "segment_ms median=... min=..." (segmentation only, not file I/O).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "footing/platform/image_io.hpp"
#include "footing/platform/worker_pool.hpp"
#include "footing/segmentation/felzenszwalb.hpp"
#include "footing/tool/run_tool.hpp"

namespace {

struct Options {
  std::string input, labels_path, overlay_path;
  footing::segmentation::FelzenszwalbParams params;
  int repeat = 0;
  bool paired = false;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("INPUT", o.input, "the image (PNG or binary PPM)")
      ->type_name("INPUT.png|INPUT.ppm")
      ->required();
  app.add_option("--labels", o.labels_path,
                 "segment ids, 16-bit binary PGM (P5, maxval 65535); an error if there are more than 65536 "
                 "segments")
      ->type_name("OUT.pgm")
      ->required();
  app.add_option("--sigma", o.params.sigma, "Gaussian smoothing in pixels, 0..8")
      ->type_name("S")
      ->capture_default_str();
  app.add_option("--k", o.params.k, "threshold scale in grey levels, > 0")
      ->type_name("K")
      ->capture_default_str();
  app.add_option("--min-size", o.params.min_size, "smallest segment in pixels")
      ->type_name("N")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--scale", o.params.scale,
                 "1, or 0.5: segment a half-size copy (k and min-size scaled to match), labels mapped back")
      ->type_name("1|0.5")
      ->capture_default_str();
  app.add_option("--threads", o.params.threads,
                 "1..8: smoothing, edge weights and the sort split by rows over N threads; the merges stay "
                 "on one (labels identical for every N)")
      ->type_name("N")
      ->check(CLI::Range(1, footing::segmentation::kMaxBands))
      ->capture_default_str();
  app.add_option("--bands", o.params.bands,
                 "1..8: segment N bands of rows independently, one thread each, joined along their seams "
                 "(approximate: the labels change with N; 1 is the reference algorithm; --threads is then "
                 "unused)")
      ->type_name("N")
      ->check(CLI::Range(1, footing::segmentation::kMaxBands))
      ->capture_default_str();
  app.add_option("--overlay", o.overlay_path, "the image with segment boundaries drawn in red")
      ->type_name("OUT.png");
  app.add_option("--repeat", o.repeat, "segment N times and print 'segment_ms median=... min=...'")
      ->type_name("N")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--paired-one-thread", o.paired,
               "with --repeat and --threads N > 1: each round also segments with one thread (the two in random "
               "order, back to back) and prints 'segment_ms_1t median=... min=...' and 'paired_1t_over_mt "
               "median=... labels=identical|DIFFER': a speed-up that other load on the machine moves less");
}

// Red where a pixel's right or lower neighbour is in another segment.
footing::ImageRgb8 make_overlay(const footing::ImageRgb8& image,
                                const footing::segmentation::SegmentLabels& labels) {
  footing::ImageRgb8 out = image;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t l = labels.at(x, y);
      const bool edge = (x + 1 < image.width && labels.at(x + 1, y) != l) ||
                        (y + 1 < image.height && labels.at(x, y + 1) != l);
      if (edge) {
        std::uint8_t* px = out.pixel(x, y);
        px[0] = 255;
        px[1] = 0;
        px[2] = 0;
      }
    }
  }
  return out;
}

int segment(const Options& o) {
  const std::string& input = o.input;
  const std::string& labels_path = o.labels_path;
  const std::string& overlay_path = o.overlay_path;
  const footing::segmentation::FelzenszwalbParams& params = o.params;
  const int repeat = o.repeat;
  if (!footing::segmentation::FelzenszwalbSegmenter::validate(params)) {
    throw footing::tool::UsageError("--sigma must be in 0..8, --k > 0, --min-size >= 0, --scale 1 or 0.5");
  }

  auto image = footing::platform::read_image(input);
  if (!image) {
    std::fprintf(stderr, "footing-segment: %s\n", image.error().message.c_str());
    return 1;
  }
  const int tasks = std::max(params.bands, params.threads);
  footing::platform::WorkerPool pool(tasks);
  footing::segmentation::FelzenszwalbSegmenter segmenter(image->width, image->height, tasks, &pool);
  auto labels = segmenter.make_labels();

  // Wall time of one segmentation into `into`, or a negative value after printing why it failed.
  auto timed = [&](const footing::segmentation::FelzenszwalbParams& p,
                   footing::segmentation::SegmentLabels& into) -> double {
    const auto t0 = std::chrono::steady_clock::now();
    const auto status = segmenter.segment(*image, p, into);
    const auto t1 = std::chrono::steady_clock::now();
    if (!status) {
      std::fprintf(stderr, "footing-segment: %s: segmentation failed: %s\n", input.c_str(),
                   std::string(footing::to_string(status.error())).c_str());
      return -1.0;
    }
    return std::chrono::duration<double, std::milli>(t1 - t0).count();
  };
  const bool paired = o.paired && repeat > 0 && params.threads > 1;
  footing::segmentation::FelzenszwalbParams one_thread = params;
  one_thread.threads = 1;
  auto labels_1t = segmenter.make_labels();
  std::vector<double> times_ms, times_1t_ms, ratios;
  bool same_labels = true;
  std::mt19937 order(1);
  const int runs = std::max(repeat, 1);
  for (int r = 0; r < runs; ++r) {
    double mt = 0.0;
    double st = 0.0;
    const bool one_first = paired && (order() & 1U) != 0U;
    if (one_first && (st = timed(one_thread, labels_1t)) < 0.0) return 1;
    if ((mt = timed(params, labels)) < 0.0) return 1;
    if (paired && !one_first && (st = timed(one_thread, labels_1t)) < 0.0) return 1;
    times_ms.push_back(mt);
    if (paired) {
      times_1t_ms.push_back(st);
      ratios.push_back(st / mt);
      same_labels = same_labels && labels_1t.label == labels.label;
    }
  }
  if (labels.segment_count > 65536U) {
    std::fprintf(stderr, "footing-segment: %s: %u segments do not fit a 16-bit PGM (max 65536)\n",
                 labels_path.c_str(), labels.segment_count);
    return 1;
  }
  footing::platform::ImageU16 pgm;
  pgm.width = labels.width;
  pgm.height = labels.height;
  pgm.data.resize(labels.label.size());
  std::transform(labels.label.begin(), labels.label.end(), pgm.data.begin(),
                 [](std::uint32_t l) { return static_cast<std::uint16_t>(l); });
  if (auto w = footing::platform::write_pgm16(labels_path, pgm); !w) {
    std::fprintf(stderr, "footing-segment: %s\n", w.error().message.c_str());
    return 1;
  }
  if (!overlay_path.empty()) {
    if (auto w = footing::platform::write_png(overlay_path, make_overlay(*image, labels)); !w) {
      std::fprintf(stderr, "footing-segment: %s\n", w.error().message.c_str());
      return 1;
    }
  }
  std::printf("segments=%u width=%d height=%d\n", labels.segment_count, labels.width, labels.height);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  if (repeat > 0) {
    std::printf("segment_ms median=%.3f min=%.3f\n", median(times_ms),
                *std::min_element(times_ms.begin(), times_ms.end()));
  }
  if (paired) {
    std::printf("segment_ms_1t median=%.3f min=%.3f\n", median(times_1t_ms),
                *std::min_element(times_1t_ms.begin(), times_1t_ms.end()));
    std::printf("paired_1t_over_mt median=%.3f labels=%s\n", median(ratios), same_labels ? "identical" : "DIFFER");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-segment",
      "Felzenszwalb-Huttenlocher colour segmentation (8-neighbour graph, reference semantics) of one image. "
      "Prints 'segments=<count> width=<w> height=<h>'.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return segment(o); });
}
