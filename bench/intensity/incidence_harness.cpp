#include "incidence_harness.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace footing::intensity::bench {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

}  // namespace

IncidenceEdges quantile_edges(std::span<const float> incidence_rad, std::size_t k) {
  IncidenceEdges edges;
  if (k <= 1 || incidence_rad.empty()) return edges;
  std::vector<float> sorted(incidence_rad.begin(), incidence_rad.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < k; ++i) {
    const double e = static_cast<double>(sorted[i * sorted.size() / k]);
    if (edges.empty() || e > edges.back()) edges.push_back(e);
  }
  return edges;
}

Result<KeyedModel> KeyedModel::train(const TrainingInput& in, std::span<const float> incidence_rad,
                                     const IncidenceEdges& edges, const TrainingOptions& opt,
                                     const ClassifierOptions& copt) {
  if (incidence_rad.size() != in.range_m.size()) return fail(Error::invalid_argument);
  if (!std::is_sorted(edges.begin(), edges.end()) ||
      std::adjacent_find(edges.begin(), edges.end()) != edges.end()) {
    return fail(Error::invalid_argument);
  }
  auto all = intensity::train(in, opt);
  if (!all) return fail(all.error());
  KeyedModel km(Classifier(*all, copt), copt);
  km.edges_ = edges;
  const std::size_t bins = edges.size() + 1;
  km.per_bin_.resize(bins);
  km.counts_.assign(bins, 0);
  if (bins == 1) {
    km.per_bin_[0].emplace(*all, copt);
    km.counts_[0] = in.range_m.size();
    return km;
  }
  std::vector<float> r, x;
  std::vector<std::uint16_t> m;
  for (std::size_t b = 0; b < bins; ++b) {
    r.clear();
    x.clear();
    m.clear();
    for (std::size_t i = 0; i < in.range_m.size(); ++i) {
      if (km.bin_of(incidence_rad[i]) != b) continue;
      r.push_back(in.range_m[i]);
      x.push_back(in.intensity[i]);
      m.push_back(in.material[i]);
    }
    km.counts_[b] = r.size();
    if (r.empty()) continue;
    // Every material name is passed, so material indices agree across the bins' models.
    auto model = intensity::train(TrainingInput{r, x, m, in.material_names}, opt);
    if (model) km.per_bin_[b].emplace(*model, copt);
  }
  return km;
}

std::size_t KeyedModel::bin_of(float incidence_rad) const noexcept {
  const auto it = std::upper_bound(edges_.begin(), edges_.end(), static_cast<double>(incidence_rad));
  return static_cast<std::size_t>(it - edges_.begin());
}

bool KeyedModel::log_densities(float range_m, float intensity, float incidence_rad, std::span<double> out,
                               bool& fell_back) const noexcept {
  fell_back = false;
  const std::size_t n = std::min(material_count(), out.size());
  if (!std::isfinite(range_m) || !std::isfinite(intensity)) return false;
  range_only_.log_densities(range_m, intensity, out);
  if (bins() > 1) {
    // Back off per material: a material the point's incidence cell does not know keeps
    // its range-only density (as a sparse range bin pools its neighbours rather than
    // making the material unknown).
    const auto& c = per_bin_[std::isfinite(incidence_rad) ? bin_of(incidence_rad) : 0];
    std::array<double, kMaxMaterials> keyed{};
    keyed.fill(kNegInf);
    if (c) c->log_densities(range_m, intensity, std::span(keyed).first(n));
    for (std::size_t k = 0; k < n; ++k) {
      if (keyed[k] > kNegInf) {
        out[k] = keyed[k];
      } else if (out[k] > kNegInf) {
        fell_back = true;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (out[k] > kNegInf) return true;
  }
  return false;
}

Score evaluate(const KeyedModel& model, const TestSet& t,
               std::vector<std::pair<std::int8_t, float>>* labels) {
  const std::size_t mats = model.material_count();
  const std::size_t n = std::min(
      {t.range_m.size(), t.intensity.size(), t.incidence_rad.size(), t.truth.size(), t.segment.size()});
  Score s;
  s.mat_points.assign(mats, 0);
  s.mat_points_correct.assign(mats, 0);
  s.mat_segments.assign(mats, 0);
  s.mat_segments_correct.assign(mats, 0);
  std::uint32_t segs = 0;
  for (std::size_t i = 0; i < n; ++i) segs = std::max(segs, t.segment[i] + 1);
  // Each segment's readings' log densities (kMaxMaterials per reading), for the library's
  // segment rule: the harness only swaps the density model, never the decision.
  std::vector<std::vector<double>> seg_lp(segs);
  std::vector<int> seg_truth(segs, -1);
  std::array<double, kMaxMaterials> lp{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t truth = t.truth[i];
    const std::uint32_t seg = t.segment[i];
    if (seg_truth[seg] < 0) seg_truth[seg] = static_cast<int>(truth);
    ++s.points;
    if (truth < mats) ++s.mat_points[truth];
    lp.fill(kNegInf);
    bool fell_back = false;
    const bool ok = model.log_densities(t.range_m[i], t.intensity[i], t.incidence_rad[i], lp, fell_back);
    s.points_fallback += fell_back ? 1 : 0;
    if (!ok) {
      ++s.points_unknown;
      continue;
    }
    // The point: argmax, ties to the lower index (as Classifier's probability method).
    int best = -1;
    double best_lp = kNegInf;
    for (std::size_t k = 0; k < mats; ++k) {
      if (lp[k] > best_lp) {
        best_lp = lp[k];
        best = static_cast<int>(k);
      }
    }
    if (best == static_cast<int>(truth)) {
      ++s.points_correct;
      ++s.mat_points_correct[truth];
    }
    if (best_lp > kNegInf) seg_lp[seg].insert(seg_lp[seg].end(), lp.begin(), lp.end());
  }
  if (labels != nullptr) labels->assign(segs, {kUnknownMaterial, 0.0F});
  for (std::uint32_t g = 0; g < segs; ++g) {
    if (seg_truth[g] < 0) continue;  // an id with no rows
    const auto truth = static_cast<std::size_t>(seg_truth[g]);
    ++s.segments;
    if (truth < mats) ++s.mat_segments[truth];
    if (seg_lp[g].empty()) continue;  // unknown: wrong
    const SegmentLabel l = likelihood_segment_rule(seg_lp[g], kMaxMaterials, mats, model.options());
    if (l.best < 0) continue;
    if (labels != nullptr) (*labels)[g] = {l.best, l.margin};
    const bool right = l.best == static_cast<std::int8_t>(truth);
    if (right) {
      ++s.segments_correct;
      ++s.mat_segments_correct[truth];
    }
    if (l.material >= 0) {
      ++s.segments_labelled;
      s.segments_labelled_correct += right ? 1 : 0;
    }
  }
  return s;
}

}  // namespace footing::intensity::bench
