// The simulated UTM-30LX's return model: what one step reports for a surface of a given
// material at a given true range and incidence angle. Every number and its source is in
// docs/simulation.md ("Laser"). Pure functions of their arguments and the Rng; no
// allocation; O(1) per call.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "footing/core/terrain_class.hpp"
#include "footing/sim/world/random.hpp"

namespace footing::sim::world {

// SCIP 2.0 reports errors in place of a range (values below DMIN = 23 mm).
inline constexpr std::uint32_t kScipNoObject = 0;      // nothing returned within 30 m
inline constexpr std::uint32_t kScipWeakEcho = 1;      // echo too weak to measure
inline constexpr std::uint32_t kScipNotMeasurable = 19;  // our code for "closer than 0.1 m"
inline constexpr std::uint32_t kScipDminMm = 23;       // smallest value that is a distance
inline constexpr std::uint32_t kScipMaxIntensity = 262143;  // 3-character SCIP value (18 bits)

// Families of intensity noise around the mean curve. All are parameterised by the same
// coefficient of variation (cv = sigma / mean) so the spread is comparable between them;
// the shapes differ (normal: symmetric; gamma: skew 2 cv; lognormal: skew 3 cv + cv^3;
// Weibull: heavier upper and lower tails for large cv).
enum class NoiseFamily : std::uint8_t { normal, lognormal, gamma, weibull };

std::string_view to_string(NoiseFamily f) noexcept;
// Parses "normal", "lognormal", "gamma", "weibull"; false for anything else.
bool noise_family_from_string(std::string_view s, NoiseFamily& out) noexcept;

struct MaterialLaserModel {
  double intensity_at_1m = 2000.0;  // mean raw intensity at 1 m and normal incidence
  // Incidence response f(theta) = (1 - k) + k * cos(theta)^n: k = 0 is isotropic (a
  // volume scatterer like grass), k = 1, n = 1 is Lambertian, large n is glossy.
  double incidence_weight = 0.7;    // k, 0..1
  double incidence_exponent = 1.0;  // n, > 0
  NoiseFamily noise = NoiseFamily::normal;
  double noise_cv = 0.15;           // sigma / mean of the intensity noise, 0 < cv <= 1
  double penetration_m = 0.0;       // mean extra range (exponential): beam enters grass
};

// What an obstacle's or a vegetation volume's surface is made of, for the laser's return and
// the camera's colour (issue 15). Simulator-only: the truth's and the labels' class stays the
// obstacle's TerrainClass `material` (the CAN contract's classes are not extended). `none`:
// the TerrainClass material's model and texture, as before issue 15.
enum class Surface : std::uint8_t { none, stone, bark, wood, masonry, painted, leaves, stems };
inline constexpr std::size_t kSurfaceCount = 8;
inline constexpr std::array<Surface, 7> kSurfaces = {Surface::stone,   Surface::bark,   Surface::wood,
                                                     Surface::masonry, Surface::painted, Surface::leaves,
                                                     Surface::stems};
std::string_view to_string(Surface s) noexcept;

struct LaserModel {
  // Indexed by TerrainClass value; [unknown] is used for nothing.
  std::array<MaterialLaserModel, kTerrainClassCount> material{};
  // Indexed by Surface value; [none] is used for nothing (the material's entry is).
  std::array<MaterialLaserModel, kSurfaceCount> surface{};
  double range_exponent = 1.5;      // far field: mean intensity ~ r^-p
  double near_knee_m = 0.8;         // below about this range the curve flattens
  double range_sigma_m = 0.010;     // range noise sigma up to 10 m (spec: +-30 mm = 3 sigma)
  double range_sigma_far_m = 0.017; // beyond 10 m (spec: +-50 mm = 3 sigma)
  double min_range_m = 0.1;         // closer than this: kScipNotMeasurable
  double max_range_m = 30.0;        // farther than this: kScipNoObject
  double weak_echo_intensity = 40.0;  // a sampled intensity below this: kScipWeakEcho

  [[nodiscard]] const MaterialLaserModel& of(TerrainClass c) const noexcept {
    return material[static_cast<std::size_t>(c)];
  }
  [[nodiscard]] MaterialLaserModel& of(TerrainClass c) noexcept {
    return material[static_cast<std::size_t>(c)];
  }
  [[nodiscard]] const MaterialLaserModel& of(Surface s) const noexcept {
    return surface[static_cast<std::size_t>(s)];
  }
  [[nodiscard]] MaterialLaserModel& of(Surface s) noexcept { return surface[static_cast<std::size_t>(s)]; }
};

// The built-in model (docs/simulation.md explains each number).
LaserModel default_laser_model() noexcept;

// Range factor of the mean curve: ((1 + knee^2) / (r^2 + knee^2))^(p/2). Equals 1 at
// 1 m, falls like r^-p far away and flattens below the knee (the UTM-30LX does not follow
// 1/r^2 below about 1 m).
double range_factor(const LaserModel& m, double range_m) noexcept;

// Mean raw intensity of `c` at true range and incidence (radians from the normal).
double mean_intensity(const LaserModel& m, TerrainClass c, double range_m, double incidence_rad) noexcept;
// The same for an explicit material model (a Surface's).
double mean_intensity(const LaserModel& m, const MaterialLaserModel& mm, double range_m,
                      double incidence_rad) noexcept;

// One draw of multiplicative noise with mean 1 and the material's cv and family.
double sample_noise_factor(const MaterialLaserModel& mm, Rng& rng) noexcept;

struct LaserSample {
  std::uint32_t range_mm_or_code = kScipNoObject;  // >= kScipDminMm: a distance in mm
  std::uint32_t intensity = 0;                     // raw units, 0..kScipMaxIntensity
  [[nodiscard]] bool valid() const noexcept { return range_mm_or_code >= kScipDminMm; }
};

// What the sensor reports for a surface at true range `range_m` (from the cast) with
// incidence `incidence_rad`. Too near -> kScipNotMeasurable, beyond max -> kScipNoObject,
// a sampled intensity under weak_echo_intensity -> kScipWeakEcho (its intensity kept).
LaserSample sample_return(const LaserModel& m, TerrainClass c, double range_m, double incidence_rad,
                          Rng& rng) noexcept;
// The same for an explicit material model, with the mean intensity scaled by
// `intensity_scale` (a partial hit: the fraction of the beam's footprint a stem covers) and
// `extra_range_m` added to the measured range (the stems' spread in depth). With scale 1 and
// extra 0 it draws exactly what the TerrainClass overload draws for that model.
LaserSample sample_return(const LaserModel& m, const MaterialLaserModel& mm, double range_m,
                          double incidence_rad, Rng& rng, double intensity_scale = 1.0,
                          double extra_range_m = 0.0) noexcept;

}  // namespace footing::sim::world
