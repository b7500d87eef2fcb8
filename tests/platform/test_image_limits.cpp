// Image files are checked against their header before anything is allocated (issue 18):
// crafted PNG/PPM/PGM headers declaring huge sizes, truncated and corrupt PNGs, and the
// PNG colour conversions of the libpng read path. The PNGs are built here byte by byte
// (stored deflate blocks, so no zlib is needed).
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "footing/platform/image_io.hpp"

namespace fp = footing::platform;
using footing::Error;
using Bytes = std::vector<std::uint8_t>;

namespace {

std::string temp_path(const std::string& name) {
  return std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/footing_limits_" + name;
}

void write_file(const std::string& path, const Bytes& b) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
void write_file(const std::string& path, const std::string& s) {
  std::ofstream(path, std::ios::binary) << s;
}

std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320U & (0U - (c & 1U)));
  }
  return c ^ 0xFFFFFFFFU;
}

void be32(Bytes& out, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void chunk(Bytes& png, const char* type, const Bytes& data) {
  be32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png.size();
  png.insert(png.end(), type, type + 4);
  png.insert(png.end(), data.begin(), data.end());
  be32(png, crc32(png.data() + start, png.size() - start));
}

// zlib stream of one stored (uncompressed) deflate block.
Bytes zlib_stored(const Bytes& raw) {
  Bytes z = {0x78, 0x01, 0x01};
  const auto n = static_cast<std::uint16_t>(raw.size());
  z.push_back(static_cast<std::uint8_t>(n & 0xFF));
  z.push_back(static_cast<std::uint8_t>(n >> 8));
  z.push_back(static_cast<std::uint8_t>(~n & 0xFF));
  z.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xFF));
  z.insert(z.end(), raw.begin(), raw.end());
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t v : raw) {
    a = (a + v) % 65521U;
    b = (b + a) % 65521U;
  }
  be32(z, (b << 16) | a);
  return z;
}

// A PNG with the given IHDR and scanlines (each already starting with its filter byte).
Bytes make_png(std::uint32_t w, std::uint32_t h, std::uint8_t depth, std::uint8_t colour,
               const Bytes& scanlines, const std::vector<std::pair<const char*, Bytes>>& extra = {}) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  Bytes ihdr;
  be32(ihdr, w);
  be32(ihdr, h);
  ihdr.insert(ihdr.end(), {depth, colour, 0, 0, 0});
  chunk(png, "IHDR", ihdr);
  for (const auto& [type, data] : extra) chunk(png, type, data);
  if (!scanlines.empty()) chunk(png, "IDAT", zlib_stored(scanlines));
  chunk(png, "IEND", {});
  return png;
}

footing::Detailed<footing::ImageRgb8> read_bytes(const std::string& name, const Bytes& b) {
  const auto path = temp_path(name);
  write_file(path, b);
  auto r = fp::read_image(path);
  std::remove(path.c_str());
  return r;
}

}  // namespace

TEST_CASE("a PNG header declaring a huge image is refused before allocation", "[image][limits]") {
  struct Case {
    std::uint32_t w, h;
  };
  for (const Case c :
       {Case{100000, 100000}, Case{20000, 20000}, Case{8193, 1}, Case{1, 8193}, Case{8192, 4097}}) {
    const auto path = temp_path("huge.png");
    write_file(path, make_png(c.w, c.h, 8, 2, {}));  // 57 bytes: IHDR and IEND only
    const auto r = fp::read_image(path);
    INFO(c.w << "x" << c.h);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().code == Error::capacity_exceeded);
    CHECK(r.error().message.find(path) != std::string::npos);
    CHECK(r.error().message.find(std::to_string(c.w) + "x" + std::to_string(c.h)) != std::string::npos);
    std::remove(path.c_str());
  }
}

