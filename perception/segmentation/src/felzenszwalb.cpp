#include "footing/segmentation/felzenszwalb.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>

#include "gaussian_smoothing.hpp"

namespace footing::segmentation {

namespace {

using Node = detail::UnionFindNode;

// Sort key of a weight: the top 24 bits of its IEEE-754 single (sign 0, exponent, 16
// mantissa bits), which orders like the weight itself with a relative precision of 2^-16,
// minus the key of kSmallestWeight. Weights below kSmallestWeight (far below any k/|C|)
// share key 0 and weight 0. Up to sqrt(3)*255 = 441.7 (exponent 8) the keys fit 21 bits.
constexpr std::uint32_t kDroppedMantissaBits = 7;
constexpr float kSmallestWeight = 1.0F / 1024.0F;  // 2^-10
constexpr std::uint32_t kKeyBase =
    (std::bit_cast<std::uint32_t>(kSmallestWeight) >> kDroppedMantissaBits) - 1U;
constexpr std::uint32_t kMaxQuantum = (1U << 21) - 1;
static_assert((std::bit_cast<std::uint32_t>(512.0F) >> kDroppedMantissaBits) - kKeyBase <= kMaxQuantum);
constexpr std::uint32_t kRadixLowBits = 11;
constexpr std::size_t kRadixLowBuckets = std::size_t{1} << kRadixLowBits;
constexpr std::uint32_t kRadixHighBits = 21 - kRadixLowBits;
constexpr std::size_t kRadixHighBuckets = std::size_t{1} << kRadixHighBits;  // + 1 for kNoEdge
constexpr std::size_t kPrefetchDistance = 16;  // edges; 8, 12 and 24 measured slower
constexpr std::size_t kDirections = 4;         // right, down, down-right, up-right: each edge once
constexpr std::uint32_t kUnlabelled = ~0U;

std::size_t as_index(int v) noexcept {
  return static_cast<std::size_t>(v);
}

// Union-find over one 8-byte node per pixel. A root keeps its size and threshold in its
// own node, so the merge test reads the cache line that find has just brought in (a
// separate per-root array cost a cache miss per tested edge; 4-byte nodes with the sizes
// apart were slower too: a miss per join).
//
// Trees stay shallow (union by size, and each find points its pixel at the root): on
// photos about 16% of finds start at a root, 67% one step below, 15% two. The first two
// steps are written straight (as selects; GCC 12 still branches) and only deeper paths
// loop (path halving): 4% faster than the loop alone. Forcing selects with masks here gained
// nothing, and writing on every find (branch-free compression) lost.
inline std::int32_t find_deep(Node* node, std::int32_t x) noexcept {
  for (;;) {
    const std::int32_t up = node[x].up;
    if (up < 0) return x;
    const std::int32_t grand = node[up].up;
    if (grand < 0) return up;
    node[x].up = grand;
    x = grand;
  }
}

inline std::int32_t find_root(Node* node, std::int32_t x) noexcept {
  const std::int32_t up0 = node[x].up;
  const std::int32_t x1 = up0 < 0 ? x : up0;
  const std::int32_t up1 = node[x1].up;
  std::int32_t r = up1 < 0 ? x1 : up1;
  if (node[r].up >= 0) [[unlikely]]
    r = find_deep(node, r);
  node[x].up = up0 < 0 ? up0 : r;  // a root keeps its value
  return r;
}

inline std::int32_t size_of(const Node* node, std::int32_t r) noexcept {
  return -node[r].up;
}

// Joins roots a and b (a != b) by size; returns the new root. Ties keep a, so the result
// depends only on the edge order.
inline std::int32_t join(Node* node, std::int32_t a, std::int32_t b) noexcept {
  if (size_of(node, a) < size_of(node, b)) std::swap(a, b);
  node[a].up += node[b].up;
  node[b].up = a;
  return a;
}

inline std::uint32_t quantise(float dr, float dg, float db) noexcept {
  const float d = std::sqrt(dr * dr + dg * dg + db * db);
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(d) >> kDroppedMantissaBits;
  return bits > kKeyBase ? std::min(bits - kKeyBase, kMaxQuantum) : 0U;
}

inline float weight_of(std::uint32_t q) noexcept {
  return q == 0 ? 0.0F : std::bit_cast<float>((q + kKeyBase) << kDroppedMantissaBits);
}

// Edges as sort elements: (low digit << code_bits) | code, where code = pixel * 4 +
// direction indexes the dense quanta array (every pixel has four codes; those whose
// neighbour is outside the image carry kNoEdge). The high digit (the top bits of the
// quantum) is implicit in the bucket an element sits in, so 32-bit elements suffice while
// codes fit 21 bits (images up to 2^19 pixels, 640x480 included): half the memory traffic
// of (quantum, code) pairs.
constexpr std::uint32_t kNoEdge = kMaxQuantum + 1;  // sorts into the extra last high bucket
constexpr std::size_t kSmallBucket = 64;            // elements; below this insertion beats counting

// Step 2 of segment_full for rows [y0, y1): the quantised weight of every edge of those
// rows' pixels in code order (code = pixel*4 + direction, pixels counted from row y0),
// kNoEdge where the neighbour is outside rows [y0, y1), and the counts of the high radix
// digit added to high_end. Generated in code order, so after a stable sort equal quanta
// keep the generation order and the output is deterministic. Per row: the quanta of each
// direction in a plain loop the compiler vectorises, then interleaved in code order.
// row_quanta: 4*w elements.
// Neighbours outside rows [lo, hi) count as outside the image (a band's own edges: lo =
// y0, hi = y1; the whole image's rows [y0, y1) on one of several threads: lo = 0, hi = h).
void quantise_rows(const float* r_plane, const float* g_plane, const float* b_plane, int w, int y0, int y1,
                   int lo, int hi, std::uint32_t* row_quanta, std::uint32_t* quanta, std::uint32_t* high_end) noexcept {
  const std::ptrdiff_t offset[kDirections] = {1, w, w + 1, 1 - w};
  std::uint32_t* row_q[kDirections];
  for (std::size_t d = 0; d < kDirections; ++d) row_q[d] = row_quanta + d * as_index(w);
  auto quantise_row = [&](std::size_t p0, std::size_t d, int count) noexcept {
    std::uint32_t* __restrict q = row_q[d];
    std::fill(q + count, q + w, kNoEdge);
    if (count == 0) return;  // (the neighbour row would be outside the rows)
    const auto o0 = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p0) + offset[d]);
    const float* __restrict r0 = r_plane + p0;
    const float* __restrict g0 = g_plane + p0;
    const float* __restrict b0 = b_plane + p0;
    const float* __restrict r1 = r_plane + o0;
    const float* __restrict g1 = g_plane + o0;
    const float* __restrict b1 = b_plane + o0;
    for (int x = 0; x < count; ++x) q[x] = quantise(r1[x] - r0[x], g1[x] - g0[x], b1[x] - b0[x]);
  };
  for (int y = y0; y < y1; ++y) {
    const std::size_t row = as_index(y) * as_index(w);
    quantise_row(row, 0, w - 1);
    quantise_row(row, 1, y + 1 < hi ? w : 0);
    quantise_row(row, 2, y + 1 < hi ? w - 1 : 0);
    quantise_row(row, 3, y > lo ? w - 1 : 0);
    std::uint32_t* __restrict dst = quanta + kDirections * (row - as_index(y0) * as_index(w));
    for (std::size_t x = 0; x < as_index(w); ++x) {
      for (std::size_t d = 0; d < kDirections; ++d) {
        const std::uint32_t q = row_q[d][x];
        dst[kDirections * x + d] = q;
        ++high_end[q >> kRadixLowBits];
      }
    }
  }
}

