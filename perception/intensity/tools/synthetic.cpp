#include "synthetic.hpp"

#include <algorithm>
#include <cmath>

namespace footing::intensity::tools {

Distribution synthetic_truth(std::size_t material, double range_m) {
  const double r = range_m;
  switch (material) {
    case 0: return {Family::lognormal, std::log(1900.0 - 250.0 * r), 0.12};
    case 1: return {Family::gamma, 150.0, (2500.0 - 350.0 * r) / 150.0};
    case 2: return {Family::normal, 2900.0 - 500.0 * r, 160.0};
    default: return {Family::weibull, 9.0, 3900.0 - 700.0 * r};
  }
}

SyntheticReadings make_synthetic(std::size_t per_material, std::size_t segment_size, std::uint64_t seed) {
  SyntheticReadings out;
  const std::size_t n = per_material * kSyntheticMaterials.size();
  out.range_m.reserve(n);
  out.intensity.reserve(n);
  out.material.reserve(n);
  out.segment.reserve(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> range(kSyntheticLoM, kSyntheticHiM);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::uint32_t segment = 0;
  for (std::size_t m = 0; m < kSyntheticMaterials.size(); ++m) {
    double centre = range(rng);
    for (std::size_t i = 0; i < per_material; ++i) {
      if (segment_size > 1 && i % segment_size == 0) {
        if (i > 0) ++segment;
        centre = range(rng);
      }
      const double r = segment_size > 1 ? std::clamp(centre + jitter(rng), kSyntheticLoM, kSyntheticHiM - 1e-6) : range(rng);
      out.range_m.push_back(static_cast<float>(r));
      out.intensity.push_back(static_cast<float>(draw(synthetic_truth(m, r), rng)));
      out.material.push_back(static_cast<std::uint16_t>(m));
      out.segment.push_back(segment_size > 1 ? segment : static_cast<std::uint32_t>(out.range_m.size() - 1));
    }
    ++segment;
  }
  return out;
}

}  // namespace footing::intensity::tools
