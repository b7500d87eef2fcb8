#include "footing/foxglove/jpeg_encoder.hpp"

#include <turbojpeg.h>

namespace footing::foxglove {

JpegEncoder::JpegEncoder(int quality) : handle_(tjInitCompress()), quality_(quality) {}

JpegEncoder::~JpegEncoder() {
  if (buffer_ != nullptr) tjFree(buffer_);
  if (handle_ != nullptr) tjDestroy(static_cast<tjhandle>(handle_));
}

Result<std::span<const std::byte>> JpegEncoder::encode(const ImageRgb8& image) noexcept {
  if (image.width <= 0 || image.height <= 0 ||
      image.stride_bytes < static_cast<std::size_t>(image.width) * 3U ||
      image.data.size() < image.stride_bytes * static_cast<std::size_t>(image.height)) {
    return std::unexpected(Error::invalid_argument);
  }
  if (handle_ == nullptr) {
    ++failures_;
    return std::unexpected(Error::io_error);
  }
  // The worst case for this size, so TJFLAG_NOREALLOC never needs more.
  const unsigned long need = tjBufSize(image.width, image.height, TJSAMP_420);
  if (need > capacity_) {
    if (buffer_ != nullptr) tjFree(buffer_);
    buffer_ = tjAlloc(static_cast<int>(need));
    capacity_ = buffer_ != nullptr ? need : 0;
    if (buffer_ == nullptr) {
      ++failures_;
      return std::unexpected(Error::io_error);
    }
  }
  unsigned long size = capacity_;
  if (tjCompress2(static_cast<tjhandle>(handle_), image.data.data(), image.width,
                  static_cast<int>(image.stride_bytes), image.height, TJPF_RGB, &buffer_, &size, TJSAMP_420,
                  quality_, TJFLAG_NOREALLOC) != 0) {
    ++failures_;
    return std::unexpected(Error::io_error);
  }
  return std::span<const std::byte>(reinterpret_cast<const std::byte*>(buffer_), size);
}

}  // namespace footing::foxglove
