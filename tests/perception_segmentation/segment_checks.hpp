// Helpers shared by the segmentation tests: image makers and partition invariants.
#pragma once

#include <cstdint>
#include <map>
#include <queue>
#include <random>
#include <vector>

#include "footing/core/image.hpp"
#include "footing/segmentation/felzenszwalb.hpp"

namespace footing::segmentation::test {

inline ImageRgb8 solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  ImageRgb8 img;
  img.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
    }
  return img;
}

inline void fill_rect(ImageRgb8& img, int x0, int y0, int x1, int y1, std::uint8_t r,
                      std::uint8_t g, std::uint8_t b) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
    }
}

// Blocks of random colours with per-pixel noise: many segments of varied sizes.
inline ImageRgb8 noisy_blocks(int w, int h, unsigned seed, int block = 8, int noise = 20) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> colour(0, 255), jitter(-noise, noise);
  ImageRgb8 img;
  img.resize(w, h);
  std::vector<int> base(static_cast<std::size_t>(((w + block - 1) / block) * ((h + block - 1) / block) * 3));
  for (auto& v : base) v = colour(rng);
  const int bw = (w + block - 1) / block;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto bi = static_cast<std::size_t>(((y / block) * bw + x / block) * 3);
      for (int c = 0; c < 3; ++c) {
        const int v = base[bi + static_cast<std::size_t>(c)] + jitter(rng);
        img.pixel(x, y)[c] = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
      }
    }
  return img;
}

// Number of 8-connected pieces of each label; a valid segmentation has one per label.
inline std::map<std::uint32_t, int> pieces_per_label(const SegmentLabels& l) {
  std::map<std::uint32_t, int> pieces;
  std::vector<char> seen(l.label.size(), 0);
  for (int y0 = 0; y0 < l.height; ++y0)
    for (int x0 = 0; x0 < l.width; ++x0) {
      const auto i0 = static_cast<std::size_t>(y0 * l.width + x0);
      if (seen[i0]) continue;
      const std::uint32_t lab = l.label[i0];
      ++pieces[lab];
      std::queue<std::pair<int, int>> q;
      q.push({x0, y0});
      seen[i0] = 1;
      while (!q.empty()) {
        const auto [x, y] = q.front();
        q.pop();
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= l.width || ny >= l.height) continue;
            const auto ni = static_cast<std::size_t>(ny * l.width + nx);
            if (seen[ni] || l.label[ni] != lab) continue;
            seen[ni] = 1;
            q.push({nx, ny});
          }
      }
    }
  return pieces;
}

inline std::map<std::uint32_t, int> sizes(const SegmentLabels& l) {
  std::map<std::uint32_t, int> s;
  for (auto v : l.label) ++s[v];
  return s;
}

}  // namespace footing::segmentation::test
