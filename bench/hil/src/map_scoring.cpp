// See footing/bench/hil/map_scoring.hpp; the definitions are in docs/bench.md, "The terrain map's scores".
#include "footing/bench/hil/map_scoring.hpp"

#include <algorithm>
#include <cmath>

namespace footing::bench::hil {

namespace {

std::uint64_t key(std::int32_t cx, std::int32_t cy) noexcept {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cy)) << 32U) | static_cast<std::uint32_t>(cx);
}

// The class with the most evidence (TerrainClass value), 0 when there is none.
template <typename Counts>
int argmax_class(const Counts& c) noexcept {
  int best = -1;
  float best_v = 0.0F;
  for (int k = 0; k < 4; ++k) {
    if (c[static_cast<std::size_t>(k)] > best_v) {
      best_v = c[static_cast<std::size_t>(k)];
      best = k;
    }
  }
  return best + 1;
}

bool is_shape_stop(loco::DecisionReason r) noexcept {
  using R = loco::DecisionReason;
  return r == R::step_too_high || r == R::step_too_deep || r == R::slope_too_steep ||
         r == R::obstacle_ahead || r == R::gap_ahead;
}

Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   const Eigen::Vector2d& p) noexcept {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

}  // namespace

void CellwiseLayer::add_scan(const PointCloud& points, std::span<const TerrainClass> labels,
                             const Eigen::Isometry3f& odom_from_robot) {
  ++scan_;
  const std::size_t n = std::min(points.size(), labels.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto l = static_cast<int>(labels[i]);
    if (l < 1 || l > 4) continue;  // unknown is no evidence
    const Eigen::Vector3f p = odom_from_robot * Eigen::Vector3f(points.x_m[i], points.y_m[i], points.z_m[i]);
    const auto cx = static_cast<std::int32_t>(std::floor(p.x() / cell_m_));
    const auto cy = static_cast<std::int32_t>(std::floor(p.y() / cell_m_));
    Cell& c = cells_[key(cx, cy)];
    if (c.scan != scan_) {  // a newer observation replaces the cell's older one
      c.scan = scan_;
      c.counts = {};
    }
    c.counts[static_cast<std::size_t>(l - 1)] += 1.0F;
  }
}

const std::array<float, 4>* CellwiseLayer::counts(std::int32_t cx, std::int32_t cy) const {
  const auto it = cells_.find(key(cx, cy));
  return it == cells_.end() ? nullptr : &it->second.counts;
}

MapScorer::MapScorer(const world::GroundTruth& truth, const mapping::ZoneLayout& layout, int window_cells)
    : truth_(truth), layout_(layout), spatial_(window_cells, window_cells) {
  for (const auto& f : truth.features()) {
    FeatureOutcome o;
    o.gap = f.kind == world::FeatureKind::gap;
    o.relief = f.relief;
    o.edge = f.edge;
    o.height_m = f.height_m;
    m_.features.push_back(o);
  }
}

const world::CellTruth& MapScorer::truth_at(TruthCache& cache, std::int32_t cx, std::int32_t cy,
                                            float cell_m) {
  const auto [it, fresh] = cache.try_emplace(key(cx, cy));
  if (fresh) {
    const auto c = static_cast<double>(cell_m);
    it->second = truth_.cell((static_cast<double>(cx) + 0.5) * c, (static_cast<double>(cy) + 0.5) * c, c);
  }
  return it->second;
}

Eigen::Vector2d MapScorer::hips(const Eigen::Isometry3d& world_from_robot) const {
  const Eigen::Vector3d h =
      world_from_robot * Eigen::Vector3d(static_cast<double>(layout_.hip_x_m), 0.0, 0.0);
  return {h.x(), h.y()};
}

