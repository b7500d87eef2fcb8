#include "footing/sim/world/laser_model.hpp"

#include <algorithm>
#include <cmath>

namespace footing::sim::world {

std::string_view to_string(NoiseFamily f) noexcept {
  switch (f) {
    case NoiseFamily::normal: return "normal";
    case NoiseFamily::lognormal: return "lognormal";
    case NoiseFamily::gamma: return "gamma";
    case NoiseFamily::weibull: return "weibull";
  }
  return "normal";
}

bool noise_family_from_string(std::string_view s, NoiseFamily& out) noexcept {
  for (auto f : {NoiseFamily::normal, NoiseFamily::lognormal, NoiseFamily::gamma, NoiseFamily::weibull}) {
    if (to_string(f) == s) {
      out = f;
      return true;
    }
  }
  return false;
}

std::string_view to_string(Surface s) noexcept {
  switch (s) {
    case Surface::none: return "none";
    case Surface::stone: return "stone";
    case Surface::bark: return "bark";
    case Surface::wood: return "wood";
    case Surface::masonry: return "masonry";
    case Surface::painted: return "painted";
    case Surface::leaves: return "leaves";
    case Surface::stems: return "stems";
  }
  return "none";
}

LaserModel default_laser_model() noexcept {
  LaserModel m;
  // Grass: chlorophyll reflects near-IR strongly; blades scatter as a volume, so the
  // return hardly depends on incidence; the beam enters the sward (longer ranges).
  m.of(TerrainClass::grass) = {3400.0, 0.35, 1.0, NoiseFamily::gamma, 0.22, 0.015};
  // Sand: a rough granular surface, between Lambertian and isotropic.
  m.of(TerrainClass::sand) = {2700.0, 0.65, 1.0, NoiseFamily::lognormal, 0.18, 0.0};
  // Concrete: the lowest near-IR reflectance of the four, close to Lambertian.
  m.of(TerrainClass::concrete) = {2100.0, 0.75, 1.0, NoiseFamily::normal, 0.14, 0.0};
  // Metal (a cast-iron cover): bright near the normal, glossy fall-off, glints.
  m.of(TerrainClass::metal) = {3800.0, 0.60, 2.0, NoiseFamily::weibull, 0.35, 0.0};
  m.of(TerrainClass::unknown) = {2000.0, 0.7, 1.0, NoiseFamily::normal, 0.15, 0.0};
  // Issue 15's surfaces (ours, ordered by near-IR reflectance; docs/simulation.md):
  // weathered stone, between concrete and sand, nearly Lambertian;
  m.of(Surface::stone) = {2400.0, 0.75, 1.0, NoiseFamily::normal, 0.16, 0.0};
  // bark: dry bark reflects near-IR fairly well; deep furrows scatter in all directions;
  m.of(Surface::bark) = {2600.0, 0.45, 1.0, NoiseFamily::gamma, 0.25, 0.0};
  // weathered timber (fence posts): bright in the near-IR, grain spreads it;
  m.of(Surface::wood) = {3000.0, 0.70, 1.0, NoiseFamily::lognormal, 0.18, 0.0};
  // brick or rendered masonry (walls): dull, Lambertian, even;
  m.of(Surface::masonry) = {2200.0, 0.80, 1.0, NoiseFamily::normal, 0.12, 0.0};
  // painted steel (posts, bollards): a glossy coat over metal;
  m.of(Surface::painted) = {3300.0, 0.60, 3.0, NoiseFamily::weibull, 0.30, 0.0};
  // leaves (bushes, hedges): chlorophyll's near-IR plateau, a volume scatterer;
  m.of(Surface::leaves) = {3600.0, 0.20, 1.0, NoiseFamily::gamma, 0.30, 0.0};
  // grass stems and blades standing tall: green and straw, a volume scatterer.
  m.of(Surface::stems) = {3200.0, 0.30, 1.0, NoiseFamily::gamma, 0.30, 0.0};
  m.of(Surface::none) = m.of(TerrainClass::unknown);
  return m;
}

double range_factor(const LaserModel& m, double range_m) noexcept {
  const double k2 = m.near_knee_m * m.near_knee_m;
  return std::pow((1.0 + k2) / (range_m * range_m + k2), 0.5 * m.range_exponent);
}

double mean_intensity(const LaserModel& m, TerrainClass c, double range_m, double incidence_rad) noexcept {
  return mean_intensity(m, m.of(c), range_m, incidence_rad);
}

double mean_intensity(const LaserModel& m, const MaterialLaserModel& mm, double range_m,
                      double incidence_rad) noexcept {
  const double cos_i = std::clamp(std::cos(incidence_rad), 0.0, 1.0);
  const double f = (1.0 - mm.incidence_weight) + mm.incidence_weight * std::pow(cos_i, mm.incidence_exponent);
  return mm.intensity_at_1m * range_factor(m, range_m) * f;
}

namespace {

// Weibull shape whose coefficient of variation is cv: cv^2 = G(1+2/k)/G(1+1/k)^2 - 1,
// decreasing in k; solved by bisection on log k.
double weibull_shape_for_cv(double cv) noexcept {
  double lo = std::log(0.2);
  double hi = std::log(200.0);
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double k = std::exp(mid);
    const double g1 = std::tgamma(1.0 + 1.0 / k);
    const double c = std::sqrt(std::tgamma(1.0 + 2.0 / k) / (g1 * g1) - 1.0);
    if (c > cv) lo = mid; else hi = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace

double sample_noise_factor(const MaterialLaserModel& mm, Rng& rng) noexcept {
  const double cv = mm.noise_cv;
  switch (mm.noise) {
    case NoiseFamily::normal:
      return std::max(0.0, 1.0 + cv * rng.normal());
    case NoiseFamily::lognormal: {
      const double s2 = std::log1p(cv * cv);
      return std::exp(std::sqrt(s2) * rng.normal() - 0.5 * s2);
    }
    case NoiseFamily::gamma: {
      const double k = 1.0 / (cv * cv);
      return rng.gamma(k) / k;
    }
    case NoiseFamily::weibull: {
      // The shape depends only on cv; cache the last one (models hold a handful of cvs).
      thread_local double cached_cv = -1.0;
      thread_local double cached_k = 1.0;
      thread_local double cached_g = 1.0;
      if (cv != cached_cv) {
        cached_cv = cv;
        cached_k = weibull_shape_for_cv(cv);
        cached_g = std::tgamma(1.0 + 1.0 / cached_k);
      }
      return rng.weibull(cached_k) / cached_g;
    }
  }
  return 1.0;
}

LaserSample sample_return(const LaserModel& m, TerrainClass c, double range_m, double incidence_rad,
                          Rng& rng) noexcept {
  return sample_return(m, m.of(c), range_m, incidence_rad, rng);
}

LaserSample sample_return(const LaserModel& m, const MaterialLaserModel& mm, double range_m,
                          double incidence_rad, Rng& rng, double intensity_scale,
                          double extra_range_m) noexcept {
  LaserSample s;
  if (!(range_m <= m.max_range_m)) return s;  // also NaN
  if (range_m < m.min_range_m) {
    s.range_mm_or_code = kScipNotMeasurable;
    return s;
  }
  double measured_m = range_m + extra_range_m;
  if (mm.penetration_m > 0.0) measured_m += rng.exponential(mm.penetration_m);
  measured_m += rng.normal() * (range_m <= 10.0 ? m.range_sigma_m : m.range_sigma_far_m);
  double intensity = mean_intensity(m, mm, range_m, incidence_rad) * sample_noise_factor(mm, rng);
  if (intensity_scale != 1.0) intensity *= intensity_scale;
  s.intensity = static_cast<std::uint32_t>(std::clamp(std::lround(intensity), 0L, static_cast<long>(kScipMaxIntensity)));
  if (intensity < m.weak_echo_intensity) {
    s.range_mm_or_code = kScipWeakEcho;
    return s;
  }
  const long mm_value = std::lround(measured_m * 1000.0);
  s.range_mm_or_code = static_cast<std::uint32_t>(std::max(mm_value, static_cast<long>(kScipDminMm)));
  return s;
}

}  // namespace footing::sim::world