// MSD radix sort in two passes: by the high digit into buckets, then each bucket by the
// low digit. The high digit varies slowly over the image (it is mostly the exponent), so
// the first pass writes to few places at a time; each bucket's pass runs in cache.
// Stable: within a bucket elements stay in code order before the low-digit pass, and
// (low, code) order is the order of the element values. (Against an LSD sort of the same
// elements, low digit first, it saved a few percent: the low digit is noise, so its pass
// scatters to all 2048 buckets at once.)
template <typename Element>
struct EdgeSort {
  // Fixed, so shifts and masks are immediates; narrow elements are used only while codes
  // fit these bits.
  static constexpr std::uint32_t code_bits = 8 * sizeof(Element) - kRadixLowBits;
  static constexpr Element code_mask = (Element{1} << code_bits) - 1U;

  // quanta: in code order; high_end: their high digits' counts, kRadixHighBuckets + 1 of
  // them. Leaves sorted[] in (quantum, code) order; bucket h spans [high_end[h-1],
  // high_end[h]). scratch: codes elements; low_count: kRadixLowBuckets counters.
  void run(const std::uint32_t* quanta, std::size_t codes, std::uint32_t* high_end, std::uint32_t* low_count,
           Element* scratch, Element* sorted) const noexcept {
    exclusive_prefix(high_end, kRadixHighBuckets + 1);
    scatter(quanta, 0, codes, high_end, scratch);
    // high_end[h] now is the end of bucket h; kNoEdge codes (the last bucket) stay unsorted.
    sort_buckets(scratch, high_end, 0, kRadixHighBuckets, low_count, sorted);
  }

