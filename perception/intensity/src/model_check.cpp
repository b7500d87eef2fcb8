// Model content checks (model_check.hpp): plausibility of the grid and of every fitted
// bin, and the "too thin to classify" rule.
#include "footing/intensity/model_check.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace footing::intensity {
namespace {

std::unexpected<DetailedError> refuse(std::string message) {
  return fail(Error::invalid_argument, std::move(message));
}

// %g with enough digits to show 5e-324 and 1e308 as they are.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool bounded(double v) noexcept {
  return std::isfinite(v) && std::fabs(v) <= kMaxParameter;
}
bool scale_ok(double v) noexcept {
  return bounded(v) && v >= kMinScale;
}

std::string where(const IntensityModel& model, const MaterialModel& m, std::uint32_t b) {
  return "material " + m.name + " bin " + std::to_string(b) + " (" + num(model.bin_lo_m(b)) + ".." +
         num(model.bin_lo_m(b + 1)) + " m): ";
}

}  // namespace

const char* implausible_bin(const BinModel& b, const IntensityModel& model) noexcept {
  if (!is_valid(b.dist)) return "distribution parameters are NaN, infinite or a non-positive scale/shape";
  if (!bounded(b.dist.p1)) return "p1 is beyond 1e9";
  if (!scale_ok(b.dist.p2)) return "p2 (scale) is below 1e-6 or beyond 1e9";
  if ((b.dist.family == Family::gamma || b.dist.family == Family::weibull) && !scale_ok(b.dist.p1)) {
    return "p1 (shape) is below 1e-6 or beyond 1e9";
  }
  if (!bounded(b.mean)) return "mean is not finite or beyond 1e9";
  if (!scale_ok(b.stddev)) return "stddev is not > 0 (at least 1e-6) or beyond 1e9";
  if (!(b.ks >= 0.0 && b.ks <= 1.0)) return "ks is not in 0..1";
  if (b.n_fit < model.min_per_bin || b.n_fit < 2) return "n_fit is below min_per_bin";
  if (b.borrow_bins > model.max_borrow_bins) return "borrow_bins is beyond max_borrow_bins";
  return nullptr;
}

Detailed<void> check_grid(const IntensityModel& model) {
  if (!std::isfinite(model.range_lo_m) || model.range_lo_m < 0.0 || model.range_lo_m >= kMaxModelRangeM) {
    return refuse("grid: range_lo_m " + num(model.range_lo_m) +
                  " m is outside 0..60 m (the UTM-30LX's range)");
  }
  if (!std::isfinite(model.bin_m) || model.bin_m < kMinBinM || model.bin_m > kMaxModelRangeM) {
    return refuse("grid: bin_m " + num(model.bin_m) + " m is outside 0.001..60 m");
  }
  if (model.bin_count == 0 || model.bin_count > kMaxBins) {
    return refuse("grid: bin_count " + std::to_string(model.bin_count) + " is outside 1.." +
                  std::to_string(kMaxBins));
  }
  if (const double last = model.bin_lo_m(model.bin_count - 1); !(last < kMaxModelRangeM)) {
    return refuse("grid: the last bin starts at " + num(last) + " m, beyond 60 m (range_lo_m " +
                  num(model.range_lo_m) + " + " + std::to_string(model.bin_count - 1) + " x bin_m " +
                  num(model.bin_m) + ")");
  }
  if (model.min_per_bin < 2) {
    return refuse("grid: min_per_bin " + std::to_string(model.min_per_bin) + " is below 2");
  }
  return {};
}

Detailed<void> check_model(const IntensityModel& model) {
  if (auto g = check_grid(model); !g) return g;
  if (model.materials.empty() || model.materials.size() > kMaxMaterials) {
    return refuse("material count " + std::to_string(model.materials.size()) + " is outside 1.." +
                  std::to_string(kMaxMaterials));
  }
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const MaterialModel& m = model.materials[i];
    if (m.name.empty()) return refuse("material " + std::to_string(i) + ": empty name");
    for (std::size_t j = 0; j < i; ++j) {
      if (model.materials[j].name == m.name) return refuse("material " + m.name + ": named twice");
    }
    if (m.bins.size() != model.bin_count) {
      return refuse("material " + m.name + ": " + std::to_string(m.bins.size()) + " bins, the grid has " +
                    std::to_string(model.bin_count));
    }
    std::uint64_t readings = 0, fitted_readings = 0;
    std::uint32_t fitted = 0;
    for (std::uint32_t b = 0; b < model.bin_count; ++b) {
      const BinModel& bin = m.bins[b];
      readings += bin.n_own;
      if (!bin.valid) continue;
      if (const char* why = implausible_bin(bin, model)) return refuse(where(model, m, b) + why);
      ++fitted;
      fitted_readings += bin.n_own;
    }
    const std::string rule = " (too thin to classify: each bin needs min_per_bin " +
                             std::to_string(model.min_per_bin) + " readings, pooling up to " +
                             std::to_string(model.max_borrow_bins) + " neighbours each side)";
    if (fitted == 0) {
      return refuse("material " + m.name + ": no fitted bin, " + std::to_string(readings) +
                    " readings over " + std::to_string(model.bin_count) + " bins" + rule);
    }
    if (readings > 0 &&
        static_cast<double>(fitted_readings) < kMinFittedReadingShare * static_cast<double>(readings)) {
      return refuse("material " + m.name + ": only " + std::to_string(fitted_readings) + " of its " +
                    std::to_string(readings) + " readings lie in its " + std::to_string(fitted) +
                    " fitted bins, fewer than " + num(kMinFittedReadingShare * 100.0) + " %" + rule);
    }
  }
  return {};
}

}  // namespace footing::intensity
