// Model files: round trip, and refusal of every corruption.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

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