  // The first pass for codes [begin, end): each to position next[its high digit]++.
  // Splitting the codes into ranges, each with its own positions (those of the ranges
  // before it come first in every bucket), gives the same scratch[] as one pass.
  void scatter(const std::uint32_t* quanta, std::size_t begin, std::size_t end, std::uint32_t* next,
               Element* scratch) const noexcept {
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t q = quanta[i];
      scratch[next[q >> kRadixLowBits]++] =
          (static_cast<Element>(q & (kRadixLowBuckets - 1)) << code_bits) | static_cast<Element>(i);
    }
  }

  // The second pass for buckets [first, last); high_end[h] is the end of bucket h.
  void sort_buckets(const Element* scratch, const std::uint32_t* high_end, std::size_t first, std::size_t last,
                    std::uint32_t* low_count, Element* sorted) const noexcept {
    std::size_t begin = first == 0 ? 0 : high_end[first - 1];
    for (std::size_t high = first; high < last; ++high) {
      const std::size_t end = high_end[high];
      sort_bucket(scratch + begin, end - begin, low_count, sorted + begin);
      begin = end;
    }
  }

  void sort_bucket(const Element* in, std::size_t count, std::uint32_t* low_count,
                   Element* out) const noexcept {
    if (count < kSmallBucket) {  // insertion sort
      for (std::size_t i = 0; i < count; ++i) {
        const Element e = in[i];
        std::size_t j = i;
        for (; j > 0 && out[j - 1] > e; --j) out[j] = out[j - 1];
        out[j] = e;
      }
      return;
    }
    std::fill(low_count, low_count + kRadixLowBuckets, 0U);
    for (std::size_t i = 0; i < count; ++i) ++low_count[in[i] >> code_bits];
    exclusive_prefix(low_count, kRadixLowBuckets);
    for (std::size_t i = 0; i < count; ++i) out[low_count[in[i] >> code_bits]++] = in[i];
  }

  static void exclusive_prefix(std::uint32_t* count, std::size_t buckets) noexcept {
    std::uint32_t total = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::uint32_t c = count[b];
      count[b] = total;
      total += c;
    }
  }
};

// (v < 0 ? if_negative : otherwise) by masks: GCC 12 compiles the ?: form to jumps here.
inline std::int32_t select_negative(std::int32_t v, std::int32_t if_negative,
                                    std::int32_t otherwise) noexcept {
  const std::int32_t all_ones_if_negative = v >> 31;  // arithmetic shift (C++20)
  return (if_negative & all_ones_if_negative) | (otherwise & ~all_ones_if_negative);
}

// Two steps up from x without branches: the root when x is at most two steps below it
// (about 98% of finds on photos), else an ancestor of x; x is pointed at what was found
// (a root keeps its value). That store's address is known early, so unlike stores to
// roots it does not hold up later loads; without it trees deepen, and the min_size pass
// and the numbering took 2 ms more on a 640x480 photo (7% of the whole).
inline std::int32_t walk_two(Node* node, std::int32_t x) noexcept {
  const std::int32_t up0 = node[x].up;
  const std::int32_t x1 = select_negative(up0, x, up0);
  const std::int32_t up1 = node[x1].up;
  const std::int32_t r = select_negative(up1, x1, up1);
  node[x].up = select_negative(up0, up0, r);
  return r;
}

// Greedy merging in weight order over the sorted edges (EdgeSort::run). Edges that do
// not merge are written, in order, to `rejected` for the min_size pass: an edge inside a
// component stays inside, so only these can join later. Returns their count.
//
// This loop is most of segment()'s time, bound by the latency of dependent loads (pixel,
// parent, root) and of the branches waiting on them, not by instructions. So the roots
// of an edge are looked up kAhead edges early by walk_two, and when the edge's turn
// comes one load checks them: an ancestor that is still a root is still the root (joins
// only turn roots into children; compression keeps a node in its tree). Stale or deeper
// ones fall back to find_root and point the pixel at its root. The pixels themselves are
// prefetched kPrefetchDistance edges ahead.
// Branch-free merging (stores that write back unchanged values, or go to a dummy node,
// when an edge does not merge) was 3 to 10% slower: every edge then stores to its roots
// and later loads wait on those stores.
//
// ensure(pos) is called before the loop reads sorted[pos - 1] (once per bucket, with pos
// growing): it returns once sorted[0, pos) is in place (a no-op when the whole sort is
// done; sort_and_merge_on_tasks sorts the buckets while this loop runs).
struct SortDone {
  void operator()(std::size_t /*pos*/) const noexcept {}
};

template <typename Element, typename Ensure = SortDone>
std::size_t merge_in_order(const Element* sorted, const std::uint32_t* high_end, const std::ptrdiff_t* offset,
                           float k, Node* node, std::uint32_t* rejected, Ensure&& ensure = SortDone{}) noexcept {
  constexpr std::size_t kAhead = 4;  // edges; 2, 8 and 12 measured slower
  constexpr Element mask = EdgeSort<Element>::code_mask;
  std::size_t rejected_count = 0;
  const std::size_t edge_count = high_end[kRadixHighBuckets - 1];  // kNoEdge codes follow
  std::int32_t ahead_a[kAhead] = {};
  std::int32_t ahead_b[kAhead] = {};
  auto speculate = [&](std::size_t j) noexcept {
    const auto code = static_cast<std::uint32_t>(sorted[j] & mask);
    const auto p = static_cast<std::int32_t>(code / kDirections);
    ahead_a[j % kAhead] = walk_two(node, p);
    ahead_b[j % kAhead] = walk_two(node, static_cast<std::int32_t>(p + offset[code % kDirections]));
  };
  ensure(std::min(kPrefetchDistance + 1, edge_count));
  for (std::size_t j = 0; j < std::min(kAhead, edge_count); ++j) speculate(j);
  // Edges come in weight order, so their pixels are scattered over the image.
  std::size_t i = 0;
  for (std::uint32_t high = 0; high < kRadixHighBuckets; ++high) {
    const std::uint32_t high_bits = high << kRadixLowBits;
    ensure(std::min(high_end[high] + kPrefetchDistance, edge_count));  // the lookups ahead read that far
    for (const std::size_t end = high_end[high]; i < end; ++i) {
      if (i + kPrefetchDistance < edge_count) {
        const auto far = static_cast<std::uint32_t>(sorted[i + kPrefetchDistance] & mask);
        const std::ptrdiff_t pf = static_cast<std::ptrdiff_t>(far / kDirections);
        __builtin_prefetch(node + pf);
        __builtin_prefetch(node + pf + offset[far % kDirections]);
      }
      std::int32_t a = ahead_a[i % kAhead];
      std::int32_t b = ahead_b[i % kAhead];
      if (i + kAhead < edge_count) speculate(i + kAhead);
      const Element e = sorted[i];
      const auto code = static_cast<std::uint32_t>(e & mask);
      if (node[a].up >= 0) [[unlikely]] {
        a = find_root(node, a);
        node[code / kDirections].up = a;  // keep the tree flat for the two-step walks
      }
      if (node[b].up >= 0) [[unlikely]] {
        b = find_root(node, b);
        node[static_cast<std::ptrdiff_t>(code / kDirections) + offset[code % kDirections]].up = b;
      }
      if (a == b) continue;
      const auto low = static_cast<std::uint32_t>(e >> EdgeSort<Element>::code_bits);
      const float weight = weight_of(high_bits | low);
      if (weight <= node[a].threshold && weight <= node[b].threshold) {
        const std::int32_t c = join(node, a, b);
        node[c].threshold = weight + k / static_cast<float>(size_of(node, c));
      } else {
        rejected[rejected_count++] = code;
      }
    }
  }
  return rejected_count;
}

