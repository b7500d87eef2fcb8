#include "footing/platform/image_io.hpp"

#include <png.h>

#include <cctype>
#include <charconv>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

namespace footing::platform {
namespace {

std::unexpected<DetailedError> io_fail(Error code, const std::string& path, const std::string& what) {
  return fail(code, path + ": " + what);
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

// Refuses a declared size before anything is allocated for it.
Detailed<void> check_size(const std::string& path, const char* format, std::uint64_t w, std::uint64_t h) {
  if (w == 0 || h == 0 || w > static_cast<std::uint64_t>(kMaxImageSide) ||
      h > static_cast<std::uint64_t>(kMaxImageSide) || w * h > kMaxImagePixels) {
    return io_fail(w == 0 || h == 0 ? Error::parse_error : Error::capacity_exceeded, path,
                   std::string(format) + " header declares " + std::to_string(w) + "x" + std::to_string(h) +
                       " pixels; the limit is " + std::to_string(kMaxImageSide) + " a side and " +
                       std::to_string(kMaxImagePixels) + " in all");
  }
  return {};
}

// Bytes from the stream's position to the end of the file (the pixel data a header
// promises must be there before it is allocated).
std::uint64_t bytes_left(std::istream& in) {
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return (here < 0 || end < here) ? 0 : static_cast<std::uint64_t>(end - here);
}

struct PnmHeader {
  std::string magic;
  int width = 0, height = 0, maxval = 0;
};

// A whole token of decimal digits, at most `max`; false for anything else ("12abc", "-1").
bool parse_field(const std::string& tok, std::uint64_t max, std::uint64_t& out) {
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc{} && r.ptr == tok.data() + tok.size() && out <= max;
}

Detailed<PnmHeader> read_pnm_header(std::istream& in, const std::string& path) {
  PnmHeader h;
  std::string w, ht, mv;
  if (!read_token(in, h.magic) || !read_token(in, w) || !read_token(in, ht) || !read_token(in, mv)) {
    return io_fail(Error::truncated, path, "netpbm header is incomplete");
  }
  constexpr std::uint64_t kFieldMax = 1ULL << 32;  // larger is out of range whatever it is
  std::uint64_t wv = 0, hv = 0, mvv = 0;
  if (!parse_field(w, kFieldMax, wv) || !parse_field(ht, kFieldMax, hv) || !parse_field(mv, kFieldMax, mvv)) {
    return io_fail(Error::parse_error, path,
                   "netpbm header field '" + w + " " + ht + " " + mv +
                       "' is not three decimal numbers (width height maxval)");
  }
  if (auto ok = check_size(path, "netpbm", wv, hv); !ok) return std::unexpected(ok.error());
  if (mvv < 1 || mvv > 65535) {
    return io_fail(Error::parse_error, path, "netpbm maxval " + mv + " out of range 1..65535");
  }
  h.width = static_cast<int>(wv);
  h.height = static_cast<int>(hv);
  h.maxval = static_cast<int>(mvv);
  return h;
}

Detailed<ImageRgb8> read_ppm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return io_fail(Error::io_error, path, "cannot open for reading");
  auto h = read_pnm_header(in, path);
  if (!h) return std::unexpected(h.error());
  if (h->magic != "P6") return io_fail(Error::unsupported, path, "not a binary PPM (P6)");
  if (h->maxval != 255) return io_fail(Error::unsupported, path, "PPM maxval must be 255");
  const std::uint64_t need =
      std::uint64_t{3} * static_cast<std::uint64_t>(h->width) * static_cast<std::uint64_t>(h->height);
  if (const std::uint64_t have = bytes_left(in); have < need) {
    return io_fail(
        Error::truncated, path,
        "PPM pixel data ends early: " + std::to_string(have) + " of " + std::to_string(need) + " bytes");
  }
  ImageRgb8 img;
  img.resize(h->width, h->height);
  in.read(reinterpret_cast<char*>(img.data.data()), static_cast<std::streamsize>(img.data.size()));
  if (static_cast<std::size_t>(in.gcount()) != img.data.size()) {
    return io_fail(Error::truncated, path, "PPM pixel data ends early");
  }
  return img;
}

// ---- PNG through libpng's full API, so that its own limits can be set. libpng reports
// errors by calling png_error_fn, which must not return: it longjmps back to the setjmp
// of the png_guarded_* step that called libpng. The guarded steps below are C-style (no object with a
// destructor lives in a frame the longjmp skips), which is what makes setjmp/longjmp defined in C++.
struct PngState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = {};
  char warning[120] = {};  // the last warning: often says why the error came
  png_uint_32 width = 0, height = 0;
};

extern "C" void png_error_fn(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngState*>(png_get_error_ptr(png));
  if (st->warning[0] != '\0') {
    std::snprintf(st->message, sizeof st->message, "%s (%s)", msg != nullptr ? msg : "libpng error",
                  st->warning);
  } else {
    std::snprintf(st->message, sizeof st->message, "%s", msg != nullptr ? msg : "libpng error");
  }
  png_longjmp(png, 1);
}
// Damaged ancillary chunks are dropped by libpng and the image is still read.
extern "C" void png_warning_fn(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(st->warning, sizeof st->warning, "%s", msg != nullptr ? msg : "");
}

// The size from the IHDR chunk, which a valid PNG has first (signature 8 bytes, chunk
// length 4, "IHDR", width 4, height 4, big-endian): checked before libpng allocates.
Detailed<void> check_png_ihdr(std::FILE* f, const std::string& path) {
  unsigned char b[24] = {};
  const std::size_t n = std::fread(b, 1, sizeof b, f);
  std::rewind(f);
  if (n < sizeof b || std::memcmp(b + 12, "IHDR", 4) != 0) {
    return io_fail(Error::parse_error, path, "PNG: the first chunk is not a complete IHDR");
  }
  const auto be32 = [](const unsigned char* p) {
    return (std::uint64_t{p[0]} << 24U) | (std::uint64_t{p[1]} << 16U) | (std::uint64_t{p[2]} << 8U) | p[3];
  };
  return check_size(path, "PNG", be32(b + 16), be32(b + 20));
}

// Reads the header (every chunk before the image data) and sets the transformations to
// 8-bit RGB. false: libpng refused the file (message in st).
bool png_guarded_header(PngState& st, std::FILE* f) {
  if (setjmp(png_jmpbuf(st.png)) != 0) return false;
  png_init_io(st.png, f);
  png_read_info(st.png, st.info);
  st.width = png_get_image_width(st.png, st.info);
  st.height = png_get_image_height(st.png, st.info);
  return true;
}

bool png_guarded_transforms(PngState& st) {
  if (setjmp(png_jmpbuf(st.png)) != 0) return false;
  png_set_expand(st.png);  // palette -> RGB, grey < 8 bits -> 8, tRNS -> alpha
  png_set_scale_16(st.png);
  png_set_strip_alpha(st.png);
  png_set_gray_to_rgb(st.png);
  (void)png_set_interlace_handling(st.png);
  png_read_update_info(st.png, st.info);
  if (png_get_rowbytes(st.png, st.info) != 3U * st.width) {
    std::snprintf(st.message, sizeof st.message, "cannot convert to 8-bit RGB");
    return false;
  }
  return true;
}

bool png_guarded_rows(PngState& st, png_bytepp rows) {
  if (setjmp(png_jmpbuf(st.png)) != 0) return false;
  png_read_image(st.png, rows);
  png_read_end(st.png, nullptr);
  return true;
}

Detailed<ImageRgb8> read_png(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) return io_fail(Error::io_error, path, "cannot open for reading");
  PngState st;
  st.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &st, png_error_fn, png_warning_fn);
  if (st.png != nullptr) st.info = png_create_info_struct(st.png);
  struct Destroy {
    PngState& s;
    ~Destroy() { png_destroy_read_struct(&s.png, s.info != nullptr ? &s.info : nullptr, nullptr); }
  } destroy{st};
  if (st.png == nullptr || st.info == nullptr) return io_fail(Error::io_error, path, "PNG: out of memory");
  if (auto ok = check_png_ihdr(f.get(), path); !ok) return std::unexpected(ok.error());
  // libpng refuses a larger IHDR itself (before our check sees it), and no ancillary chunk
  // (iCCP, zTXt, ...) may inflate past 8 MiB.
  png_set_user_limits(st.png, static_cast<png_uint_32>(kMaxImageSide),
                      static_cast<png_uint_32>(kMaxImageSide));
  png_set_chunk_malloc_max(st.png, 8U << 20);
  // The chunk malloc cap does not cover the text, profile and palette-suggestion chunks:
  // libpng 1.6 allocates their declared length (up to 2^31 - 1) before reading a byte,
  // so a 70-byte file declaring a 1.9 GB zTXt reserved 1.9 GB (fuzz_image_io's finding
  // png_ztxt_declared_1_9GB). Footing uses none of them: they are skipped unread.
  static constexpr png_byte kSkipped[] = "iCCP\0sPLT\0tEXt\0zTXt\0iTXt\0eXIf\0";
  png_set_keep_unknown_chunks(st.png, PNG_HANDLE_CHUNK_NEVER, kSkipped, 6);
  if (!png_guarded_header(st, f.get()))
    return io_fail(Error::parse_error, path, std::string("PNG: ") + st.message);
  if (auto ok = check_size(path, "PNG", st.width, st.height); !ok) return std::unexpected(ok.error());
  if (!png_guarded_transforms(st))
    return io_fail(Error::unsupported, path, std::string("PNG: ") + st.message);
  ImageRgb8 img;
  img.resize(static_cast<int>(st.width), static_cast<int>(st.height));
  std::vector<png_bytep> rows(st.height);
  for (png_uint_32 y = 0; y < st.height; ++y) rows[y] = img.row(static_cast<int>(y));
  if (!png_guarded_rows(st, rows.data()))
    return io_fail(Error::parse_error, path, std::string("PNG: ") + st.message);
  return img;
}

}  // namespace

