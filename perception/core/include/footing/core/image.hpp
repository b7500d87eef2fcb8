// An 8-bit RGB image, row-major, 3 bytes per pixel, rows stride_bytes apart.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "footing/core/clock.hpp"

namespace footing {

struct ImageRgb8 {
  int width = 0;
  int height = 0;
  std::size_t stride_bytes = 0;   // >= 3 * width
  Nanoseconds stamp_ns = 0;       // host monotonic time of exposure (mid-exposure if known)
  std::uint64_t sequence = 0;     // frame counter from the source
  std::vector<std::uint8_t> data; // stride_bytes * height bytes

  // Allocates: call at start-up (or when the negotiated size changes).
  void resize(int w, int h) {
    width = w;
    height = h;
    stride_bytes = static_cast<std::size_t>(w) * 3U;
    data.assign(stride_bytes * static_cast<std::size_t>(h), 0);
  }
  [[nodiscard]] bool empty() const noexcept { return width <= 0 || height <= 0; }
  [[nodiscard]] std::uint8_t* row(int y) noexcept {
    return data.data() + static_cast<std::size_t>(y) * stride_bytes;
  }
  [[nodiscard]] const std::uint8_t* row(int y) const noexcept {
    return data.data() + static_cast<std::size_t>(y) * stride_bytes;
  }
  [[nodiscard]] const std::uint8_t* pixel(int x, int y) const noexcept {
    return row(y) + static_cast<std::size_t>(x) * 3U;
  }
  [[nodiscard]] std::uint8_t* pixel(int x, int y) noexcept {
    return row(y) + static_cast<std::size_t>(x) * 3U;
  }
};

}  // namespace footing
