// Scenes without the geometry keys (relief, rock obstacles) must simulate exactly as they did
// before the geometry was added (issue 14: the existing five scenarios keep their figures).
// The hashes below were measured on main before the change (commit 46c5032) with this test.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "footing/sim/world/world.hpp"

using namespace footing::sim::world;

namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  template <typename T>
  void value(T v) {
    bytes(&v, sizeof v);
  }
};

std::uint64_t scan_hash(const std::string& name, int scans, bool with_objects = false) {
  auto scene = load_scenario(name);
  REQUIRE(scene);
  const World world(std::move(*scene));
  const ScanGeometry geometry;
  std::vector<SimReturn> steps(geometry.step_count());
  Fnv f;
  for (int k = 0; k < scans; ++k) {
    const footing::Nanoseconds t = k * 7 * geometry.scan_period_ns;  // spread over the scene
    REQUIRE(world.scan(t, static_cast<float>(world.tilt_at_rad(t)), steps, geometry));
    for (const SimReturn& r : steps) {
      f.value(r.range_mm_or_code);
      f.value(r.intensity);
      f.value(static_cast<int>(r.truth));
      for (float v : {r.true_range_m, r.incidence_rad, r.x_m, r.y_m, r.z_m}) f.value(v);
      if (with_objects) {
        f.value(static_cast<int>(r.kind));
        f.value(r.object);
      }
    }
  }
  return f.h;
}

std::uint64_t render_hash(const std::string& name, double t_s) {
  auto scene = load_scenario(name);
  REQUIRE(scene);
  const World world(std::move(*scene));
  footing::ImageRgb8 image;
  LabelImage labels;
  world.render(static_cast<footing::Nanoseconds>(t_s * 1e9), image, &labels);
  Fnv f;
  for (int v = 0; v < image.height; ++v) f.bytes(image.row(v), static_cast<std::size_t>(image.width) * 3U);
  for (auto l : labels.labels) f.value(static_cast<int>(l));
  return f.h;
}

}  // namespace

TEST_CASE("scenes without geometry keys scan and render bit for bit as before the geometry",
          "[world][identity]") {
  CHECK(scan_hash("sidewalk1", 20) == 0xc6270c10f445f7f9ULL);
  CHECK(scan_hash("outdoor1", 20) == 0xa7ea8b907c94cb81ULL);
  CHECK(scan_hash("outdoor2", 20) == 0x28fcf5298785e4eULL);
  CHECK(render_hash("outdoor2", 3.1) == 0x4e52dc9b89c9cd57ULL);
  CHECK(render_hash("sidewalk2", 0.4) == 0xfd9801f69ec32db1ULL);
}

// Issue 15 (vegetation, posts, walls, trunks, irregular rocks) must leave every scene without
// its keys as it was. Measured on main (0593d98) with this test before the change; the
// geometry scenarios hold rocks (smooth ellipsoids), boxes and cylinders, so these cover the
// obstacle casts too.
TEST_CASE("scenes without the obstacle and vegetation keys scan and render as on main",
          "[world][identity][obstacles]") {
  CHECK(scan_hash("kerb_road", 20) == 0xa8c24183adc8ac5ULL);
  CHECK(scan_hash("park_ditch", 20) == 0x5be96e208253800cULL);
  CHECK(scan_hash("step_ramp", 20) == 0x40c336e61ce9d1ebULL);
  CHECK(render_hash("park_ditch", 4.2) == 0x2d22deaf896b3f37ULL);
  CHECK(render_hash("kerb_road", 1.3) == 0xe426b17e86425de7ULL);
}

// Issue 19 (object classes, the bench and fence shapes) must leave every scene without their
// keys as it was, issue 15's scenarios included, with their per-return truth (kind, object).
// Measured on main (76bf216) with this test before the change.
TEST_CASE("scenes without the object keys scan and render as before them", "[world][identity][objects]") {
  CHECK(scan_hash("park_edge", 20, true) == 0xab238181631e7d3dULL);
  CHECK(scan_hash("hedge_path", 20, true) == 0x812648e92a8c3704ULL);
  CHECK(scan_hash("meadow_posts", 20, true) == 0x25288265b97b2ea0ULL);
  CHECK(render_hash("park_edge", 6.3) == 0x676d16e7294f9151ULL);
  CHECK(render_hash("hedge_path", 6.3) == 0x9da8f2bca96968d4ULL);
  CHECK(render_hash("meadow_posts", 6.3) == 0xe3d1546a2e3be4cbULL);
}
