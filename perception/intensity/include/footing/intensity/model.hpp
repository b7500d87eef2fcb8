// The intensity model: per material, one fitted intensity distribution per range bin
// (paper 002, III-B and Fig. 2). Bins share one grid across materials:
// bin b covers [range_lo_m + b * bin_m, range_lo_m + (b + 1) * bin_m).
//
// A bin is `valid` when it was fitted: either its own readings reached min_per_bin, or it
// lies inside the material's trained range and pooling up to max_borrow_bins neighbours
// on each side reached min_per_bin (docs/intensity-model.md, "Sparse bins"). An invalid
// bin means "this material is unknown at this range": classifiers never guess there.
//
// Built by train() (train.hpp) or decode_model() (model_codec.hpp); read-only afterwards
// and safe to share between threads.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "footing/core/terrain_class.hpp"
#include "footing/intensity/distribution.hpp"

namespace footing::intensity {

// Capacity of the classifiers' fixed per-call arrays; the model refuses more materials.
inline constexpr std::size_t kMaxMaterials = 16;
// Largest grid accepted (e.g. 0..100 m at 1 mm); guards against absurd --bin-m values.
inline constexpr std::uint32_t kMaxBins = 100000;

struct BinModel {
  std::uint32_t n_own = 0;        // readings that fell into this bin
  std::uint32_t n_fit = 0;        // readings the fit used (own plus borrowed)
  std::uint16_t borrow_bins = 0;  // half-width of the pooled window; 0 = own readings only
  bool valid = false;             // fitted; false = material unknown at this range
  double mean = 0.0;              // mean intensity of the readings used (Simple's curve)
  double stddev = 0.0;            // their standard deviation (the plot's band)
  Distribution dist;              // lowest-KS family among the six, ML parameters
  double ks = 1.0;                // its Kolmogorov-Smirnov statistic
};

struct MaterialModel {
  std::string name;                          // as in the training CSV
  TerrainClass terrain = TerrainClass::unknown;  // grass/sand/concrete/metal by name, else unknown
  std::vector<BinModel> bins;                // bin_count entries
};

struct IntensityModel {
  double range_lo_m = 0.0;
  double bin_m = 0.01;
  std::uint32_t bin_count = 0;
  std::uint32_t min_per_bin = 500;
  std::uint32_t max_borrow_bins = 0;
  std::vector<MaterialModel> materials;

  // Bin of a range, or nullopt outside the grid (or for NaN). The one definition of the
  // grid: training and classification both use it.
  [[nodiscard]] std::optional<std::uint32_t> bin_of(double range_m) const noexcept {
    const double f = std::floor((range_m - range_lo_m) / bin_m);
    if (!(f >= 0.0) || !(f < static_cast<double>(bin_count))) return std::nullopt;
    return static_cast<std::uint32_t>(f);
  }
  [[nodiscard]] double bin_lo_m(std::uint32_t b) const noexcept {
    return range_lo_m + static_cast<double>(b) * bin_m;
  }
  // Index of the material with this name, or nullopt.
  [[nodiscard]] std::optional<std::size_t> find_material(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < materials.size(); ++i) {
      if (materials[i].name == name) return i;
    }
    return std::nullopt;
  }
};

// Maps a CSV material name to the system's terrain class: the standard names (any case)
// map to their class, everything else to unknown.
[[nodiscard]] TerrainClass terrain_for_material_name(std::string_view name) noexcept;

}  // namespace footing::intensity
