// The saved map (saved_map.hpp): its checks, its copy of the terrain map's window and its
// file (docs/file-formats.md, "Saved map file").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "footing/core/le_bytes.hpp"
#include "footing/localisation/saved_map.hpp"
#include "footing/mapping/terrain_map.hpp"

using namespace footing;
using namespace footing::localisation;

namespace {

// 6 x 5 cells with every kind of cell: observed and labelled, only one of them, neither.
SavedMap small_map() {
  SavedMap m;
  m.origin_x_m = -1.25;
  m.origin_y_m = 3.5;
  m.cell_m = 0.1F;
  m.resize(6, 5);
  m.note = "small";
  for (std::size_t i = 0; i < m.cells(); ++i) {
    if (i % 3 != 2) {
      m.flags[i] |= kCellObserved;
      m.elevation_m[i] = 0.01F * float(i) - 0.1F;
      m.variance_m2[i] = 1e-4F * float(i % 4);
    }
    if (i % 4 != 1) {
      m.flags[i] |= kCellLabelled;
      m.probability[i] = {0.1F, 0.2F, 0.3F, 0.4F};
      m.probability[i][i % 4] += 0.0F;
    }
  }
  return m;
}

// The payload's CRC recomputed after an edit, so that only the content check can refuse.
void fix_crc(std::vector<std::uint8_t>& bytes) {
  const std::uint32_t crc = le_bytes::crc32(std::span(bytes).subspan(16));
  for (int k = 0; k < 4; ++k) bytes[12 + std::size_t(k)] = std::uint8_t(crc >> (8 * k));
}

}  // namespace

TEST_CASE("a saved map survives encode and decode unchanged") {
  const SavedMap m = small_map();
  REQUIRE(check_saved_map(m));
  const auto bytes = encode_saved_map(m);
  CHECK(std::memcmp(bytes.data(), "FTLM", 4) == 0);
  CHECK(bytes.size() == 16 + 30 + 5 + 30 * 25);
  const auto back = decode_saved_map(bytes);
  REQUIRE(back);
  CHECK(back->origin_x_m == m.origin_x_m);
  CHECK(back->origin_y_m == m.origin_y_m);
  CHECK(back->cell_m == m.cell_m);
  CHECK(back->width == 6);
  CHECK(back->height == 5);
  CHECK(back->elevation_m == m.elevation_m);
  CHECK(back->variance_m2 == m.variance_m2);
  CHECK(back->probability == m.probability);
  CHECK(back->flags == m.flags);
  CHECK(back->note == "small");
  CHECK(encode_saved_map(*back) == bytes);
}

TEST_CASE("every truncation of a saved map file is refused") {
  const auto good = encode_saved_map(small_map());
  for (std::size_t n = 0; n < good.size(); ++n) {
    const auto r = decode_saved_map(std::span(good.data(), n));
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Error::truncated);
  }
  auto longer = good;
  longer.push_back(0);
  const auto r = decode_saved_map(longer);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Error::parse_error);
}

TEST_CASE("every bit flip of a saved map file is refused") {
  const auto good = encode_saved_map(small_map());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int b = 0; b < 8; ++b) {
      auto bad = good;
      bad[i] ^= std::uint8_t(1U << b);
      const auto r = decode_saved_map(bad);
      REQUIRE_FALSE(r);
      if (i >= 16) CHECK(r.error().code == Error::checksum_mismatch);
    }
  }
  auto bad = good;
  bad[4] = 2;
  const auto v = decode_saved_map(bad);
  REQUIRE_FALSE(v);
  CHECK(v.error().code == Error::version_mismatch);
  bad = good;
  bad[0] = 'X';
  CHECK(decode_saved_map(bad).error().code == Error::parse_error);
}

TEST_CASE("a well-checksummed saved map with absurd content is refused, naming the field") {
  const auto refused = [](const SavedMap& m, const char* word) {
    const auto r = decode_saved_map(encode_saved_map(m));
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Error::invalid_argument);
    CHECK(r.error().message.find(word) != std::string::npos);
  };
  SavedMap m = small_map();
  m.elevation_m[7] = std::numeric_limits<float>::quiet_NaN();
  refused(m, "cell (1, 1): elevation");
  m = small_map();
  m.variance_m2[0] = -1.0F;
  refused(m, "variance");
  m = small_map();
  m.probability[0] = {0.5F, 0.5F, 0.5F, 0.0F};
  refused(m, "sum");
  m = small_map();
  m.probability[1] = {1.0F, 0.0F, 0.0F, 0.0F};  // cell 1 is not labelled
  refused(m, "not labelled");
  m = small_map();
  m.flags[3] = 0x80;
  refused(m, "flags");
  m = small_map();
  m.cell_m = 0.0F;
  refused(m, "cell size");
  m = small_map();
  m.origin_x_m = std::numeric_limits<double>::infinity();
  refused(m, "origin");
  m = small_map();
  m.elevation_m[2] = 0.5F;  // cell 2 is not observed
  refused(m, "not observed");
}

