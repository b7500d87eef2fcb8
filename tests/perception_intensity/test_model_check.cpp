// Model files with a valid checksum but absurd content are refused, naming the material,
// bin and field; a model too thin to classify is refused (issue 18). Models are made
// here and encoded with a correct CRC, as a buggy tool would write them.
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "footing/intensity/model_check.hpp"
#include "footing/intensity/model_codec.hpp"
#include "footing/intensity/train.hpp"
#include "synthetic.hpp"

using namespace footing;
using namespace footing::intensity;

namespace {

// Two materials over 0.5..0.6 m, every bin fitted from 600 own readings.
IntensityModel good_model() {
  IntensityModel m;
  m.range_lo_m = 0.5;
  m.bin_m = 0.01;
  m.bin_count = 10;
  m.min_per_bin = 500;
  m.max_borrow_bins = 5;
  for (const char* name : {"grass", "concrete"}) {
    MaterialModel mat;
    mat.name = name;
    mat.terrain = terrain_for_material_name(name);
    for (std::uint32_t b = 0; b < m.bin_count; ++b) {
      BinModel bin;
      bin.n_own = 600;
      bin.n_fit = 600;
      bin.valid = true;
      bin.mean = 1000.0 + 10.0 * b;
      bin.stddev = 40.0;
      bin.dist = Distribution{Family::normal, bin.mean, 40.0};
      bin.ks = 0.02;
      mat.bins.push_back(bin);
    }
    m.materials.push_back(mat);
  }
  return m;
}

// Refused on decode with invalid_argument and a message containing every `parts`.
void refused(const IntensityModel& m, std::initializer_list<const char*> parts) {
  const auto r = decode_model(encode_model(m));
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == Error::invalid_argument);
  INFO(r.error().message);
  for (const char* p : parts) CHECK(r.error().message.find(p) != std::string::npos);
  CHECK_FALSE(check_model(m).has_value());
}

}  // namespace

TEST_CASE("a plausible model passes the checks", "[intensity][check]") {
  CHECK(check_model(good_model()).has_value());
  CHECK(decode_model(encode_model(good_model())).has_value());
}

TEST_CASE("absurd bin content with a valid CRC is refused by name", "[intensity][check]") {
  IntensityModel m = good_model();
  m.materials[1].bins[3].stddev = 0.0;
  refused(m, {"material concrete bin 3", "stddev"});

  m = good_model();
  m.materials[0].bins[2].dist.p2 = 1e-300;  // finite and > 0, but a float reads it as 0
  refused(m, {"material grass bin 2", "p2"});

  m = good_model();
  m.materials[0].bins[0].dist.p1 = 1e308;
  refused(m, {"p1"});

  m = good_model();
  m.materials[0].bins[0].ks = 2.0;
  refused(m, {"ks"});

  m = good_model();
  m.materials[0].bins[0].n_fit = 3;  // fewer than the min_per_bin it says it used
  refused(m, {"n_fit"});

  m = good_model();
  m.materials[0].bins[0].borrow_bins = 9;
  refused(m, {"borrow_bins"});
}

TEST_CASE("impossible grids with a valid CRC are refused by field", "[intensity][check]") {
  for (const double bin_m : {1e308, 5e-324, 0.0005, 61.0}) {
    IntensityModel m = good_model();
    m.bin_m = bin_m;
    INFO("bin_m " << bin_m);
    refused(m, {"bin_m"});
  }
  IntensityModel far = good_model();
  far.range_lo_m = 59.95;  // the last of 10 bins starts at 60.04 m
  refused(far, {"last bin starts at"});
  IntensityModel lo = good_model();
  lo.range_lo_m = -1.0;
  refused(lo, {"range_lo_m"});
  IntensityModel twice = good_model();
  twice.materials[1].name = "grass";
  refused(twice, {"named twice"});
}

TEST_CASE("a model too thin to classify is refused with the reason", "[intensity][check]") {
  IntensityModel none = good_model();
  for (BinModel& b : none.materials[1].bins) b.valid = false;
  refused(none, {"material concrete", "no fitted bin", "too thin"});

  IntensityModel all_invalid = good_model();
  for (MaterialModel& mat : all_invalid.materials)
    for (BinModel& b : mat.bins) b.valid = false;
  refused(all_invalid, {"no fitted bin"});

  // 4 of 10 bins fitted: 40 % of the material's readings, under the 50 % rule.
  IntensityModel thin = good_model();
  for (std::uint32_t b = 4; b < 10; ++b) thin.materials[0].bins[b].valid = false;
  refused(thin, {"material grass", "2400 of its 6000 readings", "too thin"});
  // 5 of 10: exactly half, accepted.
  IntensityModel half = good_model();
  for (std::uint32_t b = 5; b < 10; ++b) half.materials[0].bins[b].valid = false;
  CHECK(check_model(half).has_value());
}

TEST_CASE("training from too few readings gives a model the checks refuse", "[intensity][check]") {
  const std::vector<float> r = {1.0F}, x = {2000.0F};
  const std::vector<std::uint16_t> mat = {0};
  const std::vector<std::string> names = {"grass"};
  const auto one = train({r, x, mat, names}, {});
  REQUIRE(one.has_value());
  const auto c = check_model(*one);
  REQUIRE_FALSE(c.has_value());
  CHECK(c.error().message.find("material grass: no fitted bin, 1 readings") != std::string::npos);

  // Plenty of readings: accepted, and what train() writes decodes.
  const auto readings = test::make_readings(
      {"grass", "sand"}, 1.0, 1.2, 20000,
      [](std::size_t m, double) {
        return Distribution{Family::normal, m == 0 ? 1500.0 : 3000.0, 100.0};
      },
      3);
  const auto model = train(readings.input(), {});
  REQUIRE(model.has_value());
  CHECK(check_model(*model).has_value());
  CHECK(decode_model(encode_model(*model)).has_value());
}

TEST_CASE("a bin of identical readings is left unfitted, not written with a zero spread",
          "[intensity][check]") {
  std::vector<float> r, x;
  std::vector<std::uint16_t> mat;
  for (int i = 0; i < 1000; ++i) {
    r.push_back(1.005F);
    x.push_back(1234.0F);  // all equal: standard deviation 0
    mat.push_back(0);
  }
  const std::vector<std::string> names = {"metal"};
  const auto model = train({r, x, mat, names}, {});
  REQUIRE(model.has_value());
  for (const BinModel& b : model->materials[0].bins) CHECK_FALSE(b.valid);
}