void MapScorer::score_cells(const mapping::TerrainMap& map, const CellwiseLayer& cellwise,
                            Nanoseconds now_ns) {
  if (!map.placed()) return;
  const mapping::TerrainMapConfig& cfg = map.config();
  const int n = std::min({cfg.cells, spatial_.width(), spatial_.height()});
  const float cell = cfg.cell_m;
  const auto [ox, oy] = map.origin_cell();
  ++m_.evaluations;

  // Spatial (paper 003's CRF on the cell-wise input): the map's own field and solver over
  // the cell-wise counts, U = -log of their Dirichlet mean with the map's prior.
  for (int wy = 0; wy < spatial_.height(); ++wy) {
    for (int wx = 0; wx < spatial_.width(); ++wx) {
      const int i = wy * spatial_.width() + wx;
      const auto* c = wx < n && wy < n ? cellwise.counts(ox + wx, oy + wy) : nullptr;
      const float sum = c != nullptr ? (*c)[0] + (*c)[1] + (*c)[2] + (*c)[3] : 0.0F;
      if (c == nullptr || sum < cfg.min_evidence) {
        spatial_.set_active(i, false);
        continue;
      }
      float* u = spatial_.unary(i);
      for (std::size_t k = 0; k < 4; ++k) {
        u[k] = -std::log(((*c)[k] + cfg.evidence_prior) / (sum + 4.0F * cfg.evidence_prior));
      }
      spatial_.set_active(i, true);
    }
  }
  spatial_.init_from_unary();
  (void)spatial_.solve(cfg.crf);

  for (int wy = 0; wy < n; ++wy) {
    for (int wx = 0; wx < n; ++wx) {
      const std::int32_t cx = ox + wx, cy = oy + wy;
      const float x = (static_cast<float>(cx) + 0.5F) * cell, y = (static_cast<float>(cy) + 0.5F) * cell;
      const mapping::CellView v = map.at(x, y, now_ns);
      if (!v.observed) continue;
      const world::CellTruth& t = truth_at(truth_cache_, cx, cy, cell);
      const auto truth_class = static_cast<int>(t.material);
      if (truth_class >= 1 && truth_class <= 4) {
        const auto* c = cellwise.counts(cx, cy);
        m_.cellwise.add(truth_class, c != nullptr ? argmax_class(*c) : 0);
        m_.temporal.add(truth_class, argmax_class(v.evidence));
        const std::uint8_t s = spatial_.label(wy * spatial_.width() + wx);
        m_.spatial.add(truth_class, s == mapping::kCrfNoLabel ? 0 : s + 1);
        m_.spatio_temporal.add(truth_class, static_cast<int>(v.terrain));
      }
      const auto tn = static_cast<std::size_t>(t.negotiability);
      const auto mn = static_cast<std::size_t>(v.negotiability);
      if (tn >= 1 && tn <= 4) {
        ++m_.neg_cells;
        ++m_.neg_truth[tn];
        if (mn >= 1 && mn <= 4) ++m_.neg_called[mn];
        if (mn == tn) ++m_.neg_hit[tn];
      }
      const double e = static_cast<double>(v.elevation_m) - t.height_m;
      m_.elevation_sq_sum_m2 += e * e;
      ++m_.elevation_cells;
      if (t.negotiability == world::Negotiability::free) {
        ++m_.free_cells;
        if (v.negotiability == Negotiability::obstacle || v.negotiability == Negotiability::gap) {
          ++m_.free_called_hazard;
        }
      }
      mosaic_[key(cx, cy)] = MapMosaicCell{.x_m = x,
                                           .y_m = y,
                                           .elevation_m = v.elevation_m,
                                           .truth_height_m = static_cast<float>(t.height_m),
                                           .terrain = static_cast<std::uint8_t>(v.terrain),
                                           .truth_terrain = static_cast<std::uint8_t>(t.material),
                                           .negotiability = static_cast<std::uint8_t>(v.negotiability),
                                           .truth_negotiability = static_cast<std::uint8_t>(t.negotiability)};
    }
  }
}

