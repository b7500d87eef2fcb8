// Deterministic value noise on the plane (integer lattice hashed with mix64, quintic
// interpolation) and its fractal sum. Internal to footing_bench_world.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "footing/sim/world/random.hpp"

namespace footing::sim::world::detail {

inline double lattice(std::int64_t ix, std::int64_t iy, std::uint64_t seed) noexcept {
  const auto ux = static_cast<std::uint64_t>(ix) * 0x9E3779B185EBCA87ULL;
  const auto uy = static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL;
  return static_cast<double>(mix64(seed ^ ux ^ (uy << 1U)) >> 11U) * 0x1.0p-53;
}

inline double fade(double t) noexcept { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Value noise in [0, 1], period-free, lattice spacing 1.
inline double value_noise(double x, double y, std::uint64_t seed) noexcept {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const double tx = fade(x - fx);
  const double ty = fade(y - fy);
  const double a = lattice(ix, iy, seed);
  const double b = lattice(ix + 1, iy, seed);
  const double c = lattice(ix, iy + 1, seed);
  const double d = lattice(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Fractal sum in about [-1, 1] of `octaves` octaves from base_frequency (cycles per
// metre), each twice the frequency and half the weight of the last. Octaves whose
// wavelength is below two footprints fade out (a pixel cannot show them: anti-aliasing).
inline double fbm(double x, double y, std::uint64_t seed, double base_frequency, int octaves,
                  double footprint_m) noexcept {
  // Normalised by the weight of all octaves, so detail a pixel averages away lowers the
  // contrast instead of being replaced by louder coarse noise.
  const double norm = 2.0 * (1.0 - std::ldexp(1.0, -octaves));
  double sum = 0.0;
  double f = base_frequency;
  double w = 1.0;
  for (int o = 0; o < octaves; ++o) {
    const double visible = std::clamp(2.0 - 4.0 * footprint_m * f, 0.0, 1.0);  // 1 below f = 1/(4 fp)
    if (visible <= 0.0) break;
    sum += w * visible * (2.0 * value_noise(x * f, y * f, seed + static_cast<std::uint64_t>(o)) - 1.0);
    f *= 2.0;
    w *= 0.5;
  }
  return sum / norm * 1.6;
}

}  // namespace footing::sim::world::detail
