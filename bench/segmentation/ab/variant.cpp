// One build of the segmenter under test, compiled with -Dfooting=footing_<NAME> and
// -DVARIANT=<NAME> so that two revisions link into one program (ab_main.cpp).
#include <algorithm>
#include <cstdint>
#include <ctime>

#include "footing/segmentation/felzenszwalb.hpp"

#define FOOTING_AB_CAT2(a, b) a##b
#define FOOTING_AB_CAT(a, b) FOOTING_AB_CAT2(a, b)

namespace {
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}
}  // namespace

// Segments the RGB8 image (w x h, packed rows) once; returns the thread CPU time in ms and
// an FNV-1a hash of the labels (equal hashes: equal labels).
extern "C" double FOOTING_AB_CAT(VARIANT, _segment)(const std::uint8_t* rgb, int w, int h, float sigma,
                                                   std::uint64_t* hash) {
  static footing::segmentation::FelzenszwalbSegmenter seg(w, h);
  static auto labels = seg.make_labels();
  static footing::ImageRgb8 img;
  if (img.width != w || img.height != h) {
    img.resize(w, h);
    std::copy(rgb, rgb + 3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h), img.data.data());
  }
  const double t0 = thread_cpu_ms();
  (void)seg.segment(img, {sigma, 300.0F, 50}, labels);
  const double ms = thread_cpu_ms() - t0;
  std::uint64_t x = 1469598103934665603ULL;
  for (auto l : labels.label) x = (x ^ l) * 1099511628211ULL;
  *hash = x;
  return ms;
}
