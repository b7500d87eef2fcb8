// Training: binning, the sparse-bin policy, the trained range, and input errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "footing/intensity/train.hpp"
#include "synthetic.hpp"

using namespace footing;
using namespace footing::intensity;

namespace {

// Adds `count` readings at the centre of bin `bin` (grid from 1.00 m, 1 cm bins).
void put(test::Readings& r, std::uint16_t material, int bin, int count, double mean, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(mean, 50.0);
  for (int i = 0; i < count; ++i) {
    r.range_m.push_back(static_cast<float>(1.005 + 0.01 * bin));
    r.intensity.push_back(static_cast<float>(noise(rng)));
    r.material.push_back(material);
  }
}

TrainingOptions small_options() {
  TrainingOptions o;
  o.min_per_bin = 100;
  o.max_borrow_bins = 2;
  return o;
}

}  // namespace

TEST_CASE("sparse bins borrow from neighbours inside the trained range only", "[intensity][train]") {
  test::Readings r;
  r.names = {"grass", "metal"};
  std::mt19937_64 rng(7);
  put(r, 0, 0, 200, 1000.0, rng);
  put(r, 0, 1, 50, 1000.0, rng);
  put(r, 0, 3, 200, 1000.0, rng);
  put(r, 0, 10, 200, 1000.0, rng);
  put(r, 1, 0, 150, 3000.0, rng);
  put(r, 1, 3, 150, 3000.0, rng);

  const auto model = train(r.input(), small_options());
  REQUIRE(model.has_value());
  CHECK(model->range_lo_m == Approx(1.0));
  REQUIRE(model->bin_count == 11);
  const auto& g = model->materials[0].bins;
  // Own readings suffice.
  CHECK(g[0].valid);
  CHECK(g[0].borrow_bins == 0);
  CHECK(g[0].n_own == 200);
  CHECK(g[0].mean == Approx(1000.0).margin(15.0));
  // 50 own: pools bins 0..2 (250 readings).
  CHECK(g[1].valid);
  CHECK(g[1].borrow_bins == 1);
  CHECK(g[1].n_own == 50);
  CHECK(g[1].n_fit == 250);
  // Empty, but between trained bins: borrows.
  CHECK(g[2].valid);
  CHECK(g[2].n_own == 0);
  CHECK(g[4].borrow_bins == 1);
  CHECK(g[5].borrow_bins == 2);
  // Bins 6 and 7: nothing within 2 bins, so unknown.
  CHECK_FALSE(g[6].valid);
  CHECK_FALSE(g[7].valid);
  CHECK(g[8].valid);
  CHECK(g[8].borrow_bins == 2);
  CHECK(g[10].valid);

  // Metal was trained on bins 0..3 only: bin 4 is outside its range, so unknown even
  // though bin 3 holds 150 readings.
  const auto& m = model->materials[1].bins;
  CHECK(m[0].valid);
  CHECK(m[1].valid);  // pools bins 0..2 = 150
  CHECK(m[3].valid);
  CHECK_FALSE(m[4].valid);
  CHECK_FALSE(m[10].valid);
  CHECK(m[3].mean == Approx(3000.0).margin(20.0));
  CHECK(model->materials[1].terrain == TerrainClass::metal);
}

TEST_CASE("a bin's readings are its own: the grid edges are [lo + b*w, lo + (b+1)*w)", "[intensity][train]") {
  test::Readings r;
  r.names = {"sand"};
  std::mt19937_64 rng(3);
  put(r, 0, 0, 120, 500.0, rng);
  put(r, 0, 1, 120, 900.0, rng);
  auto o = small_options();
  o.max_borrow_bins = 0;
  const auto model = train(r.input(), o);
  REQUIRE(model.has_value());
  CHECK(model->bin_of(1.0049).value() == 0);
  CHECK(model->bin_of(1.0151).value() == 1);
  CHECK_FALSE(model->bin_of(0.99).has_value());
  CHECK_FALSE(model->bin_of(1.03).has_value());
  CHECK_FALSE(model->bin_of(std::nan("")).has_value());
  CHECK(model->materials[0].bins[0].mean == Approx(500.0).margin(15.0));
  CHECK(model->materials[0].bins[1].mean == Approx(900.0).margin(15.0));
  CHECK(model->materials[0].bins[1].stddev == Approx(50.0).margin(10.0));
}

