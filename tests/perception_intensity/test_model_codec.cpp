// Model files: round trip, and refusal of every corruption.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "footing/intensity/model_codec.hpp"

using namespace footing;
using namespace footing::intensity;

namespace {

IntensityModel small_model() {
  IntensityModel m;
  m.range_lo_m = 0.5;
  m.bin_m = 0.01;
  m.bin_count = 3;
  m.min_per_bin = 500;
  m.max_borrow_bins = 5;
  const Family families[] = {Family::normal, Family::gamma, Family::weibull};
  for (const char* name : {"grass", "asphalt"}) {
    MaterialModel mat;
    mat.name = name;
    mat.terrain = terrain_for_material_name(name);
    for (std::uint32_t b = 0; b < 3; ++b) {
      BinModel bin;
      bin.n_own = 600 + b;
      bin.n_fit = 700 + b;
      bin.borrow_bins = static_cast<std::uint16_t>(b);
      bin.valid = b != 2;
      bin.mean = 1000.0 + b;
      bin.stddev = 40.0;
      bin.dist = Distribution{families[b], 2.0 + b, 300.0};
      bin.ks = 0.01;
      mat.bins.push_back(bin);
    }
    m.materials.push_back(mat);
  }
  return m;
}

}  // namespace

TEST_CASE("a model survives encode and decode unchanged", "[intensity][codec]") {
  const IntensityModel m = small_model();
  const auto bytes = encode_model(m);
  const auto back = decode_model(bytes);
  REQUIRE(back.has_value());
  CHECK(back->range_lo_m == m.range_lo_m);
  CHECK(back->bin_m == m.bin_m);
  CHECK(back->bin_count == m.bin_count);
  CHECK(back->min_per_bin == m.min_per_bin);
  CHECK(back->max_borrow_bins == m.max_borrow_bins);
  REQUIRE(back->materials.size() == 2);
  CHECK(back->materials[1].name == "asphalt");
  CHECK(back->materials[0].terrain == TerrainClass::grass);
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::uint32_t b = 0; b < 3; ++b) {
      const BinModel& x = m.materials[i].bins[b];
      const BinModel& y = back->materials[i].bins[b];
      CHECK(x.n_own == y.n_own);
      CHECK(x.n_fit == y.n_fit);
      CHECK(x.borrow_bins == y.borrow_bins);
      CHECK(x.valid == y.valid);
      CHECK(x.mean == y.mean);
      CHECK(x.stddev == y.stddev);
      CHECK(x.dist.family == y.dist.family);
      CHECK(x.dist.p1 == y.dist.p1);
      CHECK(x.dist.p2 == y.dist.p2);
      CHECK(x.ks == y.ks);
    }
  }
  CHECK(encode_model(*back) == bytes);
}

TEST_CASE("every truncation is refused", "[intensity][codec]") {
  const auto bytes = encode_model(small_model());
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    const auto r = decode_model(std::span(bytes.data(), len));
    INFO("length " << len);
    REQUIRE_FALSE(r.has_value());
    // Short of the magic it cannot even be recognised; otherwise it is a truncation.
    if (len >= 16) CHECK(r.error().code == Error::truncated);
    CHECK_FALSE(r.error().message.empty());
  }
  auto longer = bytes;
  longer.push_back(0);
  CHECK(decode_model(longer).error().code == Error::parse_error);
}

TEST_CASE("every single-bit corruption is refused", "[intensity][codec]") {
  const auto bytes = encode_model(small_model());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (const std::uint8_t bit : {std::uint8_t{0x01}, std::uint8_t{0x80}}) {
      auto bad = bytes;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ bit);
      const auto r = decode_model(bad);
      INFO("byte " << i << " bit " << int{bit});
      REQUIRE_FALSE(r.has_value());
      if (i < 4) CHECK(r.error().code == Error::parse_error);
      else if (i < 8) CHECK(r.error().code == Error::version_mismatch);
      else if (i >= 12) CHECK(r.error().code == Error::checksum_mismatch);
    }
  }
}

TEST_CASE("another version is refused by name", "[intensity][codec]") {
  auto bytes = encode_model(small_model());
  bytes[4] = 2;
  const auto r = decode_model(bytes);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == Error::version_mismatch);
  CHECK(r.error().message.find("version 2") != std::string::npos);
}

