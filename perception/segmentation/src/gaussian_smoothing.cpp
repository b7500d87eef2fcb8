#include "gaussian_smoothing.hpp"

#include <algorithm>
#include <cmath>

namespace footing::segmentation::detail {

GaussianKernel make_gaussian_kernel(float sigma) noexcept {
  GaussianKernel k;
  // The reference program uses max(sigma, 0.01): sigma 0 then is a one-tap identity.
  const double s = std::max(static_cast<double>(sigma), 0.01);
  k.taps = static_cast<int>(std::ceil(s * 4.0)) + 1;
  double sum = 0.0;
  for (int i = 0; i < k.taps; ++i) {
    const double v = std::exp(-0.5 * (i / s) * (i / s));
    k.tap[static_cast<std::size_t>(i)] = static_cast<float>(v);
    sum += (i == 0) ? v : 2.0 * v;
  }
  for (int i = 0; i < k.taps; ++i) {
    auto& t = k.tap[static_cast<std::size_t>(i)];
    t = static_cast<float>(static_cast<double>(t) / sum);
  }
  return k;
}

namespace {

// out[x] = sum_i tap[|i|] * in[x+i] over a row padded by `r` clamped values on each side.
// Written as a loop over x per tap so the compiler vectorises it.
void convolve_padded(const float* __restrict padded, int width, const GaussianKernel& kernel,
                     float* __restrict out) noexcept {
  const int r = kernel.taps - 1;
  const float t0 = kernel.tap[0];
  for (int x = 0; x < width; ++x) out[x] = t0 * padded[x + r];
  for (int i = 1; i <= r; ++i) {
    const float ti = kernel.tap[static_cast<std::size_t>(i)];
    const float* __restrict left = padded + r - i;
    const float* __restrict right = padded + r + i;
    for (int x = 0; x < width; ++x) out[x] += ti * (left[x] + right[x]);
  }
}

}  // namespace

void smooth_channel(const ImageRgb8& image, int channel, const GaussianKernel& kernel,
                    float* row_buffer, float* tmp, float* out) noexcept {
  const int w = image.width;
  const int h = image.height;
  const int r = kernel.taps - 1;
  const auto uw = static_cast<std::size_t>(w);
  // Horizontal pass into tmp.
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = image.row(y) + channel;
    for (int x = 0; x < w; ++x) row_buffer[x + r] = static_cast<float>(src[3 * x]);
    const float first = row_buffer[r];
    const float last = row_buffer[w - 1 + r];
    for (int i = 0; i < r; ++i) {
      row_buffer[i] = first;
      row_buffer[w + r + i] = last;
    }
    convolve_padded(row_buffer, w, kernel, tmp + static_cast<std::size_t>(y) * uw);
  }
  // Vertical pass, whole rows at a time, rows clamped at the borders.
  const float t0 = kernel.tap[0];
  for (int y = 0; y < h; ++y) {
    float* __restrict dst = out + static_cast<std::size_t>(y) * uw;
    const float* __restrict c = tmp + static_cast<std::size_t>(y) * uw;
    for (int x = 0; x < w; ++x) dst[x] = t0 * c[x];
    for (int i = 1; i <= r; ++i) {
      const float ti = kernel.tap[static_cast<std::size_t>(i)];
      const float* __restrict up = tmp + static_cast<std::size_t>(std::max(y - i, 0)) * uw;
      const float* __restrict down = tmp + static_cast<std::size_t>(std::min(y + i, h - 1)) * uw;
      for (int x = 0; x < w; ++x) dst[x] += ti * (up[x] + down[x]);
    }
  }
}

}  // namespace footing::segmentation::detail