TEST_CASE("bins short of min_per_bin with no borrowing are unknown", "[intensity][train]") {
  test::Readings r;
  r.names = {"concrete"};
  std::mt19937_64 rng(5);
  put(r, 0, 0, 99, 500.0, rng);
  put(r, 0, 1, 100, 500.0, rng);
  auto o = small_options();
  o.max_borrow_bins = 0;
  const auto model = train(r.input(), o);
  REQUIRE(model.has_value());
  CHECK_FALSE(model->materials[0].bins[0].valid);
  CHECK(model->materials[0].bins[0].n_own == 99);
  CHECK(model->materials[0].bins[1].valid);
}

TEST_CASE("training refuses bad input", "[intensity][train]") {
  test::Readings r;
  r.names = {"grass"};
  std::mt19937_64 rng(1);
  put(r, 0, 0, 200, 1000.0, rng);
  const auto o = small_options();
  REQUIRE(train(r.input(), o).has_value());

  auto nan_range = r;
  nan_range.range_m[5] = std::nanf("");
  CHECK(train(nan_range.input(), o).error() == Error::invalid_argument);
  auto negative = r;
  negative.range_m[5] = -0.5F;
  CHECK(train(negative.input(), o).error() == Error::invalid_argument);
  auto bad_material = r;
  bad_material.material[5] = 1;
  CHECK(train(bad_material.input(), o).error() == Error::invalid_argument);
  auto short_intensity = r;
  short_intensity.intensity.pop_back();
  CHECK(train(short_intensity.input(), o).error() == Error::invalid_argument);
  test::Readings empty;
  empty.names = {"grass"};
  CHECK(train(empty.input(), o).error() == Error::invalid_argument);
  auto bad_bin = o;
  bad_bin.bin_m = 0.0;
  CHECK(train(r.input(), bad_bin).error() == Error::invalid_argument);
  auto too_fine = r;
  too_fine.range_m[0] = 100.0F;  // 1 cm bins from 1 m to 100 m: 9900 bins, fine; 1 um is not
  auto micro = o;
  micro.bin_m = 1e-6;
  CHECK(train(too_fine.input(), micro).error() == Error::invalid_argument);
}

TEST_CASE("progress reaches the total", "[intensity][train]") {
  test::Readings r;
  r.names = {"grass", "sand"};
  std::mt19937_64 rng(2);
  put(r, 0, 0, 200, 1000.0, rng);
  put(r, 1, 2, 200, 2000.0, rng);
  auto o = small_options();
  std::size_t last_done = 0, last_total = 0, calls = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    CHECK(done >= last_done);
    last_done = done;
    last_total = total;
    ++calls;
  };
  REQUIRE(train(r.input(), o).has_value());
  CHECK(calls > 0);
  CHECK(last_done == last_total);
  CHECK(last_total == 2 * 3);
}

TEST_CASE("standard names map to terrain classes", "[intensity][train]") {
  CHECK(terrain_for_material_name("grass") == TerrainClass::grass);
  CHECK(terrain_for_material_name("Sand") == TerrainClass::sand);
  CHECK(terrain_for_material_name("CONCRETE") == TerrainClass::concrete);
  CHECK(terrain_for_material_name("metal") == TerrainClass::metal);
  CHECK(terrain_for_material_name("asphalt") == TerrainClass::unknown);
  CHECK(terrain_for_material_name("a-very-long-material-name") == TerrainClass::unknown);
}
