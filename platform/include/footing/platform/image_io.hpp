// Image files: PNG (libpng) and binary netpbm (P5 PGM, P6 PPM). Errors name the file and
// what was wrong with it. Formats are documented in docs/file-formats.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "footing/core/detailed_error.hpp"
#include "footing/core/image.hpp"

namespace footing::platform {

// Errors are DetailedErrors whose message starts with the file ("labels.pgm: maxval 70000
// out of range").

// Largest image any reader accepts, checked against the file's header before anything is
// allocated (a 120-byte PNG may declare 100000 x 100000): at most kMaxImageSide pixels a
// side and kMaxImagePixels in all (8192 x 4096, 96 MiB as RGB; a UVC camera's largest
// mode is 4096 x 2160). Larger is Error::capacity_exceeded. docs/file-formats.md, "Images".
inline constexpr int kMaxImageSide = 8192;
inline constexpr std::uint64_t kMaxImagePixels = 8192ULL * 4096ULL;

// Reads an 8-bit RGB image from PNG (grey, palette and 16-bit are converted, alpha is
// dropped) or P6 PPM, chosen by the file's magic bytes, not its name. Every libpng error
// and warning-turned-error is a value here (never a longjmp or abort out of this call).
Detailed<ImageRgb8> read_image(const std::string& path);

Detailed<void> write_png(const std::string& path, const ImageRgb8& image);
Detailed<void> write_ppm(const std::string& path, const ImageRgb8& image);

// A 16-bit grey image (segment ids), row-major, width*height values.
struct ImageU16 {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> data;
};

// P5 PGM with maxval 65535 (big-endian samples, as netpbm specifies).
Detailed<void> write_pgm16(const std::string& path, const ImageU16& image);
// Reads P5 PGM with any maxval from 1 to 65535 (size limits as read_image).
Detailed<ImageU16> read_pgm(const std::string& path);

}  // namespace footing::platform
