// A plain, slow transcription of the reference program for sigma = 0 (no smoothing):
// edges with double weights, std::stable_sort, union-find without tricks. The fast
// segmenter must give the same partition (labels may be numbered differently).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

#include "footing/core/image.hpp"

namespace footing::segmentation::test {

inline std::vector<int> reference_segment(const ImageRgb8& img, double k, int min_size) {
  const int w = img.width, h = img.height;
  struct Edge {
    int a, b;
    double w;
  };
  std::vector<Edge> edges;
  auto dist = [&](int x0, int y0, int x1, int y1) {
    double s = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = double(img.pixel(x1, y1)[c]) - double(img.pixel(x0, y0)[c]);
      s += d * d;
    }
    return std::sqrt(s);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int p = y * w + x;
      if (x + 1 < w) edges.push_back({p, p + 1, dist(x, y, x + 1, y)});
      if (y + 1 < h) edges.push_back({p, p + w, dist(x, y, x, y + 1)});
      if (x + 1 < w && y + 1 < h) edges.push_back({p, p + w + 1, dist(x, y, x + 1, y + 1)});
      if (x + 1 < w && y > 0) edges.push_back({p, p - w + 1, dist(x, y, x + 1, y - 1)});
    }
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.w < b.w; });
  const auto n = static_cast<std::size_t>(w * h);
  std::vector<int> parent(n), size(n, 1);
  std::vector<double> thr(n, k);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  auto join = [&](int a, int b) {
    if (size[static_cast<std::size_t>(a)] < size[static_cast<std::size_t>(b)]) std::swap(a, b);
    parent[static_cast<std::size_t>(b)] = a;
    size[static_cast<std::size_t>(a)] += size[static_cast<std::size_t>(b)];
    return a;
  };
  for (const auto& e : edges) {
    const int a = find(e.a), b = find(e.b);
    if (a != b && e.w <= thr[static_cast<std::size_t>(a)] && e.w <= thr[static_cast<std::size_t>(b)]) {
      const int c = join(a, b);
      thr[static_cast<std::size_t>(c)] = e.w + k / size[static_cast<std::size_t>(c)];
    }
  }
  for (const auto& e : edges) {
    const int a = find(e.a), b = find(e.b);
    if (a != b && (size[static_cast<std::size_t>(a)] < min_size || size[static_cast<std::size_t>(b)] < min_size)) join(a, b);
  }
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = find(static_cast<int>(i));
  return out;
}

// True when two labelings describe the same partition of the pixels.
template <typename A, typename B>
bool same_partition(const std::vector<A>& a, const std::vector<B>& b) {
  if (a.size() != b.size()) return false;
  std::map<A, B> fwd;
  std::map<B, A> bwd;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto [fi, fnew] = fwd.emplace(a[i], b[i]);
    if (!fnew && fi->second != b[i]) return false;
    auto [bi, bnew] = bwd.emplace(b[i], a[i]);
    if (!bnew && bi->second != a[i]) return false;
  }
  return true;
}

}  // namespace footing::segmentation::test
