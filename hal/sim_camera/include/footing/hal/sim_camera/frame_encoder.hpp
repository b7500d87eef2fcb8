// Encodes RGB8 images into the byte formats a V4L2 camera delivers: YUYV 4:2:2
// (BT.601 limited range, the inverse of yuyv_to_rgb8) and MJPEG (libturbojpeg).
// Used by the simulated camera; the buffers are sized once at construction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/hal/pixel_format/pixel_convert.hpp"

namespace footing::hal {

class FrameEncoder {
 public:
  // jpeg_quality 1..100 (MJPEG only).
  FrameEncoder(PixelFormat format, int width, int height, int jpeg_quality = 85);
  ~FrameEncoder();
  FrameEncoder(const FrameEncoder&) = delete;
  FrameEncoder& operator=(const FrameEncoder&) = delete;

  // Encodes `image` (width x height as constructed). The returned bytes stay valid until
  // the next call. Error::invalid_argument for a size mismatch; Error::io_error when the
  // JPEG encoder fails.
  Result<std::span<const std::uint8_t>> encode(const ImageRgb8& image) noexcept;

  [[nodiscard]] PixelFormat format() const noexcept { return format_; }
  [[nodiscard]] std::size_t stride_bytes() const noexcept;

 private:
  PixelFormat format_;
  int width_;
  int height_;
  int quality_;
  std::vector<std::uint8_t> buffer_;
  void* jpeg_ = nullptr;  // tjhandle
};

}  // namespace footing::hal
