// Separable Gaussian smoothing of one 8-bit channel of an interleaved RGB image into a
// float plane, as the Felzenszwalb–Huttenlocher reference program does it: a kernel of
// ceil(4*sigma)+1 taps per side (centre included), normalised to sum 1, borders clamped.
// Internal to perception_segmentation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "footing/core/image.hpp"

namespace footing::segmentation::detail {

inline constexpr int kMaxKernelTaps = 40;  // ceil(4 * kMaxSigma) + 1 = 33, with room

struct GaussianKernel {
  std::array<float, kMaxKernelTaps> tap{};  // tap[0] is the centre, tap[i] is used at +-i
  int taps = 1;                             // taps per side including the centre
};

// sigma in pixels, 0 <= sigma <= kMaxSigma (checked by the caller).
GaussianKernel make_gaussian_kernel(float sigma) noexcept;

// Smooths channel `channel` (0..2) of `image` into `out` (width*height floats, row-major),
// using `row_buffer` (>= width + 2*(taps-1) floats) and `tmp` (>= width*height floats).
// Never allocates.
void smooth_channel(const ImageRgb8& image, int channel, const GaussianKernel& kernel,
                    float* row_buffer, float* tmp, float* out) noexcept;

// The two passes of smooth_channel for rows [y0, y1) only, so bands of rows can be
// smoothed on different threads: every row's horizontal pass must be done before any
// vertical pass reads the rows within the kernel's reach of its band.
void smooth_rows_horizontal(const ImageRgb8& image, int channel, const GaussianKernel& kernel, int y0, int y1,
                            float* row_buffer, float* tmp) noexcept;
void smooth_rows_vertical(int width, int height, const GaussianKernel& kernel, int y0, int y1, const float* tmp,
                          float* out) noexcept;

}  // namespace footing::segmentation::detail
