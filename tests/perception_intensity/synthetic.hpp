// Test helpers: draw samples from a known Distribution and build training sets whose
// per-bin distributions are known exactly, so tests can compare against the truth.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "draw.hpp"
#include "footing/intensity/distribution.hpp"
#include "footing/intensity/train.hpp"

namespace footing::intensity::test {

// The tools' sampler (perception/intensity/tools/draw.hpp), so tests and the synthetic
// readings draw the same way.
using tools::draw;

inline std::vector<float> draw_n(const Distribution& d, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<float> out(n);
  for (float& v : out) v = static_cast<float>(draw(d, rng));
  return out;
}

// Readings for several materials over [lo_m, hi_m), uniform in range; truth(material,
// range_m) gives the generating distribution at that range.
struct Readings {
  std::vector<float> range_m;
  std::vector<float> intensity;
  std::vector<std::uint16_t> material;
  std::vector<std::string> names;

  TrainingInput input() const { return TrainingInput{range_m, intensity, material, names}; }
};

using Truth = std::function<Distribution(std::size_t material, double range_m)>;

inline Readings make_readings(std::vector<std::string> names, double lo_m, double hi_m,
                              std::size_t per_material, const Truth& truth, std::uint64_t seed) {
  Readings r;
  r.names = std::move(names);  // a move: GCC 12 for aarch64 sees a false null dereference in a copy
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> range(lo_m, hi_m);
  for (std::size_t m = 0; m < r.names.size(); ++m) {
    for (std::size_t i = 0; i < per_material; ++i) {
      const double x = range(rng);
      r.range_m.push_back(static_cast<float>(x));
      r.intensity.push_back(static_cast<float>(draw(truth(m, x), rng)));
      r.material.push_back(static_cast<std::uint16_t>(m));
    }
  }
  return r;
}

}  // namespace footing::intensity::test