// The min_size pass over rejected edges (codes relative to pixel code_base / 4): joins
// any pair of which a side has fewer than min_size pixels.
void join_small(Node* node, const std::uint32_t* rejected, std::size_t count, std::size_t code_base,
                const std::ptrdiff_t* offset, int min_size) noexcept {
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t code = code_base + rejected[i];
    const auto p = static_cast<std::int32_t>(code / kDirections);
    const auto o = static_cast<std::int32_t>(p + offset[code % kDirections]);
    const std::int32_t a = find_root(node, p);
    const std::int32_t b = find_root(node, o);
    if (a != b && (size_of(node, a) < min_size || size_of(node, b) < min_size)) {
      join(node, a, b);
    }
  }
}

// Numbers the components in row-major order of their first pixel. out.label[r] of a
// root r is its component's label once a pixel of the component has been seen: until
// the scan reaches r itself nothing else writes there, and then it writes the same.
void number_components(Node* node, int w, int h, SegmentLabels& out) noexcept {
  const std::size_t n = as_index(w) * as_index(h);
  out.width = w;
  out.height = h;
  out.label.assign(n, kUnlabelled);  // within capacity: no allocation
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<std::size_t>(find_root(node, static_cast<std::int32_t>(i)));
    if (out.label[r] == kUnlabelled) out.label[r] = next++;
    out.label[i] = out.label[r];
  }
  out.segment_count = next;
}

}  // namespace

FelzenszwalbSegmenter::FelzenszwalbSegmenter(int max_width, int max_height, int max_tasks, ParallelRunner* runner)
    : max_width_(std::max(max_width, 1)),
      max_height_(std::max(max_height, 1)),
      max_tasks_(std::clamp(max_tasks, 1, kMaxBands)),
      runner_(runner) {
  const auto n = as_index(max_width_) * as_index(max_height_);
  const std::size_t codes = kDirections * n;
  tmp_.resize(n + as_index(max_width_) + 2 * detail::kMaxKernelTaps);
  smooth_.resize(3 * n);
  quanta_.resize(codes);
  histogram_.resize(kRadixLowBuckets + kRadixHighBuckets + 1);
  if (std::bit_width(codes - 1) <= EdgeSort<std::uint32_t>::code_bits) {
    narrow_scratch_.resize(codes);
  } else {
    wide_scratch_.resize(codes);
    wide_sorted_.resize(codes);
  }
  row_quanta_.resize(kDirections * as_index(max_width_));
  node_.resize(n);
  if (max_tasks_ > 1) {
    const auto bands = as_index(max_tasks_);
    const std::size_t row_buffer = as_index(max_width_) + 2 * detail::kMaxKernelTaps;
    band_tmp_.resize(3 * n + bands * row_buffer);
    band_row_quanta_.resize(bands * kDirections * as_index(max_width_));
    band_histogram_.resize(bands * (kRadixLowBuckets + kRadixHighBuckets + 1));
    seam_edges_.resize((bands - 1) * 3 * as_index(max_width_));
    seam_rejected_.resize(seam_edges_.size());
    bucket_ready_ = std::make_unique<std::atomic<std::uint32_t>[]>(kRadixHighBuckets + 1);
  }
  half_image_.resize((max_width_ + 1) / 2, (max_height_ + 1) / 2);
  half_labels_.label.reserve(as_index(half_image_.width) * as_index(half_image_.height));
}

SegmentLabels FelzenszwalbSegmenter::make_labels() const {
  SegmentLabels l;
  l.label.reserve(as_index(max_width_) * as_index(max_height_));
  return l;
}

