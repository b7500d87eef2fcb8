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

// The convolutions sum in the same order whatever the radius (centre tap, then the pairs
// at +-1, +-2, ...), so the specialised and the generic loops give identical floats.
//
// Radius known at compile time (the common small sigmas): every tap of one output stays
// in registers and the loop over x vectorises, instead of a pass over the row per tap.
template <int R>
void convolve_row_fixed(const float* __restrict padded, int width, const GaussianKernel& kernel,
                        float* __restrict out) noexcept {
  for (int x = 0; x < width; ++x) {
    float acc = kernel.tap[0] * padded[x + R];
    for (int i = 1; i <= R; ++i) {
      acc += kernel.tap[static_cast<std::size_t>(i)] * (padded[x + R - i] + padded[x + R + i]);
    }
    out[x] = acc;
  }
}

// rows[R - i] and rows[R + i] are the input rows at -i and +i (clamped by the caller).
template <int R>
void convolve_column_fixed(const float* const* rows, int width, const GaussianKernel& kernel,
                           float* __restrict out) noexcept {
  for (int x = 0; x < width; ++x) {
    float acc = kernel.tap[0] * rows[R][x];
    for (int i = 1; i <= R; ++i) {
      acc += kernel.tap[static_cast<std::size_t>(i)] * (rows[R - i][x] + rows[R + i][x]);
    }
    out[x] = acc;
  }
}

// Any radius: one pass over the row per tap (each pass vectorises).
void convolve_row(const float* __restrict padded, int width, const GaussianKernel& kernel,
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

void convolve_column(const float* const* rows, int width, const GaussianKernel& kernel,
                     float* __restrict out) noexcept {
  const int r = kernel.taps - 1;
  const float t0 = kernel.tap[0];
  const float* __restrict centre = rows[r];
  for (int x = 0; x < width; ++x) out[x] = t0 * centre[x];
  for (int i = 1; i <= r; ++i) {
    const float ti = kernel.tap[static_cast<std::size_t>(i)];
    const float* __restrict up = rows[r - i];
    const float* __restrict down = rows[r + i];
    for (int x = 0; x < width; ++x) out[x] += ti * (up[x] + down[x]);
  }
}

struct Convolvers {
  void (*row)(const float*, int, const GaussianKernel&, float*) noexcept;
  void (*column)(const float* const*, int, const GaussianKernel&, float*) noexcept;
};

// The radius is ceil(4 sigma): 1..4 covers sigma up to 1, among them the default 0.8 and
// the scikit-image comparison's 0.5.
Convolvers convolvers(int radius) noexcept {
  switch (radius) {
    case 1: return {convolve_row_fixed<1>, convolve_column_fixed<1>};
    case 2: return {convolve_row_fixed<2>, convolve_column_fixed<2>};
    case 3: return {convolve_row_fixed<3>, convolve_column_fixed<3>};
    case 4: return {convolve_row_fixed<4>, convolve_column_fixed<4>};
    default: return {convolve_row, convolve_column};
  }
}

}  // namespace

void smooth_rows_horizontal(const ImageRgb8& image, int channel, const GaussianKernel& kernel, int y0, int y1,
                            float* row_buffer, float* tmp) noexcept {
  const int w = image.width;
  const int r = kernel.taps - 1;
  const auto uw = static_cast<std::size_t>(w);
  const Convolvers conv = convolvers(r);
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* src = image.row(y) + channel;
    for (int x = 0; x < w; ++x) row_buffer[x + r] = static_cast<float>(src[3 * x]);
    const float first = row_buffer[r];
    const float last = row_buffer[w - 1 + r];
    for (int i = 0; i < r; ++i) {
      row_buffer[i] = first;
      row_buffer[w + r + i] = last;
    }
    conv.row(row_buffer, w, kernel, tmp + static_cast<std::size_t>(y) * uw);
  }
}

void smooth_rows_vertical(int width, int height, const GaussianKernel& kernel, int y0, int y1, const float* tmp,
                          float* out) noexcept {
  const int r = kernel.taps - 1;
  const auto uw = static_cast<std::size_t>(width);
  const Convolvers conv = convolvers(r);
  // Whole rows at a time, rows clamped at the borders.
  std::array<const float*, 2 * kMaxKernelTaps> rows{};
  for (int y = y0; y < y1; ++y) {
    for (int i = -r; i <= r; ++i) {
      const auto row = static_cast<std::size_t>(std::clamp(y + i, 0, height - 1));
      rows[static_cast<std::size_t>(i + r)] = tmp + row * uw;
    }
    conv.column(rows.data(), width, kernel, out + static_cast<std::size_t>(y) * uw);
  }
}

void smooth_channel(const ImageRgb8& image, int channel, const GaussianKernel& kernel,
                    float* row_buffer, float* tmp, float* out) noexcept {
  smooth_rows_horizontal(image, channel, kernel, 0, image.height, row_buffer, tmp);
  smooth_rows_vertical(image.width, image.height, kernel, 0, image.height, tmp, out);
}

}  // namespace footing::segmentation::detail
