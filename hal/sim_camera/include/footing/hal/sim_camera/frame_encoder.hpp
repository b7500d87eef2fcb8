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
  // JPEG encoder fails. An image equal to the previous one (a still, sim.camera_source:
  // still) returns the previous bytes without encoding again: what the simulated camera
  // costs its thread is then the comparison, not an encode a real camera never does.
  Result<std::span<const std::uint8_t>> encode(const ImageRgb8& image) noexcept;

  [[nodiscard]] PixelFormat format() const noexcept { return format_; }
  [[nodiscard]] std::size_t stride_bytes() const noexcept;

 private:
  Result<std::span<const std::uint8_t>> encode_new(const ImageRgb8& image) noexcept;

  PixelFormat format_;
  int width_;
  int height_;
  int quality_;
  std::vector<std::uint8_t> buffer_;
  std::size_t encoded_size_ = 0;          // bytes of buffer_ holding the last encoding
  std::vector<std::uint8_t> last_input_;  // the last image encoded, rows packed; empty: none
  void* jpeg_ = nullptr;                  // tjhandle
};

}  // namespace footing::hal
