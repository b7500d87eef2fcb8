#include "footing/platform/image_io.hpp"

#include <png.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

namespace footing::platform {
namespace {

std::unexpected<ImageIoError> io_fail(Error code, const std::string& path, const std::string& what) {
  return std::unexpected(ImageIoError{code, path + ": " + what});
}

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Reads one netpbm header token, skipping white space and '#' comments.
bool read_token(std::istream& in, std::string& tok) {
  tok.clear();
  int c = in.get();
  while (c != EOF) {
    if (c == '#') {
      while (c != EOF && c != '\n') c = in.get();
    } else if (std::isspace(c) != 0) {
      c = in.get();
    } else {
      break;
    }
  }
  while (c != EOF && std::isspace(c) == 0 && c != '#') {
    tok.push_back(static_cast<char>(c));
    c = in.get();
  }
  return !tok.empty();  // the single white-space byte after maxval has been consumed
}

struct PnmHeader {
  std::string magic;
  int width = 0, height = 0, maxval = 0;
};

IoResult<PnmHeader> read_pnm_header(std::istream& in, const std::string& path) {
  PnmHeader h;
  std::string w, ht, mv;
  if (!read_token(in, h.magic) || !read_token(in, w) || !read_token(in, ht) || !read_token(in, mv)) {
    return io_fail(Error::truncated, path, "netpbm header is incomplete");
  }
  try {
    h.width = std::stoi(w);
    h.height = std::stoi(ht);
    h.maxval = std::stoi(mv);
  } catch (...) {
    return io_fail(Error::parse_error, path, "netpbm header has a non-numeric field");
  }
  if (h.width <= 0 || h.height <= 0 || h.width > 65535 || h.height > 65535) {
    return io_fail(Error::parse_error, path, "netpbm size " + w + "x" + ht + " out of range");
  }
  if (h.maxval < 1 || h.maxval > 65535) {
    return io_fail(Error::parse_error, path, "netpbm maxval " + mv + " out of range 1..65535");
  }
  return h;
}

IoResult<ImageRgb8> read_ppm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  auto h = read_pnm_header(in, path);
  if (!h) return std::unexpected(h.error());
  if (h->magic != "P6") return io_fail(Error::unsupported, path, "not a binary PPM (P6)");
  if (h->maxval != 255) return io_fail(Error::unsupported, path, "PPM maxval must be 255");
  ImageRgb8 img;
  img.resize(h->width, h->height);
  in.read(reinterpret_cast<char*>(img.data.data()), static_cast<std::streamsize>(img.data.size()));
  if (static_cast<std::size_t>(in.gcount()) != img.data.size()) {
    return io_fail(Error::truncated, path, "PPM pixel data ends early");
  }
  return img;
}

IoResult<ImageRgb8> read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    return io_fail(Error::parse_error, path, std::string("PNG: ") + png.message);
  }
  png.format = PNG_FORMAT_RGB;
  ImageRgb8 img;
  img.resize(static_cast<int>(png.width), static_cast<int>(png.height));
  if (png_image_finish_read(&png, nullptr, img.data.data(), static_cast<png_int_32>(img.stride_bytes), nullptr) == 0) {
    std::string msg = png.message;
    png_image_free(&png);
    return io_fail(Error::parse_error, path, "PNG: " + msg);
  }
  return img;
}

}  // namespace

IoResult<ImageRgb8> read_image(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) return io_fail(Error::io_error, path, "cannot open for reading");
  unsigned char magic[8] = {};
  const std::size_t n = std::fread(magic, 1, sizeof magic, f.get());
  f.reset();
  if (n >= 8 && png_sig_cmp(magic, 0, 8) == 0) return read_png(path);
  if (n >= 2 && magic[0] == 'P' && magic[1] == '6') return read_ppm(path);
  return io_fail(Error::unsupported, path, "neither PNG nor binary PPM (P6)");
}

IoResult<void> write_png(const std::string& path, const ImageRgb8& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (png_image_write_to_file(&png, path.c_str(), 0, image.data.data(),
                              static_cast<png_int_32>(image.stride_bytes), nullptr) == 0) {
    return io_fail(Error::io_error, path, std::string("PNG write: ") + png.message);
  }
  return {};
}

IoResult<void> write_ppm(const std::string& path, const ImageRgb8& image) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return io_fail(Error::io_error, path, "cannot open for writing");
  out << "P6\n" << image.width << ' ' << image.height << "\n255\n";
  for (int y = 0; y < image.height; ++y) {
    out.write(reinterpret_cast<const char*>(image.row(y)), static_cast<std::streamsize>(image.width) * 3);
  }
  if (!out) return io_fail(Error::io_error, path, "write failed");
  return {};
}

IoResult<void> write_pgm16(const std::string& path, const ImageU16& image) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return io_fail(Error::io_error, path, "cannot open for writing");
  out << "P5\n" << image.width << ' ' << image.height << "\n65535\n";
  std::vector<char> buf(image.data.size() * 2);
  for (std::size_t i = 0; i < image.data.size(); ++i) {
    buf[2 * i] = static_cast<char>(image.data[i] >> 8);
    buf[2 * i + 1] = static_cast<char>(image.data[i] & 0xFF);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out) return io_fail(Error::io_error, path, "write failed");
  return {};
}

IoResult<ImageU16> read_pgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return io_fail(Error::io_error, path, "cannot open for reading");
  auto h = read_pnm_header(in, path);
  if (!h) return std::unexpected(h.error());
  if (h->magic != "P5") return io_fail(Error::unsupported, path, "not a binary PGM (P5)");
  ImageU16 img;
  img.width = h->width;
  img.height = h->height;
  const std::size_t count = static_cast<std::size_t>(h->width) * static_cast<std::size_t>(h->height);
  const std::size_t bytes_per = h->maxval > 255 ? 2 : 1;
  std::vector<unsigned char> buf(count * bytes_per);
  in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  if (static_cast<std::size_t>(in.gcount()) != buf.size()) {
    return io_fail(Error::truncated, path, "PGM pixel data ends early");
  }
  img.data.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    img.data[i] = bytes_per == 2 ? static_cast<std::uint16_t>((buf[2 * i] << 8) | buf[2 * i + 1]) : buf[i];
  }
  return img;
}

}  // namespace footing::platform