TEST_CASE("a saved map file claiming a huge grid is refused before allocating it") {
  // A valid header and CRC over a payload that says 65536 x 65536 cells and holds none.
  auto bytes = encode_saved_map(small_map());
  const std::size_t width_at = 16 + 8 + 8 + 4;
  bytes.resize(16 + 30 + 5);  // the fixed part and the note, no cells
  for (int k = 0; k < 4; ++k) bytes[width_at + std::size_t(k)] = k == 2 ? 1 : 0;      // width 65536
  for (int k = 0; k < 4; ++k) bytes[width_at + 4 + std::size_t(k)] = k == 2 ? 1 : 0;  // height 65536
  const auto size = std::uint32_t(bytes.size() - 16);
  for (int k = 0; k < 4; ++k) bytes[8 + std::size_t(k)] = std::uint8_t(size >> (8 * k));
  fix_crc(bytes);
  const auto r = decode_saved_map(bytes);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Error::invalid_argument);
  CHECK(r.error().message.find("65536 x 65536") != std::string::npos);
  // A grid within the limits whose cells are missing: the sizes do not add up.
  for (int k = 0; k < 4; ++k) bytes[width_at + std::size_t(k)] = k == 0 ? 100 : 0;
  for (int k = 0; k < 4; ++k) bytes[width_at + 4 + std::size_t(k)] = k == 0 ? 100 : 0;
  fix_crc(bytes);
  CHECK(decode_saved_map(bytes).error().code == Error::parse_error);
}

TEST_CASE("saved_map_from_terrain_map copies the window: elevation where observed, classes where labelled") {
  mapping::TerrainMapConfig cfg;
  cfg.cell_m = 0.1F;
  cfg.cells = 32;
  mapping::TerrainMap tm(cfg);
  tm.move_to(Eigen::Vector3f(0.0F, 0.0F, 0.0F));
  PointCloud cloud;
  cloud.reserve(8);
  for (int k = 0; k < 4; ++k) {
    Point p{};
    p.x_m = 0.55F;
    p.y_m = 0.25F;
    p.z_m = 0.12F;
    p.range_m = 0.6F;
    p.stamp_ns = 1000;
    REQUIRE(cloud.push_back(p));
  }
  mapping::ScanInput in;
  in.cloud = &cloud;
  in.sensor_origin_robot_m = Eigen::Vector3f(0.0F, 0.0F, 0.4F);
  tm.add_scan(in);
  tm.add_class_evidence(-0.35F, 0.45F, {0.0F, 1.0F, 0.0F, 0.0F}, 1.0F, 1000);

  const SavedMap m = saved_map_from_terrain_map(tm, 1000);
  REQUIRE(check_saved_map(m));
  CHECK(m.width == 32);
  CHECK(m.height == 32);
  CHECK(m.cell_m == 0.1F);
  CHECK(m.origin_x_m == Approx(double(tm.origin_cell()[0]) * 0.1));
  const auto hit = m.cell_at(0.55, 0.25);
  REQUIRE(hit);
  CHECK((m.flags[*hit] & kCellObserved) != 0);
  CHECK(m.elevation_m[*hit] == Approx(0.12F).margin(1e-4));
  CHECK(m.variance_m2[*hit] > 0.0F);
  const auto sand = m.cell_at(-0.35, 0.45);
  REQUIRE(sand);
  CHECK((m.flags[*sand] & kCellLabelled) != 0);
  CHECK((m.flags[*sand] & kCellObserved) == 0);
  CHECK(m.probability[*sand][1] > m.probability[*sand][0]);  // (1 + 0.5) / (1 + 4 x 0.5)
  CHECK(m.probability[*sand][1] == Approx(0.5F));
  std::size_t observed = 0, labelled = 0;
  for (const std::uint8_t f : m.flags) {
    observed += (f & kCellObserved) != 0 ? 1U : 0U;
    labelled += (f & kCellLabelled) != 0 ? 1U : 0U;
  }
  CHECK(observed == 1);
  CHECK(labelled == 1);
  const auto back = decode_saved_map(encode_saved_map(m));
  REQUIRE(back);
  CHECK(back->elevation_m == m.elevation_m);
}
