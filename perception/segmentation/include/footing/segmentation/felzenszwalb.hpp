// Felzenszwalb–Huttenlocher graph segmentation of an RGB8 image ("Efficient Graph-Based
// Image Segmentation", IJCV 2004), with the semantics of the authors' reference program:
//   * each channel is smoothed by a normalised Gaussian of ceil(4*sigma)+1 taps per side,
//     borders clamped;
//   * an 8-neighbour grid graph, each edge once, weighted by the Euclidean distance between
//     the smoothed RGB values (0..255 per channel);
//   * edges in ascending weight; components A, B merge when w <= Int(A) + k/|A| and
//     w <= Int(B) + k/|B|; the merged component's Int is w;
//   * then one pass over the same edge order joins any pair where a side has < min_size
//     pixels.
// Speed: the edges are ordered by a stable two-pass (MSD) radix sort on a 21-bit key that
// orders like the weight with a relative precision of 2^-16 (the top bits of its float;
// coarser keys, e.g. 1/4096 grey level, change the result: the greedy merge is chaotic),
// so edges with equal keys keep their generation order (row-major pixels; right, down,
// down-right, up-right) and the output is deterministic. Merge tests use the quantised
// weight; docs/segmentation.md gives the agreement with scikit-image that this buys and
// the measured costs.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/parallel.hpp"

namespace footing::segmentation {

struct FelzenszwalbParams {
  float sigma = 0.8F;  // Gaussian standard deviation in pixels, 0 <= sigma <= kMaxSigma
  float k = 300.0F;    // scale of the threshold function k/|C| (grey levels), > 0
  int min_size = 50;   // pixels; components smaller than this are joined to a neighbour
  // 1, or 0.5: segment a 2x2-box-averaged copy of the image (odd sizes: the last row and
  // column are their own box) with k and min_size times scale^2, so a region of the same
  // size in the full image meets the same threshold, and give each pixel the label of its
  // box. About a quarter of the work; docs/segmentation.md has what it costs the labels.
  float scale = 1.0F;
  // 1..kMaxBands: segment this many bands of rows independently (on the segmenter's
  // ParallelRunner, one task per band) and join them along their seams with the same
  // criterion, then the min_size pass. 1 is the reference algorithm; the labels depend on
  // the band count, never on the runner. docs/segmentation.md has the agreement and speed.
  int bands = 1;
  // 1..kMaxBands: run the steps that decide no merge (smoothing, edge weights, the radix
  // sort) as this many tasks of rows on the segmenter's ParallelRunner; the merges stay on
  // the caller's thread. The labels are identical for every thread count (and runner).
  // Ignored when bands > 1 (bands run one task per band).
  int threads = 1;
};

// Segment id per pixel, row-major; ids are 0..segment_count-1, numbered in the order in
// which their first pixel appears in a row-major scan.
struct SegmentLabels {
  int width = 0;
  int height = 0;
  std::uint32_t segment_count = 0;
  std::vector<std::uint32_t> label;  // width*height used; capacity fixed at construction

  [[nodiscard]] std::uint32_t at(int x, int y) const noexcept {
    return label[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
};

inline constexpr float kMaxSigma = 8.0F;
inline constexpr int kMaxBands = 8;

namespace detail {
struct GaussianKernel;
struct UnionFindNode {
  std::int32_t up;  // >= 0: the parent pixel; < 0: a root, of -up pixels
  float threshold;  // at roots: Int(C) + k/|C|
};
}  // namespace detail

class FelzenszwalbSegmenter {
 public:
  // Allocates every work buffer for images up to max_width x max_height (about 56 bytes
  // per pixel up to 2^19 pixels, about 104 above; 12 more with max_tasks > 1) and up to
  // max_tasks bands or threads (1..kMaxBands; params.bands and params.threads above it are
  // refused). The tasks run on `runner` (not owned; it must outlive the segmenter), or one
  // after the other on the caller's thread when it is null. Not real-time: call at start-up.
  FelzenszwalbSegmenter(int max_width, int max_height, int max_tasks = 1, ParallelRunner* runner = nullptr);

  // invalid_argument when sigma, k, min_size or scale are outside their documented ranges.
  [[nodiscard]] static Status validate(const FelzenszwalbParams& params) noexcept;

  // Segments `image` into `out` (whose label vector must have capacity for the image:
  // use make_labels()). Never allocates, never throws. O(pixels) time.
  // invalid_argument for bad params or an empty image; capacity_exceeded when the image
  // is larger than the construction size or `out` is too small.
  Status segment(const ImageRgb8& image, const FelzenszwalbParams& params, SegmentLabels& out) noexcept;

  // Labels with capacity for this segmenter's largest image. Allocates.
  [[nodiscard]] SegmentLabels make_labels() const;

  [[nodiscard]] int max_width() const noexcept { return max_width_; }
  [[nodiscard]] int max_height() const noexcept { return max_height_; }

 private:
  Status segment_full(const ImageRgb8& image, const FelzenszwalbParams& params, SegmentLabels& out) noexcept;
  Status segment_bands(const ImageRgb8& image, const FelzenszwalbParams& params, SegmentLabels& out) noexcept;
  std::size_t sort_and_merge_on_tasks(const ImageRgb8& image, const FelzenszwalbParams& params, int tasks,
                                      const detail::GaussianKernel& kernel) noexcept;

  int max_width_;
  int max_height_;
  int max_tasks_;
  ParallelRunner* runner_;  // null: the tasks run one after the other
  std::vector<float> tmp_;                 // horizontal pass, one plane
  std::vector<float> smooth_;              // three planes R, G, B
  std::vector<std::uint32_t> row_quanta_;  // one image row of quanta per direction
  std::vector<std::uint32_t> quanta_;      // edge quanta in code order; narrow: sorted edges
  std::vector<std::uint32_t> histogram_;   // digit counts of the two radix passes
  // Sort buffers: 32-bit elements when edge codes fit 21 bits, else 64-bit.
  std::vector<std::uint32_t> narrow_scratch_;  // also the rejected edges
  std::vector<std::uint64_t> wide_scratch_, wide_sorted_;
  std::vector<detail::UnionFindNode> node_;  // one per pixel
  // Bands or threads (max_tasks > 1 only): three planes of the horizontal pass and a row
  // buffer per task; per task a row of quanta and the radix histograms; bands: the seam edges as
  // (quantum << 32 | code) and the seams' rejected edges; each band's rejected count.
  std::vector<float> band_tmp_;
  std::vector<std::uint32_t> band_row_quanta_;
  std::vector<std::uint32_t> band_histogram_;
  std::vector<std::uint64_t> seam_edges_;
  std::vector<std::uint32_t> seam_rejected_;
  std::array<std::size_t, kMaxBands> band_rejected_{};
  // Threads (max_tasks > 1 only): per radix bucket, 1 once sorted; then the next bucket to sort.
  std::unique_ptr<std::atomic<std::uint32_t>[]> bucket_ready_;
  ImageRgb8 half_image_;                     // scale 0.5: the averaged image
  SegmentLabels half_labels_;                // scale 0.5: its labels
};

}  // namespace footing::segmentation
