#include <catch2/catch.hpp>

#include <cmath>

#include "footing/pipeline/intensity_reference.hpp"

using namespace footing;

namespace {

intensity::MaterialModel material(const char* name, std::uint32_t bins, std::uint32_t first_valid, double scale) {
  intensity::MaterialModel m;
  m.name = name;
  m.bins.resize(bins);
  for (std::uint32_t b = first_valid; b < bins; ++b) {
    m.bins[b].valid = true;
    m.bins[b].mean = scale * (10.0 - static_cast<double>(b));  // falls with range
  }
  return m;
}

}  // namespace

TEST_CASE("intensity reference: the materials' geometric mean where all are fitted, nearest bin elsewhere") {
  intensity::IntensityModel model;
  model.range_lo_m = 0.5;
  model.bin_m = 0.25;
  model.bin_count = 8;
  model.materials.push_back(material("grass", 8, 0, 400.0));
  model.materials.push_back(material("concrete", 8, 3, 100.0));  // trained from bin 3 on
  const auto ref = pipeline::intensity_reference(model);
  REQUIRE(ref.log_mean.size() == 8);
  CHECK(ref.range_lo_m == Approx(0.5F));
  CHECK(ref.bin_m == Approx(0.25F));
  for (std::uint32_t b = 3; b < 8; ++b) {
    const double geo = std::sqrt(400.0 * 100.0) * (10.0 - b);
    CHECK(ref.log_mean[b] == Approx(std::log(geo)).epsilon(1e-5));
  }
  // Bins 0..2 hold grass alone: they take bin 3's value, not grass's (no jump at bin 3).
  for (std::uint32_t b = 0; b < 3; ++b) CHECK(ref.log_mean[b] == ref.log_mean[3]);

  // A material with no fitted bin is left out; a model with none gives no reference.
  model.materials.push_back(material("metal", 8, 8, 1.0));
  CHECK(pipeline::intensity_reference(model).log_mean == ref.log_mean);
  intensity::IntensityModel empty;
  empty.bin_count = 4;
  empty.materials.push_back(material("sand", 4, 4, 1.0));
  CHECK(pipeline::intensity_reference(empty).log_mean.empty());
}