Status FelzenszwalbSegmenter::validate(const FelzenszwalbParams& p) noexcept {
  if (!(p.sigma >= 0.0F && p.sigma <= kMaxSigma)) return fail(Error::invalid_argument);
  if (!(p.k > 0.0F && std::isfinite(p.k))) return fail(Error::invalid_argument);
  if (p.min_size < 0) return fail(Error::invalid_argument);
  if (p.scale != 1.0F && p.scale != 0.5F) return fail(Error::invalid_argument);
  if (p.bands < 1 || p.bands > kMaxBands) return fail(Error::invalid_argument);
  if (p.threads < 1 || p.threads > kMaxBands) return fail(Error::invalid_argument);
  return ok();
}

Status FelzenszwalbSegmenter::segment(const ImageRgb8& image, const FelzenszwalbParams& params,
                                      SegmentLabels& out) noexcept {
  if (auto s = validate(params); !s) return s;
  if (image.empty() || image.stride_bytes < 3U * as_index(image.width) ||
      image.data.size() < image.stride_bytes * as_index(image.height)) {
    return fail(Error::invalid_argument);
  }
  if (image.width > max_width_ || image.height > max_height_ || params.bands > max_tasks_ ||
      params.threads > max_tasks_) {
    return fail(Error::capacity_exceeded);
  }
  if (params.scale == 1.0F) return segment_full(image, params, out);

  const std::size_t n = as_index(image.width) * as_index(image.height);
  if (out.label.capacity() < n) return fail(Error::capacity_exceeded);
  // Scale 0.5: average each 2x2 box (rounded; at an odd edge the box is the pixels there).
  const int hw = (image.width + 1) / 2;
  const int hh = (image.height + 1) / 2;
  half_image_.width = hw;
  half_image_.height = hh;
  half_image_.stride_bytes = 3U * as_index(hw);
  for (int y = 0; y < hh; ++y) {
    const std::uint8_t* r0 = image.row(2 * y);
    const std::uint8_t* r1 = image.row(std::min(2 * y + 1, image.height - 1));
    std::uint8_t* dst = half_image_.row(y);
    for (int x = 0; x < hw; ++x) {
      const std::size_t a = 6U * as_index(x);
      const std::size_t b = 3U * as_index(std::min(2 * x + 1, image.width - 1));
      for (std::size_t c = 0; c < 3; ++c) {
        const unsigned sum = 2U + r0[a + c] + r0[b + c] + r1[a + c] + r1[b + c];
        dst[3U * as_index(x) + c] = static_cast<std::uint8_t>(sum / 4U);
      }
    }
  }
  FelzenszwalbParams half = params;
  half.scale = 1.0F;
  half.k = params.k * 0.25F;
  half.min_size = (params.min_size + 2) / 4;
  if (auto s = segment_full(half_image_, half, half_labels_); !s) return s;
  // Each pixel takes its box's label. Numbering stays row-major by first pixel: a
  // segment's first box comes first in the full image too.
  out.width = image.width;
  out.height = image.height;
  out.segment_count = half_labels_.segment_count;
  out.label.resize(n);  // within capacity: no allocation
  for (int y = 0; y < image.height; ++y) {
    const std::uint32_t* src = half_labels_.label.data() + as_index(y / 2) * as_index(hw);
    std::uint32_t* dst = out.label.data() + as_index(y) * as_index(image.width);
    for (int x = 0; x < image.width; ++x) dst[x] = src[x / 2];
  }
  return ok();
}

Status FelzenszwalbSegmenter::segment_full(const ImageRgb8& image, const FelzenszwalbParams& params,
                                           SegmentLabels& out) noexcept {
  const int w = image.width;
  const int h = image.height;
  const std::size_t n = as_index(w) * as_index(h);
  if (out.label.capacity() < n) return fail(Error::capacity_exceeded);
  if (params.bands > 1 && h >= 2) return segment_bands(image, params, out);
  const int tasks = std::min(params.threads, h);

  std::uint32_t* quanta = quanta_.data();
  std::uint32_t* low_count = histogram_.data();
  std::uint32_t* high_end = low_count + kRadixLowBuckets;
  const std::ptrdiff_t offset[kDirections] = {1, w, w + 1, 1 - w};
  Node* node = node_.data();
  const std::size_t codes = kDirections * n;
  const detail::GaussianKernel kernel = detail::make_gaussian_kernel(params.sigma);
  float* r_plane = smooth_.data();
  float* g_plane = r_plane + n;
  float* b_plane = g_plane + n;
  std::uint32_t* rejected = narrow_scratch_.empty() ? quanta : narrow_scratch_.data();
  std::size_t rejected_count = 0;
  if (tasks > 1) {
    // Steps 1 to 4 on the runner's threads (sort_and_merge_on_tasks): the same arrays and
    // the same merges in the same order, so the same labels, for any task count.
    rejected_count = sort_and_merge_on_tasks(image, params, tasks, kernel);
  } else {
    // 1. Smooth each channel into its own plane.
    float* row_buffer = tmp_.data() + n;
    detail::smooth_channel(image, 0, kernel, row_buffer, tmp_.data(), r_plane);
    detail::smooth_channel(image, 1, kernel, row_buffer, tmp_.data(), g_plane);
    detail::smooth_channel(image, 2, kernel, row_buffer, tmp_.data(), b_plane);

    // 2. Quantised weight of every edge in code order (code = pixel*4 + direction), kNoEdge
    // where the neighbour is outside the image, and the histogram of the high radix digit.
    // Generated in code order, so after a stable sort equal quanta keep the generation
    // order and the output is deterministic.
    std::fill(high_end, high_end + kRadixHighBuckets + 1, 0U);
    quantise_rows(r_plane, g_plane, b_plane, w, 0, h, 0, h, row_quanta_.data(), quanta, high_end);
    std::fill(node, node + n, Node{-1, params.k});

    // 3. Two-pass MSD radix sort on the 21-bit quantum (stable, linear time: the
    // comparison sort of the reference program is most of its running time). Narrow
    // elements: the quanta are read only by the first pass, the second writes over them.
    if (!narrow_scratch_.empty()) {
      EdgeSort<std::uint32_t>{}.run(quanta, codes, high_end, low_count, narrow_scratch_.data(), quanta);
    } else {
      EdgeSort<std::uint64_t>{}.run(quanta, codes, high_end, low_count, wide_scratch_.data(), wide_sorted_.data());
    }

    // 4. Greedy merging in weight order. The sort buffers that are free by then keep the
    // rejected edges.
    rejected_count = narrow_scratch_.empty()
                         ? merge_in_order(wide_sorted_.data(), high_end, offset, params.k, node, rejected)
                         : merge_in_order(quanta, high_end, offset, params.k, node, rejected);
  }

  // 5. Join components smaller than min_size along the remaining edges, same order.
  join_small(node, rejected, rejected_count, 0, offset, params.min_size);
  // 6. Number the components.
  number_components(node, w, h, out);
  return ok();
}

