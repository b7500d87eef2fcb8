#include "footing/hal/pixel_format/pixel_convert.hpp"

#include <turbojpeg.h>

#include <array>
#include <cstring>

namespace footing::hal {

namespace {

constexpr std::uint8_t clamp_u8(int v) noexcept {
  return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
}

Status check_source(std::size_t src_bytes, std::size_t stride, std::size_t min_stride,
                    const ImageRgb8& out) noexcept {
  if (out.empty() || out.data.size() < out.stride_bytes * static_cast<std::size_t>(out.height)) {
    return fail(Error::invalid_argument);
  }
  if (stride < min_stride) return fail(Error::invalid_argument);
  // The last row needs only its pixels, not the full stride. The stride comes from a
  // device or a recording: compare by division, as stride * (height - 1) can overflow a
  // 32-bit size_t (armhf) and pass a short buffer.
  if (src_bytes < min_stride) return fail(Error::truncated);
  const auto rows_before_last = static_cast<std::size_t>(out.height - 1);
  if (rows_before_last > 0 && stride > (src_bytes - min_stride) / rows_before_last)
    return fail(Error::truncated);
  return ok();
}

// BT.601 limited range, 8-bit fixed point (coefficients * 256), by table: the products of
// each byte and the clamp of each sum are looked up (about half the instructions of the
// arithmetic, 11.5 M a 640x480 frame before; docs/segmentation.md, "Instruction budget").
// The tables hold exactly what the arithmetic gave: every (Y, U, V) decodes as before.
struct YuyvTables {
  // (sum >> 8) of any table sum lies in [-277, 534]: clamp covers [kLow, kHigh).
  static constexpr int kLow = -512, kHigh = 768;
  std::array<int, 256> luma{}, r_v{}, g_u{}, g_v{}, b_u{};
  std::array<std::uint8_t, kHigh - kLow> clamp{};
};

constexpr YuyvTables make_yuyv_tables() noexcept {
  YuyvTables t;
  for (int i = 0; i < 256; ++i) {
    const auto k = static_cast<std::size_t>(i);
    t.luma[k] = 298 * (i - 16);
    t.r_v[k] = 409 * (i - 128) + 128;
    t.g_u[k] = -100 * (i - 128);
    t.g_v[k] = -208 * (i - 128) + 128;
    t.b_u[k] = 516 * (i - 128) + 128;
  }
  for (int v = YuyvTables::kLow; v < YuyvTables::kHigh; ++v) {
    t.clamp[static_cast<std::size_t>(v - YuyvTables::kLow)] = clamp_u8(v);
  }
  return t;
}

constexpr YuyvTables kYuyv = make_yuyv_tables();

}  // namespace

Status yuyv_to_rgb8(std::span<const std::uint8_t> src, std::size_t src_stride_bytes,
                    ImageRgb8& out) noexcept {
  if (out.width % 2 != 0) return fail(Error::invalid_argument);
  const std::size_t w = static_cast<std::size_t>(out.width);
  if (auto st = check_source(src.size(), src_stride_bytes, 2 * w, out); !st) return st;
  const std::uint8_t* clamp = kYuyv.clamp.data();
  auto at = [clamp](int sum) noexcept {
    return clamp[static_cast<std::size_t>((sum >> 8) - YuyvTables::kLow)];
  };
  for (int y = 0; y < out.height; ++y) {
    const std::uint8_t* s = src.data() + static_cast<std::size_t>(y) * src_stride_bytes;
    std::uint8_t* d = out.row(y);
    for (std::size_t x = 0; x < w; x += 2, s += 4, d += 6) {
      const int r_off = kYuyv.r_v[s[3]];
      const int g_off = kYuyv.g_u[s[1]] + kYuyv.g_v[s[3]];
      const int b_off = kYuyv.b_u[s[1]];
      const int c0 = kYuyv.luma[s[0]];
      const int c1 = kYuyv.luma[s[2]];
      d[0] = at(c0 + r_off);
      d[1] = at(c0 + g_off);
      d[2] = at(c0 + b_off);
      d[3] = at(c1 + r_off);
      d[4] = at(c1 + g_off);
      d[5] = at(c1 + b_off);
    }
  }
  return ok();
}

Status rgb24_to_rgb8(std::span<const std::uint8_t> src, std::size_t src_stride_bytes,
                     ImageRgb8& out) noexcept {
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(out.width);
  if (auto st = check_source(src.size(), src_stride_bytes, row_bytes, out); !st) return st;
  for (int y = 0; y < out.height; ++y) {
    std::memcpy(out.row(y), src.data() + static_cast<std::size_t>(y) * src_stride_bytes, row_bytes);
  }
  return ok();
}

MjpegDecoder::MjpegDecoder() noexcept : handle_(tjInitDecompress()) {}

MjpegDecoder::~MjpegDecoder() {
  if (handle_ != nullptr) tjDestroy(static_cast<tjhandle>(handle_));
}

Status MjpegDecoder::decode(std::span<const std::uint8_t> jpeg, ImageRgb8& out) noexcept {
  if (handle_ == nullptr) return fail(Error::io_error);
  if (out.empty() || jpeg.empty()) return fail(jpeg.empty() ? Error::parse_error : Error::invalid_argument);
  auto* h = static_cast<tjhandle>(handle_);
  int w = 0;
  int hgt = 0;
  int subsamp = 0;
  int colorspace = 0;
  // turbojpeg's API takes a non-const buffer in older versions; it does not write to it.
  auto* buf = const_cast<unsigned char*>(jpeg.data());
  const auto size = static_cast<unsigned long>(jpeg.size());
  const bool header_ok = tjDecompressHeader3(h, buf, size, &w, &hgt, &subsamp, &colorspace) == 0;
  if (header_ok && (w != out.width || hgt != out.height)) return fail(Error::unsupported);
  if (!header_ok || tjDecompress2(h, buf, size, out.data.data(), out.width,
                                  static_cast<int>(out.stride_bytes), out.height, TJPF_RGB, 0) != 0) {
    // libjpeg-turbo 2.1 leaves the handle mid-state after a corrupt or truncated image,
    // and every later decode on it fails: start a fresh handle. Allocates, on this error
    // path only (tests/hal_sim_camera covers the recovery).
    tjDestroy(h);
    handle_ = tjInitDecompress();
    return fail(Error::parse_error);
  }
  return ok();
}

Status decode_frame(PixelFormat format, std::span<const std::uint8_t> src, std::size_t stride_bytes,
                    MjpegDecoder& mjpeg, ImageRgb8& out) noexcept {
  switch (format) {
    case PixelFormat::yuyv: return yuyv_to_rgb8(src, stride_bytes, out);
    case PixelFormat::rgb24: return rgb24_to_rgb8(src, stride_bytes, out);
    case PixelFormat::mjpeg: return mjpeg.decode(src, out);
  }
  return fail(Error::unsupported);
}

std::uint32_t SequenceTracker::observe(std::uint32_t sequence) noexcept {
  std::uint32_t lost = 0;
  if (have_last_) {
    const std::uint32_t step = sequence - last_;  // modulo 2^32: wraps correctly
    // A step of 0 or one that looks like more than half the range is a restart.
    if (step != 0 && step < 0x80000000U) lost = step - 1;
  }
  last_ = sequence;
  have_last_ = true;
  return lost;
}

}  // namespace footing::hal