Detailed<ImageRgb8> read_image(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) return io_fail(Error::io_error, path, "cannot open for reading");
  unsigned char magic[8] = {};
  const std::size_t n = std::fread(magic, 1, sizeof magic, f.get());
  f.reset();
  if (n >= 8 && png_sig_cmp(magic, 0, 8) == 0) return read_png(path);
  if (n >= 2 && magic[0] == 'P' && magic[1] == '6') return read_ppm(path);
  return io_fail(Error::unsupported, path, "neither PNG nor binary PPM (P6)");
}

Detailed<void> write_png(const std::string& path, const ImageRgb8& image) {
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

Detailed<void> write_ppm(const std::string& path, const ImageRgb8& image) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return io_fail(Error::io_error, path, "cannot open for writing");
  out << "P6\n" << image.width << ' ' << image.height << "\n255\n";
  for (int y = 0; y < image.height; ++y) {
    out.write(reinterpret_cast<const char*>(image.row(y)), static_cast<std::streamsize>(image.width) * 3);
  }
  if (!out) return io_fail(Error::io_error, path, "write failed");
  return {};
}

Detailed<void> write_pgm16(const std::string& path, const ImageU16& image) {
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

Detailed<ImageU16> read_pgm(const std::string& path) {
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
  if (const std::uint64_t have = bytes_left(in); have < static_cast<std::uint64_t>(count) * bytes_per) {
    return io_fail(Error::truncated, path,
                   "PGM pixel data ends early: " + std::to_string(have) + " of " +
                       std::to_string(count * bytes_per) + " bytes");
  }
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
