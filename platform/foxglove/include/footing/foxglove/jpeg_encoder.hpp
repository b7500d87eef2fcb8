// RGB8 image -> JPEG file bytes, with libturbojpeg (the library the V4L2 backend decodes
// MJPEG with), for foxglove.CompressedImage. The output buffer is sized for the
// largest JPEG of the first image's size and reused: after the first image of a size,
// encode() allocates nothing. Not thread-safe: one encoder per thread.
#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"

namespace footing::foxglove {

class JpegEncoder {
 public:
  explicit JpegEncoder(int quality = 85);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // The JPEG, valid until the next call. Error::invalid_argument for an empty image or
  // one whose data is shorter than stride x height; Error::io_error when libturbojpeg
  // refuses it (counted in failures()).
  Result<std::span<const std::byte>> encode(const ImageRgb8& image) noexcept;
  [[nodiscard]] std::size_t failures() const noexcept { return failures_; }

 private:
  void* handle_ = nullptr;  // tjhandle
  int quality_ = 85;
  unsigned char* buffer_ = nullptr;  // tjAlloc'd, capacity_ bytes
  unsigned long capacity_ = 0;
  std::size_t failures_ = 0;
};

}  // namespace footing::foxglove
