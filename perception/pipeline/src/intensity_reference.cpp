#include "footing/pipeline/intensity_reference.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace footing::pipeline {

namespace {

bool fitted(const intensity::BinModel& b) noexcept { return b.valid && b.mean > 0.0 && std::isfinite(b.mean); }

}  // namespace

segmentation::IntensityReference intensity_reference(const intensity::IntensityModel& model) {
  segmentation::IntensityReference ref;
  ref.range_lo_m = static_cast<float>(model.range_lo_m);
  ref.bin_m = static_cast<float>(model.bin_m);
  const std::size_t bins = model.bin_count;
  std::vector<const intensity::MaterialModel*> used;
  for (const auto& m : model.materials) {
    bool any = false;
    for (std::size_t b = 0; b < bins && b < m.bins.size(); ++b) any = any || fitted(m.bins[b]);
    if (any) used.push_back(&m);
  }
  if (used.empty() || bins == 0) return ref;
  // all[b]: every used material fitted at b.
  std::vector<char> all(bins, 1), some(bins, 0);
  std::vector<double> sum_all(bins, 0.0), sum_some(bins, 0.0);
  std::vector<int> n_some(bins, 0);
  for (std::size_t b = 0; b < bins; ++b) {
    for (const auto* m : used) {
      if (b < m->bins.size() && fitted(m->bins[b])) {
        const double l = std::log(m->bins[b].mean);
        sum_all[b] += l;
        sum_some[b] += l;
        ++n_some[b];
        some[b] = 1;
      } else {
        all[b] = 0;
      }
    }
  }
  bool any_all = false;
  for (std::size_t b = 0; b < bins; ++b) any_all = any_all || all[b] != 0;
  const std::vector<char>& have = any_all ? all : some;
  std::vector<float> value(bins, 0.0F);
  for (std::size_t b = 0; b < bins; ++b) {
    if (have[b] == 0) continue;
    value[b] = any_all ? static_cast<float>(sum_all[b] / static_cast<double>(used.size()))
                       : static_cast<float>(sum_some[b] / static_cast<double>(n_some[b]));
  }
  // Fill the gaps from the nearest bin that has a value (ties: the lower bin).
  ref.log_mean.assign(bins, 0.0F);
  for (std::size_t b = 0; b < bins; ++b) {
    if (have[b] != 0) {
      ref.log_mean[b] = value[b];
      continue;
    }
    for (std::size_t d = 1; d < bins; ++d) {
      if (b >= d && have[b - d] != 0) {
        ref.log_mean[b] = value[b - d];
        break;
      }
      if (b + d < bins && have[b + d] != 0) {
        ref.log_mean[b] = value[b + d];
        break;
      }
    }
  }
  return ref;
}

}  // namespace footing::pipeline
