// Synthetic labelled readings with known per-range distributions: four materials in four
// families whose curves fall with range and overlap, loosely shaped like the paper's
// Fig. 2. For demonstrations, end-to-end checks and the benchmarks; not a sensor model.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "draw.hpp"
#include "footing/intensity/distribution.hpp"

namespace footing::intensity::tools {

inline const std::array<std::string, 4> kSyntheticMaterials = {"grass", "sand", "concrete", "metal"};
inline constexpr double kSyntheticLoM = 0.5;
inline constexpr double kSyntheticHiM = 2.5;

// The generating distribution of material m (index into kSyntheticMaterials) at a range.
Distribution synthetic_truth(std::size_t material, double range_m);

struct SyntheticReadings {
  std::vector<float> range_m;
  std::vector<float> intensity;
  std::vector<std::uint16_t> material;
  std::vector<std::uint32_t> segment;  // consecutive groups of segment_size rows of one material
};

// per_material readings of each material, ranges uniform over [kSyntheticLoM, kSyntheticHiM)
// (with segment_size > 1, a segment's ranges lie within 5 cm of a random centre).
SyntheticReadings make_synthetic(std::size_t per_material, std::size_t segment_size, std::uint64_t seed);

}  // namespace footing::intensity::tools
