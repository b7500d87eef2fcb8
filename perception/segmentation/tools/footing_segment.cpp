// footing-segment: Felzenszwalb–Huttenlocher segmentation of one image.
//   footing-segment INPUT.png|INPUT.ppm --labels OUT.pgm [--sigma 0.8] [--k 300]
//                   [--min-size 50] [--overlay OUT.png] [--repeat N]
// Writes segment ids as a 16-bit PGM (docs/file-formats.md); --repeat N segments N times
// and prints "segment_ms median=... min=..." (segmentation only, not file I/O).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "footing/platform/image_io.hpp"
#include "footing/segmentation/felzenszwalb.hpp"

namespace {

constexpr const char* kUsage =
    "usage: footing-segment INPUT.png|INPUT.ppm --labels OUT.pgm [--sigma 0.8] [--k 300]\n"
    "                       [--min-size 50] [--overlay OUT.png] [--repeat N]\n"
    "Felzenszwalb-Huttenlocher colour segmentation (8-neighbour graph, reference semantics).\n"
    "  --labels OUT.pgm   segment ids, 16-bit binary PGM (P5, maxval 65535); an error if\n"
    "                     there are more than 65536 segments\n"
    "  --sigma S          Gaussian smoothing in pixels, 0..8 (default 0.8)\n"
    "  --k K              threshold scale in grey levels, > 0 (default 300)\n"
    "  --min-size N       smallest segment in pixels (default 50)\n"
    "  --overlay OUT.png  the image with segment boundaries drawn in red\n"
    "  --repeat N         segment N times and print 'segment_ms median=... min=...'\n"
    "Prints 'segments=<count> width=<w> height=<h>'.\n";

template <typename T>
std::optional<T> parse_number(std::string_view s) {
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "footing-segment: %s\n%s", msg.c_str(), kUsage);
  return 2;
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

}  // namespace

int main(int argc, char** argv) {
  std::string input, labels_path, overlay_path;
  footing::segmentation::FelzenszwalbParams params;
  int repeat = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::optional<std::string_view> {
      if (i + 1 >= argc) return std::nullopt;
      return std::string_view(argv[++i]);
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--labels" || a == "--overlay" || a == "--sigma" || a == "--k" ||
               a == "--min-size" || a == "--repeat") {
      const auto v = value();
      if (!v) return usage_error(std::string(a) + " needs a value");
      if (a == "--labels") {
        labels_path = *v;
      } else if (a == "--overlay") {
        overlay_path = *v;
      } else if (a == "--sigma" || a == "--k") {
        const auto f = parse_number<float>(*v);
        if (!f) return usage_error(std::string(a) + ": not a number: " + std::string(*v));
        (a == "--sigma" ? params.sigma : params.k) = *f;
      } else {
        const auto n = parse_number<int>(*v);
        if (!n || *n < 0) return usage_error(std::string(a) + ": not a count: " + std::string(*v));
        (a == "--min-size" ? params.min_size : repeat) = *n;
      }
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + std::string(a));
    } else if (input.empty()) {
      input = a;
    } else {
      return usage_error("more than one input image");
    }
  }
  if (input.empty()) return usage_error("no input image");
  if (labels_path.empty()) return usage_error("--labels OUT.pgm is required");
  if (!footing::segmentation::FelzenszwalbSegmenter::validate(params)) {
    return usage_error("--sigma must be in 0..8, --k > 0, --min-size >= 0");
  }

  auto image = footing::platform::read_image(input);
  if (!image) {
    std::fprintf(stderr, "footing-segment: %s\n", image.error().message.c_str());
    return 1;
  }
  footing::segmentation::FelzenszwalbSegmenter segmenter(image->width, image->height);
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
  std::printf("segments=%u width=%d height=%d\n", labels.segment_count, labels.width,
              labels.height);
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
