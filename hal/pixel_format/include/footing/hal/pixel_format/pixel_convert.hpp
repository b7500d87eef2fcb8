// Pure parts of the V4L2 camera backend: pixel conversions into ImageRgb8, the MJPEG
// decoder, sequence-gap counting and timestamp conversion. No I/O, no clock reads.
// Unit-tested on the host (tests/hal_pixel_format); the simulated camera uses the same code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/core/image.hpp"

namespace footing::hal {

enum class PixelFormat : std::uint8_t {
  yuyv,   // V4L2_PIX_FMT_YUYV: 4:2:2, Y0 U Y1 V, BT.601 limited range
  mjpeg,  // V4L2_PIX_FMT_MJPEG (or JPEG): one JPEG image per buffer
  rgb24,  // V4L2_PIX_FMT_RGB24: R G B bytes
};

[[nodiscard]] constexpr const char* to_string(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::yuyv: return "YUYV";
    case PixelFormat::mjpeg: return "MJPEG";
    case PixelFormat::rgb24: return "RGB24";
  }
  return "unknown";
}

// The V4L2 fourcc of a format ('YUYV', 'MJPG', 'RGB3'), and back (false: unknown).
[[nodiscard]] constexpr std::uint32_t fourcc_of(PixelFormat f) noexcept {
  auto code = [](char a, char b, char c, char d) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8U) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16U) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24U);
  };
  switch (f) {
    case PixelFormat::yuyv: return code('Y', 'U', 'Y', 'V');
    case PixelFormat::mjpeg: return code('M', 'J', 'P', 'G');
    case PixelFormat::rgb24: return code('R', 'G', 'B', '3');
  }
  return 0;
}
[[nodiscard]] constexpr bool pixel_format_of(std::uint32_t fourcc, PixelFormat& out) noexcept {
  for (const PixelFormat f : {PixelFormat::yuyv, PixelFormat::mjpeg, PixelFormat::rgb24}) {
    if (fourcc_of(f) == fourcc) {
      out = f;
      return true;
    }
  }
  return false;
}

// YUYV -> RGB8 (BT.601, limited range, integer arithmetic). `src` holds out.height rows
// of src_stride_bytes (>= 2 * out.width) each. `out` must already have its size (the
// frame's width and height; width even): never allocates. Error::truncated if src is
// shorter than the image, Error::invalid_argument for an odd width or a short stride.
// O(width * height).
Status yuyv_to_rgb8(std::span<const std::uint8_t> src, std::size_t src_stride_bytes, ImageRgb8& out) noexcept;

// RGB24 -> RGB8: a row-by-row copy; same contract as yuyv_to_rgb8 (stride >= 3 * width).
Status rgb24_to_rgb8(std::span<const std::uint8_t> src, std::size_t src_stride_bytes, ImageRgb8& out) noexcept;

// Decodes JPEG images (MJPEG frames) into an ImageRgb8 of the expected size with
// libturbojpeg. The decoder handle is created once, in the constructor. libjpeg-turbo
// allocates its working memory inside each decode (its own pools, freed before return):
// the one documented exception to "no allocation in the loop". Not thread-safe: one
// decoder per stream.
class MjpegDecoder {
 public:
  MjpegDecoder() noexcept;
  ~MjpegDecoder();
  MjpegDecoder(const MjpegDecoder&) = delete;
  MjpegDecoder& operator=(const MjpegDecoder&) = delete;

  // ok: `out` (already sized) holds the picture. Error::parse_error: not a JPEG or
  // corrupt; Error::unsupported: its size differs from out's; Error::io_error: no
  // decoder (turbojpeg could not be initialised).
  Status decode(std::span<const std::uint8_t> jpeg, ImageRgb8& out) noexcept;

 private:
  void* handle_ = nullptr;  // tjhandle
};

// Bytes per row of a tightly packed frame (YUYV 2, RGB24 3 per pixel; MJPEG has no rows:
// 0): the stride to assume when the device or a recording gives none.
[[nodiscard]] constexpr std::size_t packed_stride_bytes(PixelFormat f, int width) noexcept {
  const auto w = static_cast<std::size_t>(width < 0 ? 0 : width);
  switch (f) {
    case PixelFormat::yuyv: return 2U * w;
    case PixelFormat::rgb24: return 3U * w;
    case PixelFormat::mjpeg: return 0;
  }
  return 0;
}

// One frame as the device delivers it into `out` (already sized): the conversion of the
// V4L2 camera, the simulated camera and a replay alike. `stride_bytes` is ignored for
// MJPEG. Errors as yuyv_to_rgb8, rgb24_to_rgb8 and MjpegDecoder::decode give them.
Status decode_frame(PixelFormat format, std::span<const std::uint8_t> src, std::size_t stride_bytes,
                    MjpegDecoder& mjpeg, ImageRgb8& out) noexcept;

// Counts frames lost between consecutive V4L2 sequence numbers (a 32-bit counter that
// wraps). The first frame after reset() counts no loss; a sequence that goes backwards
// (the driver restarted its count) counts no loss and restarts tracking. O(1).
class SequenceTracker {
 public:
  // Returns how many frames were skipped before `sequence`.
  std::uint32_t observe(std::uint32_t sequence) noexcept;
  void reset() noexcept { have_last_ = false; }

 private:
  std::uint32_t last_ = 0;
  bool have_last_ = false;
};

// A V4L2 buffer timestamp (struct timeval on CLOCK_MONOTONIC) in nanoseconds.
[[nodiscard]] constexpr Nanoseconds timeval_to_ns(std::int64_t tv_sec, std::int64_t tv_usec) noexcept {
  return tv_sec * kNsPerS + tv_usec * kNsPerUs;
}

}  // namespace footing::hal
