#include "footing/sim/world/collect.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>

#include "footing/sim/world/world.hpp"

namespace footing::sim::world {

Status collect_readings(const LaserModel& laser, const CollectOptions& o,
                        const std::function<void(const Reading&)>& sink, CollectStats* stats) {
  if (!(o.min_range_m > 0.0 && o.max_range_m > o.min_range_m && o.max_range_m <= laser.max_range_m) ||
      !(o.min_height_m > 0.0 && o.max_height_m >= o.min_height_m) ||
      !(o.min_height_m <= o.min_range_m) ||
      !(o.max_incidence_rad > 0.0 && o.max_incidence_rad < std::numbers::pi / 2.0))
    return fail(Error::invalid_argument);
  for (TerrainClass m : kMaterials) {
    // A large field of one material, undulating a little (+-2.5 cm over metres, like a
    // lawn or a sidewalk that is not quite flat): incidence varies around acos(h / r).
    Scene s;
    s.seed = o.seed;
    s.ground.default_material = m;
    s.ground.waves = {{0.015, 1.3, 0.4, 0.0}, {0.010, 2.1, 2.0, 1.0}};
    s.sensor.camera.width_px = 8;
    s.sensor.camera.height_px = 8;
    s.sensor.camera.cx = 4.0;
    s.sensor.camera.cy = 4.0;
    s.laser = laser;
    const World world(std::move(s));
    Rng rng(o.seed, 0xC011EC7ULL + static_cast<std::uint64_t>(m));
    std::uint64_t delivered = 0;
    std::uint64_t dropped = 0;
    std::uint64_t attempts = 0;
    const std::uint64_t max_attempts = 20 * o.per_material + 1000;
    while (delivered < o.per_material && attempts++ < max_attempts) {
      const double r = rng.uniform(o.min_range_m, o.max_range_m);
      double h = 0.0;
      if (o.geometry == CollectGeometry::ground) {
        h = rng.uniform(o.min_height_m, std::min(o.max_height_m, r));
      } else {
        h = r * std::cos(rng.uniform(0.0, o.max_incidence_rad));
      }
      const double x = rng.uniform(-50.0, 50.0);
      const double y = rng.uniform(-50.0, 50.0);
      const double az = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const double dep = std::asin(std::min(1.0, h / r));
      const Eigen::Vector3d origin(x, y, world.ground_height_m(x, y) + h);
      const Eigen::Vector3d dir(std::cos(dep) * std::cos(az), std::cos(dep) * std::sin(az), -std::sin(dep));
      const auto hit = world.cast(origin, dir, o.max_range_m + 1.0);
      if (!hit || hit->range_m < o.min_range_m || hit->range_m > o.max_range_m) continue;
      const LaserSample ls = sample_return(laser, m, hit->range_m, hit->incidence_rad, rng);
      if (!ls.valid()) {
        ++dropped;
        continue;
      }
      sink(Reading{static_cast<float>(ls.range_mm_or_code) * 0.001F, static_cast<float>(ls.intensity), m,
                   static_cast<float>(hit->incidence_rad)});
      ++delivered;
    }
    if (stats != nullptr) {
      stats->readings[static_cast<std::size_t>(m)] = delivered;
      stats->dropped[static_cast<std::size_t>(m)] = dropped;
    }
  }
  return ok();
}

std::size_t format_reading_csv(const Reading& r, char* buf) noexcept {
  char* p = buf;
  char* end = buf + 64;
  p = std::to_chars(p, end, static_cast<double>(r.range_m), std::chars_format::fixed, 3).ptr;
  *p++ = ',';
  p = std::to_chars(p, end, static_cast<long>(std::lround(r.intensity))).ptr;
  *p++ = ',';
  const auto name = to_string(r.material);
  std::memcpy(p, name.data(), name.size());
  p += name.size();
  *p++ = ',';
  p = std::to_chars(p, end, static_cast<double>(r.incidence_rad), std::chars_format::fixed, 4).ptr;
  return static_cast<std::size_t>(p - buf);
}

}  // namespace footing::sim::world
