// footing-segment: Felzenszwalb–Huttenlocher segmentation of one image.
//   footing-segment INPUT.png|INPUT.ppm --labels OUT.pgm [--sigma 0.8] [--k 300]
//                   [--min-size 50] [--overlay OUT.png] [--repeat N]
// Writes segment ids as a 16-bit PGM (docs/file-formats.md); --repeat N segments N times
// and prints "segment_ms median=... min=..." (segmentation only, not file I/O).
#include <algorithm>
#include <chrono>
#include <cstdio>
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
  app.add_option("--threads", o.params.bands,
                 "1..8: segment that many bands of rows, one thread each, joined along their seams "
                 "(perception.segment_threads; 1 is the reference algorithm)")
      ->type_name("N")
      ->check(CLI::Range(1, footing::segmentation::kMaxBands))
      ->capture_default_str();
  app.add_option("--overlay", o.overlay_path, "the image with segment boundaries drawn in red")
      ->type_name("OUT.png");
  app.add_option("--repeat", o.repeat, "segment N times and print 'segment_ms median=... min=...'")
      ->type_name("N")
      ->check(CLI::NonNegativeNumber);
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
  footing::platform::WorkerPool pool(params.bands);
  footing::segmentation::FelzenszwalbSegmenter segmenter(image->width, image->height, params.bands, &pool);
  auto labels = segmenter.make_labels();

  std::vector<double> times_ms;
  const int runs = std::max(repeat, 1);
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto status = segmenter.segment(*image, params, labels);
    const auto t1 = std::chrono::steady_clock::now();
    if (!status) {
      std::fprintf(stderr, "footing-segment: %s: segmentation failed: %s\n", input.c_str(),
                   std::string(footing::to_string(status.error())).c_str());
      return 1;
    }
    times_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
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
  if (repeat > 0) {
    std::vector<double> sorted = times_ms;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.size() % 2 == 1
                              ? sorted[sorted.size() / 2]
                              : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
    std::printf("segment_ms median=%.3f min=%.3f\n", median, sorted.front());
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