// Steps 1 to 4 of segment_full on `tasks` tasks of rows (task t: rows h*t/tasks up to
// h*(t+1)/tasks), each step one runner.run() since it reads rows of the neighbouring
// tasks' step before:
//   1. horizontal pass of the smoothing (three planes), then the vertical pass;
//   2. each task's quanta in code order (neighbours in the whole image, as with one task)
//      and its counts of the high digit; the nodes of its rows initialised;
//   then, on the caller's thread, every task's start position in every bucket (the
//   tasks before it come first, i.e. code order, as in one pass over all codes);
//   3. the first radix pass, each task over its own codes with its own positions;
//   4. the second pass and the merge at once: task 0 merges the buckets in order (on one
//      thread: the merges are the greedy, sequential part), while every task, task 0
//      included when the next bucket is not ready, claims the next unsorted bucket and
//      sorts it. A bucket is merged only once it is sorted (its flag, stored with release
//      after the sort, loaded with acquire before the merge reads it), so the merge sees
//      exactly the one-task order; if the other tasks run later or not at all (a serial
//      runner), task 0 sorts every bucket itself.
// Every array ends up as segment_full's one-task path leaves it, whatever the task count
// and whichever thread runs which task. Returns the count of rejected edges.
std::size_t FelzenszwalbSegmenter::sort_and_merge_on_tasks(const ImageRgb8& image, const FelzenszwalbParams& params,
                                                           int tasks, const detail::GaussianKernel& kernel) noexcept {
  const int w = image.width;
  const int h = image.height;
  const std::size_t n = as_index(w) * as_index(h);
  float* planes[3] = {smooth_.data(), smooth_.data() + n, smooth_.data() + 2 * n};
  float* tmp_planes[3] = {band_tmp_.data(), band_tmp_.data() + n, band_tmp_.data() + 2 * n};
  const std::size_t row_buffer_size = as_index(max_width_) + 2 * detail::kMaxKernelTaps;
  const std::size_t histogram_size = kRadixLowBuckets + kRadixHighBuckets + 1;
  std::uint32_t* quanta = quanta_.data();
  std::uint32_t* high_end = histogram_.data() + kRadixLowBuckets;
  Node* node = node_.data();
  SerialRunner serial;
  ParallelRunner& runner = runner_ != nullptr ? *runner_ : serial;
  auto first_row = [&](int t) noexcept { return static_cast<int>(static_cast<long>(h) * t / tasks); };
  auto first_code = [&](int t) noexcept { return kDirections * as_index(first_row(t)) * as_index(w); };
  auto low_count = [&](int t) noexcept { return band_histogram_.data() + as_index(t) * histogram_size; };
  auto task_next = [&](int t) noexcept { return low_count(t) + kRadixLowBuckets; };

  auto horizontal = [&](int t) noexcept {
    float* row_buffer = band_tmp_.data() + 3 * n + as_index(t) * row_buffer_size;
    for (int c = 0; c < 3; ++c) {
      detail::smooth_rows_horizontal(image, c, kernel, first_row(t), first_row(t + 1), row_buffer, tmp_planes[c]);
    }
  };
  runner.run(tasks, horizontal);
  auto vertical = [&](int t) noexcept {
    for (int c = 0; c < 3; ++c) {
      detail::smooth_rows_vertical(w, h, kernel, first_row(t), first_row(t + 1), tmp_planes[c], planes[c]);
    }
  };
  runner.run(tasks, vertical);
  auto weigh = [&](int t) noexcept {
    const int y0 = first_row(t);
    const int y1 = first_row(t + 1);
    std::uint32_t* next = task_next(t);
    std::fill(next, next + kRadixHighBuckets + 1, 0U);
    quantise_rows(planes[0], planes[1], planes[2], w, y0, y1, 0, h,
                  band_row_quanta_.data() + as_index(t) * kDirections * as_index(w), quanta + first_code(t), next);
    std::fill(node + as_index(y0) * as_index(w), node + as_index(y1) * as_index(w), Node{-1, params.k});
  };
  runner.run(tasks, weigh);

  std::uint32_t total = 0;
  for (std::size_t b = 0; b <= kRadixHighBuckets; ++b) {
    for (int t = 0; t < tasks; ++t) {
      std::uint32_t& next = task_next(t)[b];
      const std::uint32_t count = next;
      next = total;
      total += count;
    }
    high_end[b] = total;
  }

  const std::ptrdiff_t offset[kDirections] = {1, w, w + 1, 1 - w};
  std::atomic<std::uint32_t>* ready = bucket_ready_.get();  // [kRadixHighBuckets]: sorted
  std::atomic<std::uint32_t>& next_unsorted = ready[kRadixHighBuckets];
  for (std::size_t b = 0; b <= kRadixHighBuckets; ++b) ready[b].store(0, std::memory_order_relaxed);
  std::size_t rejected_count = 0;
  auto sort_and_merge = [&](const auto& edge_sort, auto* scratch, auto* sorted, std::uint32_t* rejected) noexcept {
    auto scatter = [&](int t) noexcept {
      edge_sort.scatter(quanta, first_code(t), first_code(t + 1), task_next(t), scratch);
    };
    runner.run(tasks, scatter);
    // Claims and sorts the next unsorted bucket; false when none is left.
    auto sort_one = [&](int t) noexcept {
      if (next_unsorted.load(std::memory_order_relaxed) >= kRadixHighBuckets) return false;
      const std::uint32_t b = next_unsorted.fetch_add(1, std::memory_order_relaxed);
      if (b >= kRadixHighBuckets) return false;
      edge_sort.sort_buckets(scratch, high_end, b, b + 1U, low_count(t), sorted);
      ready[b].store(1, std::memory_order_release);
      return true;
    };
    auto task = [&](int t) noexcept {
      if (t != 0) {
        while (sort_one(t)) {
        }
        return;
      }
      std::size_t ready_end = 0;  // sorted[0, ready_end) is sorted and visible here
      std::size_t ready_buckets = 0;
      auto ensure = [&](std::size_t pos) noexcept {
        while (ready_end < pos) {
          // Sort unclaimed buckets meanwhile; once all are claimed, the wait is for
          // another task's sort of one bucket, already running.
          while (ready[ready_buckets].load(std::memory_order_acquire) == 0) (void)sort_one(0);
          ready_end = high_end[ready_buckets++];
        }
      };
      rejected_count = merge_in_order(sorted, high_end, offset, params.k, node, rejected, ensure);
    };
    runner.run(tasks, task);
  };
  if (!narrow_scratch_.empty()) {
    // The merge writes rejected edges over scratch[0, i) at edge i: the sorts still to
    // come read only buckets beyond the ones merged.
    sort_and_merge(EdgeSort<std::uint32_t>{}, narrow_scratch_.data(), quanta, narrow_scratch_.data());
  } else {
    sort_and_merge(EdgeSort<std::uint64_t>{}, wide_scratch_.data(), wide_sorted_.data(), quanta);
  }
  return rejected_count;
}

