// Deterministic random numbers for the simulated world. The engine is std::mt19937_64
// (its output sequence is fixed by the C++ standard); every distribution is implemented
// here rather than taken from <random>, whose distributions may differ between standard
// libraries. So a seed gives the same numbers on every platform and compiler (up to the
// last bit of libm's log/exp/sin, which the tests do not depend on).
//
// Not thread-safe: one Rng per thread or per call. No allocation.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace footing::sim::world {

// splitmix64 finaliser: mixes a 64-bit value into a well-spread one. Used to derive
// independent seeds for independent streams (per scan, per frame, per material).
constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

// A stream seeded from (seed, stream): streams with different ids are independent.
class Rng {
 public:
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) noexcept
      : engine_(mix64(seed ^ mix64(stream + 0x5851F42D4C957F2DULL))) {}

  // Uniform in [0, 1): the top 53 bits of one engine output.
  double uniform() noexcept { return static_cast<double>(engine_() >> 11U) * 0x1.0p-53; }
  // Uniform in (0, 1]: safe for log().
  double uniform_pos() noexcept { return 1.0 - uniform(); }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  // Standard normal, Box-Muller (the second value is kept for the next call).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform_pos();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }

  // Exponential with the given mean.
  double exponential(double mean) noexcept { return -mean * std::log(uniform_pos()); }

  // Gamma(shape k, scale 1), Marsaglia and Tsang (2000); k < 1 by the boost k+1 trick.
  double gamma(double shape) noexcept {
    if (shape < 1.0) {
      const double u = uniform_pos();
      return gamma(shape + 1.0) * std::pow(u, 1.0 / shape);
    }
    const double d = shape - 1.0 / 3.0;
    const double c = 1.0 / std::sqrt(9.0 * d);
    for (;;) {
      double x = 0.0;
      double v = 0.0;
      do {
        x = normal();
        v = 1.0 + c * x;
      } while (v <= 0.0);
      v = v * v * v;
      const double u = uniform_pos();
      if (u < 1.0 - 0.0331 * x * x * x * x) return d * v;
      if (std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) return d * v;
    }
  }

  // Weibull(shape k, scale 1) by inversion.
  double weibull(double shape) noexcept { return std::pow(-std::log(uniform_pos()), 1.0 / shape); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace footing::sim::world
