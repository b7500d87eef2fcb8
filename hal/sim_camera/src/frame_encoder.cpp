#include "footing/hal/sim_camera/frame_encoder.hpp"

#include <turbojpeg.h>

#include <algorithm>
#include <cstring>

namespace footing::hal {
namespace {

std::uint8_t clamp_u8(int v) noexcept {
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

// BT.601 limited range, integer (the coefficients of ITU-R BT.601 scaled by 256).
void rgb_to_yuv(const std::uint8_t* p, int& y, int& u, int& v) noexcept {
  const int r = p[0], g = p[1], b = p[2];
  y = ((66 * r + 129 * g + 25 * b + 128) >> 8) + 16;
  u = ((-38 * r - 74 * g + 112 * b + 128) >> 8) + 128;
  v = ((112 * r - 94 * g - 18 * b + 128) >> 8) + 128;
}

}  // namespace

FrameEncoder::FrameEncoder(PixelFormat format, int width, int height, int jpeg_quality)
    : format_(format), width_(width), height_(height), quality_(std::clamp(jpeg_quality, 1, 100)) {
  const auto w = static_cast<std::size_t>(width);
  const auto h = static_cast<std::size_t>(height);
  switch (format_) {
    case PixelFormat::yuyv: buffer_.resize(w * h * 2); break;
    case PixelFormat::rgb24: buffer_.resize(w * h * 3); break;
    case PixelFormat::mjpeg:
      buffer_.resize(tjBufSize(width, height, TJSAMP_422));
      jpeg_ = tjInitCompress();
      break;
  }
  last_input_.reserve(w * h * 3);
}

FrameEncoder::~FrameEncoder() {
  if (jpeg_ != nullptr) tjDestroy(static_cast<tjhandle>(jpeg_));
}

std::size_t FrameEncoder::stride_bytes() const noexcept {
  const auto w = static_cast<std::size_t>(width_);
  return format_ == PixelFormat::yuyv ? 2 * w : 3 * w;
}

Result<std::span<const std::uint8_t>> FrameEncoder::encode(const ImageRgb8& image) noexcept {
  if (image.width != width_ || image.height != height_) return fail(Error::invalid_argument);
  const auto row_bytes = static_cast<std::size_t>(width_) * 3;
  if (!last_input_.empty()) {
    bool same = true;
    for (int yy = 0; yy < height_ && same; ++yy) {
      same = std::memcmp(last_input_.data() + static_cast<std::size_t>(yy) * row_bytes, image.row(yy),
                         row_bytes) == 0;
    }
    if (same) return std::span<const std::uint8_t>(buffer_.data(), encoded_size_);
  }
  auto bytes = encode_new(image);
  if (bytes) {
    encoded_size_ = bytes->size();
    last_input_.resize(row_bytes * static_cast<std::size_t>(height_));  // within capacity
    for (int yy = 0; yy < height_; ++yy) {
      std::memcpy(last_input_.data() + static_cast<std::size_t>(yy) * row_bytes, image.row(yy), row_bytes);
    }
  } else {
    last_input_.clear();
  }
  return bytes;
}

Result<std::span<const std::uint8_t>> FrameEncoder::encode_new(const ImageRgb8& image) noexcept {
  switch (format_) {
    case PixelFormat::yuyv: {
      std::uint8_t* out = buffer_.data();
      for (int yy = 0; yy < height_; ++yy) {
        for (int x = 0; x + 1 < width_; x += 2) {
          int y0 = 0, u0 = 0, v0 = 0, y1 = 0, u1 = 0, v1 = 0;
          rgb_to_yuv(image.pixel(x, yy), y0, u0, v0);
          rgb_to_yuv(image.pixel(x + 1, yy), y1, u1, v1);
          *out++ = clamp_u8(y0);
          *out++ = clamp_u8((u0 + u1 + 1) / 2);
          *out++ = clamp_u8(y1);
          *out++ = clamp_u8((v0 + v1 + 1) / 2);
        }
      }
      return std::span<const std::uint8_t>(buffer_);
    }
    case PixelFormat::rgb24: {
      const auto row = static_cast<std::size_t>(width_) * 3;
      for (int yy = 0; yy < height_; ++yy) {
        std::memcpy(buffer_.data() + static_cast<std::size_t>(yy) * row, image.row(yy), row);
      }
      return std::span<const std::uint8_t>(buffer_);
    }
    case PixelFormat::mjpeg: {
      if (jpeg_ == nullptr) return fail(Error::io_error);
      unsigned char* dst = buffer_.data();
      unsigned long size = buffer_.size();
      // TJFLAG_NOREALLOC: encode into our buffer, sized for the worst case at start.
      if (tjCompress2(static_cast<tjhandle>(jpeg_), image.data.data(), width_,
                      static_cast<int>(image.stride_bytes), height_, TJPF_RGB, &dst, &size, TJSAMP_422,
                      quality_, TJFLAG_NOREALLOC) != 0) {
        return fail(Error::io_error);
      }
      return std::span<const std::uint8_t>(buffer_.data(), size);
    }
  }
  return fail(Error::unsupported);
}

}  // namespace footing::hal