// Bands of rows segmented independently, on the runner's threads, then joined:
//   1. every band smooths its rows' horizontal pass (all three channels); then, once all
//      rows are done (their vertical passes read rows of the neighbouring bands),
//   2. every band smooths its rows' vertical pass, weighs its own edges (those with both
//      ends in the band), sorts and merges them exactly as segment_full does the whole
//      image, with pixel indices relative to the band's first pixel;
//   3. on the caller's thread, the seam edges (between the last row of a band and the
//      first of the next) in weight order, with the same merge criterion on the bands'
//      components (their sizes and Int), then the min_size pass over the bands' rejected
//      edges (band by band, each in weight order) and the seams', and the numbering.
// Within a band the edges come in the same order as in segment_full; what differs is that
// a component cannot grow across a seam before step 3, so its size and Int there are the
// band's part of it. docs/segmentation.md gives the agreement with bands = 1.
Status FelzenszwalbSegmenter::segment_bands(const ImageRgb8& image, const FelzenszwalbParams& params,
                                            SegmentLabels& out) noexcept {
  const int w = image.width;
  const int h = image.height;
  const std::size_t n = as_index(w) * as_index(h);
  const int bands = std::min(params.bands, h);
  // Band-relative codes use the narrow sort; images of more than 2^19 pixels would need
  // the wide one in every band.
  if (narrow_scratch_.empty()) return fail(Error::capacity_exceeded);

  const detail::GaussianKernel kernel = detail::make_gaussian_kernel(params.sigma);
  float* planes[3] = {smooth_.data(), smooth_.data() + n, smooth_.data() + 2 * n};
  float* tmp_planes[3] = {band_tmp_.data(), band_tmp_.data() + n, band_tmp_.data() + 2 * n};
  const std::size_t row_buffer_size = as_index(max_width_) + 2 * detail::kMaxKernelTaps;
  const std::size_t histogram_size = kRadixLowBuckets + kRadixHighBuckets + 1;
  const std::ptrdiff_t offset[kDirections] = {1, w, w + 1, 1 - w};
  auto first_row = [&](int band) noexcept { return static_cast<int>(static_cast<long>(h) * band / bands); };
  Node* node = node_.data();
  SerialRunner serial;
  ParallelRunner& runner = runner_ != nullptr ? *runner_ : serial;

  auto horizontal = [&](int band) noexcept {
    float* row_buffer = band_tmp_.data() + 3 * n + as_index(band) * row_buffer_size;
    for (int c = 0; c < 3; ++c) {
      detail::smooth_rows_horizontal(image, c, kernel, first_row(band), first_row(band + 1), row_buffer,
                                     tmp_planes[c]);
    }
  };
  runner.run(bands, horizontal);

  auto segment_band = [&](int band) noexcept {
    const int y0 = first_row(band);
    const int y1 = first_row(band + 1);
    for (int c = 0; c < 3; ++c) detail::smooth_rows_vertical(w, h, kernel, y0, y1, tmp_planes[c], planes[c]);
    const std::size_t p0 = as_index(y0) * as_index(w);
    const std::size_t pixels = as_index(y1 - y0) * as_index(w);
    std::uint32_t* low_count = band_histogram_.data() + as_index(band) * histogram_size;
    std::uint32_t* high_end = low_count + kRadixLowBuckets;
    std::fill(high_end, high_end + kRadixHighBuckets + 1, 0U);
    std::uint32_t* quanta = quanta_.data() + kDirections * p0;
    // quantise_rows counts codes from row y0, and so do the sort and merge: the band's
    // nodes are addressed from node + p0.
    quantise_rows(planes[0], planes[1], planes[2], w, y0, y1, y0, y1,
                  band_row_quanta_.data() + as_index(band) * kDirections * as_index(w), quanta, high_end);
    Node* band_node = node + p0;
    std::fill(band_node, band_node + pixels, Node{-1, params.k});
    const EdgeSort<std::uint32_t> sort;
    std::uint32_t* scratch = narrow_scratch_.data() + kDirections * p0;
    sort.run(quanta, kDirections * pixels, high_end, low_count, scratch, quanta);
    band_rejected_[as_index(band)] = merge_in_order(quanta, high_end, offset, params.k, band_node, scratch);
    // Parents back to image-wide pixel indices for step 3.
    const auto base = static_cast<std::int32_t>(p0);
    for (std::size_t i = 0; i < pixels; ++i) {
      if (band_node[i].up >= 0) band_node[i].up += base;
    }
  };
  runner.run(bands, segment_band);

  // 3. Seams in weight order; (quantum, code) keys are unique, so the order is total.
  std::size_t seam_count = 0;
  for (int band = 1; band < bands; ++band) {
    const int y = first_row(band);  // the band's first row; y - 1 is the last of the one above
    const std::size_t above = as_index(y - 1) * as_index(w);
    const std::size_t below = as_index(y) * as_index(w);
    auto add = [&](std::size_t p, std::size_t d) noexcept {
      const std::size_t o = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + offset[d]);
      const std::uint32_t q = quantise(planes[0][o] - planes[0][p], planes[1][o] - planes[1][p],
                                       planes[2][o] - planes[2][p]);
      seam_edges_[seam_count++] = (static_cast<std::uint64_t>(q) << 32) | (kDirections * p + d);
    };
    for (std::size_t x = 0; x < as_index(w); ++x) {
      add(above + x, 1);                      // down
      if (x + 1 < as_index(w)) add(above + x, 2);  // down-right
      if (x + 1 < as_index(w)) add(below + x, 3);  // up-right
    }
  }
  std::sort(seam_edges_.begin(), seam_edges_.begin() + static_cast<std::ptrdiff_t>(seam_count));
  std::size_t seam_rejected = 0;
  for (std::size_t i = 0; i < seam_count; ++i) {
    const auto code = static_cast<std::uint32_t>(seam_edges_[i]);
    const auto p = static_cast<std::int32_t>(code / kDirections);
    const std::int32_t a = find_root(node, p);
    const std::int32_t b = find_root(node, static_cast<std::int32_t>(p + offset[code % kDirections]));
    if (a == b) continue;
    const float weight = weight_of(static_cast<std::uint32_t>(seam_edges_[i] >> 32));
    if (weight <= node[a].threshold && weight <= node[b].threshold) {
      const std::int32_t c = join(node, a, b);
      node[c].threshold = weight + params.k / static_cast<float>(size_of(node, c));
    } else {
      seam_rejected_[seam_rejected++] = code;
    }
  }
  for (int band = 0; band < bands; ++band) {
    const std::size_t p0 = as_index(first_row(band)) * as_index(w);
    join_small(node, narrow_scratch_.data() + kDirections * p0, band_rejected_[as_index(band)], kDirections * p0,
               offset, params.min_size);
  }
  join_small(node, seam_rejected_.data(), seam_rejected, 0, offset, params.min_size);
  number_components(node, w, h, out);
  return ok();
}

}  // namespace footing::segmentation
