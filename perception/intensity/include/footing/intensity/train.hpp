// Training: readings (range, intensity, material) in, IntensityModel out.
// Not real-time: allocates O(readings) working memory, single-threaded.
//
// Cost: two passes over the readings to bin them (a counting sort), then per valid bin
// the closed-form fits (normal, lognormal, gamma) on all of its readings and the
// iterative fits (Cauchy, Weibull, logistic) plus the KS statistics on a deterministic
// subsample of at most max_fit_samples readings (every k-th reading in arrival order).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "footing/core/error.hpp"
#include "footing/intensity/model.hpp"

namespace footing::intensity {

struct TrainingOptions {
  double bin_m = 0.01;                 // bin width; the paper uses 1 cm
  std::uint32_t min_per_bin = 500;     // the paper keeps bins with >= 500 readings
  std::uint32_t max_borrow_bins = 5;   // a sparse bin pools at most this many bins each side
  std::uint32_t max_fit_samples = 2048;  // subsample size for iterative fits and KS
  // Called every 64 bins and at the end of each material (bins done, bins total); may be empty.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// Structure of arrays, all of one length. material[i] indexes material_names.
struct TrainingInput {
  std::span<const float> range_m;
  std::span<const float> intensity;
  std::span<const std::uint16_t> material;
  std::span<const std::string> material_names;
};

// Errors: invalid_argument for mismatched lengths, no readings, a material index out of
// range, a non-finite or negative range or non-finite intensity (the CSV reader reports
// these earlier with line numbers), more than kMaxMaterials materials, a non-positive
// bin width or a grid larger than kMaxBins.
[[nodiscard]] Result<IntensityModel> train(const TrainingInput& input, const TrainingOptions& options);

}  // namespace footing::intensity