TEST_CASE("a PPM or PGM header declaring a huge image is refused before allocation", "[image][limits]") {
  const auto path = temp_path("huge.pnm");
  write_file(path, std::string("P6 65535 65535 255\n"));  // the 20-byte header alone
  auto r = fp::read_image(path);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == Error::capacity_exceeded);
  CHECK(r.error().message.find(path) != std::string::npos);
  CHECK(r.error().message.find("65535x65535") != std::string::npos);

  write_file(path, std::string("P5\n70000 2\n65535\n"));
  auto g = fp::read_pgm(path);
  REQUIRE_FALSE(g.has_value());
  CHECK(g.error().code == Error::capacity_exceeded);

  // Within the limits but the data is not there: refused from the file size, not after
  // allocating 48 MB.
  write_file(path, std::string("P6 8000 2000 255\nabc"));
  r = fp::read_image(path);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == Error::truncated);
  CHECK(r.error().message.find("3 of 48000000 bytes") != std::string::npos);
  write_file(path, std::string("P5 300 300 65535\n"));
  g = fp::read_pgm(path);
  REQUIRE_FALSE(g.has_value());
  CHECK(g.error().code == Error::truncated);

  // Fields must be whole decimal numbers.
  for (const char* bad :
       {"P6 12abc 4 255\n", "P6 -4 4 255\n", "P6 4 4 99999999999999999999\n", "P6 0 4 255\n"}) {
    write_file(path, std::string(bad) + std::string(48, 'x'));
    r = fp::read_image(path);
    INFO(bad);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().code == Error::parse_error);
  }
  std::remove(path.c_str());
}

TEST_CASE("PNG colour types convert to 8-bit RGB", "[image][png]") {
  SECTION("grey 8-bit") {
    const auto r = read_bytes("grey.png", make_png(2, 1, 8, 0, {0, 10, 200}));
    REQUIRE(r.has_value());
    CHECK(r->data == Bytes{10, 10, 10, 200, 200, 200});
  }
  SECTION("palette with transparency: alpha dropped") {
    const auto r = read_bytes(
        "pal.png", make_png(2, 1, 8, 3, {0, 1, 0}, {{"PLTE", {1, 2, 3, 250, 251, 252}}, {"tRNS", {0, 128}}}));
    REQUIRE(r.has_value());
    CHECK(r->data == Bytes{250, 251, 252, 1, 2, 3});
  }
  SECTION("RGBA 8-bit: alpha dropped") {
    const auto r = read_bytes("rgba.png", make_png(1, 2, 8, 6, {0, 9, 8, 7, 0, 0, 5, 6, 7, 255}));
    REQUIRE(r.has_value());
    CHECK(r->data == Bytes{9, 8, 7, 5, 6, 7});
  }
  SECTION("RGB 16-bit: scaled to 8") {
    const auto r = read_bytes("rgb16.png", make_png(1, 1, 16, 2, {0, 0xFF, 0xFF, 0x00, 0x00, 0x80, 0x00}));
    REQUIRE(r.has_value());
    CHECK(r->data == Bytes{255, 0, 128});
  }
  SECTION("grey 1-bit") {
    const auto r = read_bytes("grey1.png", make_png(3, 1, 1, 0, {0, 0b10100000}));
    REQUIRE(r.has_value());
    CHECK(r->data == Bytes{255, 255, 255, 0, 0, 0, 255, 255, 255});
  }
}

TEST_CASE("truncated and corrupt PNGs are errors naming the file, never a crash", "[image][png]") {
  Bytes lines;
  for (int y = 0; y < 4; ++y) {
    lines.push_back(0);
    for (int x = 0; x < 12; ++x) lines.push_back(static_cast<std::uint8_t>(x * 20 + y));
  }
  const Bytes good = make_png(4, 4, 8, 2, lines);
  REQUIRE(read_bytes("good.png", good).has_value());

  const auto path = temp_path("cut.png");
  for (std::size_t len = 8; len < good.size() - 12; ++len) {  // cut anywhere before IEND
    write_file(path, Bytes(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(len)));
    const auto r = fp::read_image(path);
    INFO("length " << len);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find(path) != std::string::npos);
  }
  // Every byte flipped in turn: read or refused, under ASan without a report.
  std::size_t refused = 0;
  for (std::size_t i = 8; i < good.size(); ++i) {
    Bytes bad = good;
    bad[i] ^= 0x5A;
    write_file(path, bad);
    const auto r = fp::read_image(path);
    if (!r) {
      ++refused;
      CHECK_FALSE(r.error().message.empty());
    } else {
      CHECK(r->width * r->height <= 64);
    }
  }
  CHECK(refused > 0);
  // An IHDR that is not the first chunk is not a PNG.
  Bytes no_ihdr = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  chunk(no_ihdr, "IEND", {});
  write_file(path, no_ihdr);
  const auto r = fp::read_image(path);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == Error::parse_error);
  std::remove(path.c_str());
}
