// One draw from a Distribution (distribution.hpp) with the standard library's generators:
// the one sampler behind the synthetic readings (synthetic.hpp) and the unit tests'
// helpers (tests/perception_intensity/synthetic.hpp). Header-only, so the unit tests, which also run
// in cross builds where the tools are not built, can use it without linking them.
#pragma once

#include <cmath>
#include <random>

#include "footing/intensity/distribution.hpp"

namespace footing::intensity::tools {

inline double draw(const Distribution& d, std::mt19937_64& rng) {
  switch (d.family) {
    case Family::normal: return std::normal_distribution<double>(d.p1, d.p2)(rng);
    case Family::cauchy: return std::cauchy_distribution<double>(d.p1, d.p2)(rng);
    case Family::lognormal: return std::lognormal_distribution<double>(d.p1, d.p2)(rng);
    case Family::gamma: return std::gamma_distribution<double>(d.p1, d.p2)(rng);
    case Family::weibull: return std::weibull_distribution<double>(d.p1, d.p2)(rng);
    case Family::logistic: {
      const double u = std::uniform_real_distribution<double>(1e-12, 1.0 - 1e-12)(rng);
      return d.p1 + d.p2 * std::log(u / (1.0 - u));
    }
  }
  return 0.0;
}

}  // namespace footing::intensity::tools
