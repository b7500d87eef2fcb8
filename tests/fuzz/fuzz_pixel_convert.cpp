// libFuzzer target: the camera frame decode (pixel_convert.cpp): YUYV, RGB24 and MJPEG
// into an ImageRgb8, as the V4L2 camera, the simulated camera and a replay call it.
// Input: [format % 3, width - 1, height - 1, stride - packed stride + 8] then the frame.
// Properties: the output image keeps its size (never reallocated); YUYV/RGB24 succeed
// exactly when the documented conditions hold (even width, stride, enough bytes) and an
// RGB24 success copies the rows; after any MJPEG input, corrupt or not, the same
// decoder still decodes a good JPEG correctly (libjpeg-turbo's handle recovery).
#include <turbojpeg.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "footing/hal/pixel_format/pixel_convert.hpp"

using namespace footing;
using namespace footing::hal;

namespace {

MjpegDecoder* g_decoder = nullptr;
std::vector<std::uint8_t> g_good_jpeg;  // 16x8, made at start-up
ImageRgb8 g_good_out;

std::vector<std::uint8_t> make_jpeg(int w, int h) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 37);
  tjhandle t = tjInitCompress();
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  if (t == nullptr || tjCompress2(t, rgb.data(), w, w * 3, h, TJPF_RGB, &buf, &size, TJSAMP_420, 90, 0) != 0)
    std::abort();
  std::vector<std::uint8_t> out(buf, buf + size);
  tjFree(buf);
  tjDestroy(t);
  return out;
}

bool expect_ok(PixelFormat f, std::size_t src_bytes, std::size_t stride, int w, int h) {
  const std::size_t min_stride = (f == PixelFormat::yuyv ? 2U : 3U) * static_cast<std::size_t>(w);
  if (f == PixelFormat::yuyv && w % 2 != 0) return false;
  if (stride < min_stride) return false;
  return src_bytes >= stride * static_cast<std::size_t>(h - 1) + min_stride;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_decoder = new MjpegDecoder();
  g_good_jpeg = make_jpeg(16, 8);
  g_good_out.resize(16, 8);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const auto format = static_cast<PixelFormat>(data[0] % 3);
  const int w = 1 + data[1] % 64;
  const int h = 1 + data[2] % 64;
  const std::size_t packed = packed_stride_bytes(format, w);
  const long long adj = static_cast<long long>(data[3]) - 8;
  const std::size_t stride =
      adj < 0 && static_cast<std::size_t>(-adj) > packed ? 0 : packed + static_cast<std::size_t>(adj);
  const std::span<const std::uint8_t> src(data + 4, size - 4);

  ImageRgb8 out;
  out.resize(w, h);
  const std::uint8_t* before = out.data.data();
  const Status st = decode_frame(format, src, stride, *g_decoder, out);
  if (out.width != w || out.height != h || out.stride_bytes != 3U * static_cast<std::size_t>(w) ||
      out.data.size() != out.stride_bytes * static_cast<std::size_t>(h) || out.data.data() != before) {
    std::abort();
  }
  if (format == PixelFormat::mjpeg) {
    // Whatever that input did to the decoder, a good frame must still decode, and the
    // same way every time.
    ImageRgb8 a = g_good_out;
    if (!g_decoder->decode(g_good_jpeg, a)) std::abort();
    ImageRgb8 b = g_good_out;
    if (!g_decoder->decode(g_good_jpeg, b) || a.data != b.data) std::abort();
    return 0;
  }
  if (static_cast<bool>(st) != expect_ok(format, src.size(), stride, w, h)) std::abort();
  if (st && format == PixelFormat::rgb24) {
    for (int y = 0; y < h; ++y) {
      if (std::memcmp(out.row(y), src.data() + static_cast<std::size_t>(y) * stride,
                      3U * static_cast<std::size_t>(w)) != 0) {
        std::abort();
      }
    }
  }
  return 0;
}