void MapScorer::check_features(const mapping::TerrainMap& map, const Eigen::Isometry3d& world_from_robot,
                               double t_s) {
  if (!map.placed()) return;
  const auto cell = static_cast<double>(map.config().cell_m);
  const Eigen::Vector2d h = hips(world_from_robot);
  const Eigen::Vector3d fwd3 = world_from_robot.linear() * Eigen::Vector3d::UnitX();
  const Eigen::Vector2d fwd = Eigen::Vector2d(fwd3.x(), fwd3.y()).normalized();
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  const auto lookahead = static_cast<double>(layout_.change_lookahead_m);
  const auto half = static_cast<double>(layout_.half_width_m);
  const auto features = truth_.features();
  for (std::size_t k = 0; k < features.size(); ++k) {
    const world::TerrainFeature& f = features[k];
    FeatureOutcome& o = m_.features[k];
    const double d = truth_.distance_m(f, {h.x(), h.y()});
    if (d > lookahead + 1.0) continue;
    if (!o.reported && !o.reached) {
      // Reported: min_hazard_cells (2, as the map's read-outs) hazard cells within
      // kNearFeatureM of the feature in the walking strip ahead of the hips.
      int hazard = 0;
      for (double ax = 0.0; ax <= lookahead && hazard < 2; ax += cell) {
        for (double ay = -half; ay <= half && hazard < 2; ay += cell) {
          const Eigen::Vector2d p = h + ax * fwd + ay * left;
          if (truth_.distance_m(f, {p.x(), p.y()}) > kNearFeatureM) continue;
          const Negotiability nm = map.negotiability_at(static_cast<float>(p.x()), static_cast<float>(p.y()));
          const bool hit = o.gap ? (nm == Negotiability::gap || nm == Negotiability::obstacle)
                                 : (nm == Negotiability::rough || nm == Negotiability::obstacle ||
                                    nm == Negotiability::gap);
          hazard += hit ? 1 : 0;
        }
      }
      if (hazard >= 2) {
        o.reported = true;
        o.report_distance_m = d;
        o.report_time_s = t_s;
      }
    }
    if (d <= kReachedM) o.reached = true;
    if (!o.gap && d <= 2.5) {
      // The step's height: map minus truth across the edge at its point nearest the hips.
      const Eigen::Vector2d a(f.a_m.x, f.a_m.y), b(f.b_m.x, f.b_m.y);
      const Eigen::Vector2d q = closest_on_segment(a, b, h);
      const Eigen::Vector2d nrm = Eigen::Vector2d(-(b - a).y(), (b - a).x()).normalized();
      const Eigen::Vector2d pa = q + kStepProbeM * nrm, pb = q - kStepProbeM * nrm;
      const auto now = static_cast<Nanoseconds>(t_s * 1e9);
      const mapping::CellView va = map.at(static_cast<float>(pa.x()), static_cast<float>(pa.y()), now);
      const mapping::CellView vb = map.at(static_cast<float>(pb.x()), static_cast<float>(pb.y()), now);
      if (va.observed && vb.observed) {
        const double dm = static_cast<double>(va.elevation_m) - static_cast<double>(vb.elevation_m);
        const double dt =
            truth_.cell(pa.x(), pa.y(), cell).height_m - truth_.cell(pb.x(), pb.y(), cell).height_m;
        const double sign = dt * f.height_m >= 0.0 ? 1.0 : -1.0;  // to the feature's own direction
        o.measured_height_m = sign * dm;
        o.height_error_m = sign * (dm - dt);
      }
    }
  }
}

void MapScorer::gait_decision(const loco::GaitDecision& d, const Eigen::Isometry3d& world_from_robot) {
  ++m_.decisions;
  const Eigen::Vector2d h = hips(world_from_robot);
  const bool careful = d.params.gait == loco::Gait::stand || d.params.gait == loco::Gait::high_step;
  const auto features = truth_.features();
  for (std::size_t k = 0; k < features.size(); ++k) {
    FeatureOutcome& o = m_.features[k];
    if (o.reached || o.gait_handled || !careful) continue;
    if (truth_.distance_m(features[k], {h.x(), h.y()}) <= kGaitWindowM) o.gait_handled = true;
  }
  // Flat: every cell of the walking strip from the hips to kFlatClearM ahead is truly free.
  const Eigen::Vector3d fwd3 = world_from_robot.linear() * Eigen::Vector3d::UnitX();
  const Eigen::Vector2d fwd = Eigen::Vector2d(fwd3.x(), fwd3.y()).normalized();
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  constexpr auto kCell = static_cast<double>(kStripCellM);
  const auto half = static_cast<double>(layout_.half_width_m);
  bool flat = true;
  for (double ax = 0.0; ax <= kFlatClearM && flat; ax += kCell) {
    for (double ay = -half; ay <= half && flat; ay += kCell) {
      const Eigen::Vector2d p = h + ax * fwd + ay * left;
      const auto cx = static_cast<std::int32_t>(std::floor(p.x() / kCell));
      const auto cy = static_cast<std::int32_t>(std::floor(p.y() / kCell));
      flat = truth_at(strip_cache_, cx, cy, kStripCellM).negotiability == world::Negotiability::free;
    }
  }
  if (!flat) return;
  ++m_.flat_decisions;
  if (d.params.gait == loco::Gait::stand && is_shape_stop(d.reason)) ++m_.flat_stops;
}

std::vector<MapMosaicCell> MapScorer::mosaic() const {
  std::vector<MapMosaicCell> out;
  out.reserve(mosaic_.size());
  for (const auto& [k, c] : mosaic_) out.push_back(c);
  std::sort(out.begin(), out.end(), [](const MapMosaicCell& a, const MapMosaicCell& b) {
    return a.y_m != b.y_m ? a.y_m < b.y_m : a.x_m < b.x_m;
  });
  return out;
}

}  // namespace footing::bench::hil