TEST_CASE("NaN and non-positive scale or shape parameters are refused even with a good checksum", "[intensity][codec]") {
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(), 0.0, -3.0,
                               std::numeric_limits<double>::infinity()};
  for (const double v : bad_values) {
    IntensityModel m = small_model();
    m.materials[1].bins[0].dist.p2 = v;  // normal's standard deviation
    const auto r = decode_model(encode_model(m));
    INFO("scale " << v);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().code == Error::invalid_argument);
    CHECK(r.error().message.find("material asphalt bin 0") != std::string::npos);
  }
  IntensityModel shape = small_model();
  shape.materials[0].bins[1].dist.p1 = 0.0;  // gamma's shape
  CHECK(decode_model(encode_model(shape)).error().code == Error::invalid_argument);
  // An invalid (unknown) bin's parameters are never used, so they are not checked.
  IntensityModel unused = small_model();
  unused.materials[0].bins[2].dist.p2 = std::numeric_limits<double>::quiet_NaN();
  CHECK(decode_model(encode_model(unused)).has_value());
}

TEST_CASE("impossible grids are refused", "[intensity][codec]") {
  IntensityModel m = small_model();
  m.bin_m = -0.01;
  CHECK(decode_model(encode_model(m)).error().code == Error::invalid_argument);
  IntensityModel none = small_model();
  none.materials.clear();
  CHECK(decode_model(encode_model(none)).error().code == Error::invalid_argument);
}

// A model file written out by hand from docs/file-formats.md ("Intensity model"), not by
// encode_model: the codec must read these bytes as these values and write the same bytes,
// so a byte-order or layout change cannot pass as a round trip.
TEST_CASE("a model file known byte for byte decodes to known values and encodes back", "[intensity][codec]") {
  const std::vector<std::uint8_t> file = {
      0x46, 0x54, 0x49, 0x4d,                          // magic "FTIM"
      0x01, 0x00, 0x00, 0x00,                          // version 1
      0x5c, 0x00, 0x00, 0x00,                          // payload 92 bytes
      0x2f, 0x46, 0x99, 0x92,                          // CRC-32 0x9299462f (zlib's)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xe0, 0x3f,  // range_lo_m 0.5
      0x7b, 0x14, 0xae, 0x47, 0xe1, 0x7a, 0x84, 0x3f,  // bin_m 0.01
      0x01, 0x00, 0x00, 0x00,                          // bin_count 1
      0xf4, 0x01, 0x00, 0x00,                          // min_per_bin 500
      0x05, 0x00, 0x00, 0x00,                          // max_borrow_bins 5
      0x01, 0x00, 0x00, 0x00,                          // 1 material
      0x05, 0x00, 0x67, 0x72, 0x61, 0x73, 0x73,        // name length 5, "grass"
      0x01,                                            // terrain class 1 (grass)
      0x58, 0x02, 0x00, 0x00,                          // bin 0: n_own 600
      0xbc, 0x02, 0x00, 0x00,                          // n_fit 700
      0x00, 0x00,                                      // borrow_bins 0
      0x01,                                            // flags: valid
      0x00,                                            // family 0 (normal)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x8f, 0x40,  // mean 1000
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x44, 0x40,  // stddev 40
      0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x8f, 0x40,  // p1 1000
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x44, 0x40,  // p2 40
      0x7b, 0x14, 0xae, 0x47, 0xe1, 0x7a, 0x84, 0x3f,  // ks 0.01
  };
  const auto m = decode_model(file);
  REQUIRE(m.has_value());
  CHECK(m->range_lo_m == 0.5);
  CHECK(m->bin_m == 0.01);
  CHECK(m->bin_count == 1);
  CHECK(m->min_per_bin == 500);
  CHECK(m->max_borrow_bins == 5);
  REQUIRE(m->materials.size() == 1);
  CHECK(m->materials[0].name == "grass");
  CHECK(m->materials[0].terrain == TerrainClass::grass);
  REQUIRE(m->materials[0].bins.size() == 1);
  const BinModel& b = m->materials[0].bins[0];
  CHECK(b.n_own == 600);
  CHECK(b.n_fit == 700);
  CHECK(b.borrow_bins == 0);
  CHECK(b.valid);
  CHECK(b.dist.family == Family::normal);
  CHECK(b.mean == 1000.0);
  CHECK(b.stddev == 40.0);
  CHECK(b.dist.p1 == 1000.0);
  CHECK(b.dist.p2 == 40.0);
  CHECK(b.ks == 0.01);
  CHECK(encode_model(*m) == file);
}
