// libFuzzer target: the image readers (image_io.cpp): read_image (PNG via libpng, P6 PPM)
// and read_pgm (P5). image_io reads files only, so the input goes into a memfd that the
// readers open by its /proc/self/fd path: the real file path, no temporary files.
// Properties: a decoded image has a positive size and exactly stride * height bytes; a
// PPM or PGM that decodes writes back and reads again to the same pixels. libFuzzer's
// -malloc_limit_mb (default: the 2 GB RSS limit) turns a header that makes the reader
// allocate without bound into a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "footing/platform/image_io.hpp"

using namespace footing::platform;

namespace {

int g_in = -1;
int g_out = -1;
std::string g_in_path;
std::string g_out_path;

void fill(int fd, const std::uint8_t* data, std::size_t size) {
  if (::ftruncate(fd, 0) != 0) std::abort();
  if (size > 0 && ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
}

void check_rgb(const footing::ImageRgb8& img) {
  if (img.width <= 0 || img.height <= 0) std::abort();
  if (img.stride_bytes != 3U * static_cast<std::size_t>(img.width)) std::abort();
  if (img.data.size() != img.stride_bytes * static_cast<std::size_t>(img.height)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_in = ::memfd_create("footing-fuzz-image-in", MFD_CLOEXEC);
  g_out = ::memfd_create("footing-fuzz-image-out", MFD_CLOEXEC);
  if (g_in < 0 || g_out < 0) std::abort();
  g_in_path = "/proc/self/fd/" + std::to_string(g_in);
  g_out_path = "/proc/self/fd/" + std::to_string(g_out);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fill(g_in, data, size);
  if (const auto img = read_image(g_in_path)) {
    check_rgb(*img);
    if (size >= 2 && data[0] == 'P' && data[1] == '6') {
      fill(g_out, nullptr, 0);
      if (!write_ppm(g_out_path, *img)) std::abort();
      const auto back = read_image(g_out_path);
      if (!back || back->width != img->width || back->height != img->height || back->data != img->data)
        std::abort();
    }
  } else if (img.error().message.empty()) {
    std::abort();
  }
  if (const auto pgm = read_pgm(g_in_path)) {
    if (pgm->width <= 0 || pgm->height <= 0) std::abort();
    if (pgm->data.size() != static_cast<std::size_t>(pgm->width) * static_cast<std::size_t>(pgm->height))
      std::abort();
    fill(g_out, nullptr, 0);
    if (!write_pgm16(g_out_path, *pgm)) std::abort();
    const auto back = read_pgm(g_out_path);
    if (!back || back->width != pgm->width || back->height != pgm->height || back->data != pgm->data)
      std::abort();
  } else if (pgm.error().message.empty()) {
    std::abort();
  }
  return 0;
}
