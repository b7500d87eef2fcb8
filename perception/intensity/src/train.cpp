// Training: bin by range with a counting sort, then fit every bin of every material.
#include "footing/intensity/train.hpp"

#include "footing/intensity/model_check.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <vector>

namespace footing::intensity {
namespace {

// Fits one bin from the pooled readings [begin, end) of one material's sorted intensities.
BinModel fit_bin(std::span<const float> pool, std::uint32_t n_own, std::uint16_t borrow,
                 std::uint32_t max_fit_samples, std::vector<float>& scratch) {
  BinModel bin;
  bin.n_own = n_own;
  bin.n_fit = static_cast<std::uint32_t>(pool.size());
  bin.borrow_bins = borrow;

  SufficientStats stats;
  for (const float v : pool) stats.add(static_cast<double>(v));
  bin.mean = stats.sum / stats.n;
  const double dm = bin.mean - stats.shift;
  bin.stddev = std::sqrt(std::max(0.0, stats.sum_sq / stats.n - dm * dm));

  // Every k-th reading in arrival order: deterministic, and it spreads over the whole
  // collection run rather than its first minutes.
  scratch.clear();
  if (pool.size() <= max_fit_samples) {
    scratch.assign(pool.begin(), pool.end());
  } else {
    const double stride = static_cast<double>(pool.size()) / static_cast<double>(max_fit_samples);
    for (std::uint32_t i = 0; i < max_fit_samples; ++i) {
      scratch.push_back(pool[static_cast<std::size_t>(static_cast<double>(i) * stride)]);
    }
  }
  std::sort(scratch.begin(), scratch.end());
  if (const auto best = best_fit(scratch, stats)) {
    bin.dist = best->dist;
    bin.ks = best->ks;
    bin.valid = true;
  }
  return bin;
}

// A fit the loader would refuse (model_check.hpp: e.g. a standard deviation of 0 when
// every reading is equal) is no fit: the bin stays unknown.
void drop_implausible(BinModel& bin, const IntensityModel& model) {
  if (bin.valid && implausible_bin(bin, model) != nullptr) bin.valid = false;
}

}  // namespace

TerrainClass terrain_for_material_name(std::string_view name) noexcept {
  char buf[16] = {};
  if (name.size() >= sizeof(buf)) return TerrainClass::unknown;
  for (std::size_t i = 0; i < name.size(); ++i) {
    buf[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
  }
  const auto c = terrain_class_from_string(std::string_view(buf, name.size()));
  return c.value_or(TerrainClass::unknown);
}

Result<IntensityModel> train(const TrainingInput& in, const TrainingOptions& opt) {
  const std::size_t n = in.range_m.size();
  if (n == 0 || in.intensity.size() != n || in.material.size() != n) return fail(Error::invalid_argument);
  if (in.material_names.empty() || in.material_names.size() > kMaxMaterials) return fail(Error::invalid_argument);
  if (!(opt.bin_m > 0.0) || !std::isfinite(opt.bin_m) || opt.min_per_bin < 2 || opt.max_fit_samples < 16) {
    return fail(Error::invalid_argument);
  }

  float lo = std::numeric_limits<float>::infinity();
  float hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const float r = in.range_m[i];
    if (!std::isfinite(r) || r < 0.0F || !std::isfinite(in.intensity[i])) return fail(Error::invalid_argument);
    if (in.material[i] >= in.material_names.size()) return fail(Error::invalid_argument);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }

  IntensityModel model;
  model.bin_m = opt.bin_m;
  model.range_lo_m = std::floor(static_cast<double>(lo) / opt.bin_m) * opt.bin_m;
  const double span_bins = std::floor((static_cast<double>(hi) - model.range_lo_m) / opt.bin_m) + 1.0;
  if (span_bins > static_cast<double>(kMaxBins)) return fail(Error::invalid_argument);
  model.bin_count = static_cast<std::uint32_t>(span_bins);
  model.min_per_bin = opt.min_per_bin;
  model.max_borrow_bins = opt.max_borrow_bins;

  const std::size_t materials = in.material_names.size();
  const std::size_t bins = model.bin_count;
  // Counting sort by key = material * bins + bin: offsets[key] is where that bin starts.
  std::vector<std::uint32_t> key_of(n);
  std::vector<std::size_t> offsets(materials * bins + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    // The top reading can round onto bin_count; it belongs to the last bin.
    const auto b = model.bin_of(static_cast<double>(in.range_m[i])).value_or(model.bin_count - 1);
    const auto key = static_cast<std::uint32_t>(in.material[i] * bins + b);
    key_of[i] = key;
    ++offsets[key + 1];
  }
  for (std::size_t k = 1; k < offsets.size(); ++k) offsets[k] += offsets[k - 1];
  std::vector<float> sorted(n);
  {
    std::vector<std::size_t> cursor(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[cursor[key_of[i]]++] = in.intensity[i];
  }
  key_of = {};

  const std::size_t total = materials * bins;
  std::size_t done = 0;
  std::vector<float> scratch;
  scratch.reserve(opt.max_fit_samples);
  model.materials.resize(materials);
  for (std::size_t m = 0; m < materials; ++m) {
    MaterialModel& mat = model.materials[m];
    mat.name = in.material_names[m];
    mat.terrain = terrain_for_material_name(mat.name);
    mat.bins.assign(bins, BinModel{});
    const std::size_t* off = &offsets[m * bins];
    const auto count = [&](std::size_t b) { return static_cast<std::uint32_t>(off[b + 1] - off[b]); };
    // The trained range: from the first to the last bin that holds any reading. Bins
    // outside it stay invalid (unknown), whatever their neighbours hold.
    std::size_t first = bins, last = 0;
    for (std::size_t b = 0; b < bins; ++b) {
      if (count(b) > 0) {
        first = std::min(first, b);
        last = b;
      }
    }
    for (std::size_t b = first; b <= last && first < bins; ++b) {
      // Widen the window symmetrically until it holds min_per_bin readings.
      for (std::uint32_t k = 0; k <= opt.max_borrow_bins; ++k) {
        const std::size_t a = (b >= first + k) ? b - k : first;
        const std::size_t z = std::min(last, b + k);
        const std::size_t pooled = off[z + 1] - off[a];
        if (pooled >= opt.min_per_bin) {
          const std::span<const float> pool(sorted.data() + off[a], pooled);
          mat.bins[b] = fit_bin(pool, count(b), static_cast<std::uint16_t>(k), opt.max_fit_samples, scratch);
          drop_implausible(mat.bins[b], model);
          break;
        }
      }
      if (!mat.bins[b].valid) mat.bins[b].n_own = count(b);
      if (opt.progress && (b % 64) == 0) opt.progress(m * bins + b, total);
    }
    done = (m + 1) * bins;
    if (opt.progress) opt.progress(done, total);
  }
  return model;
}

}  // namespace footing::intensity
