// Ground truth per map cell and the scene's steps and gaps, from the World's geometry.
#include "footing/sim/world/truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace footing::sim::world {
namespace {

// Samples per axis: the mean height over the cell (sub-cell centres), and the foot region
// (its edges included, so a step on the region's border is seen). A 4 cm cell with 3 cm of
// foot radius is sampled every 2.5 cm.
constexpr int kMeanSamples = 4;
constexpr int kFootSamples = 5;
// Either side of an edge, to tell the polygon's inside from its outside.
constexpr double kEdgeProbeM = 0.005;
// Steps are found along each edge in pieces this long: where later relief covers part of an
// edge, the listed step ends within this of where the geometry does.
constexpr double kEdgePieceM = 0.05;

double segment_distance(Vec2 a, Vec2 b, Vec2 p) noexcept {
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double l2 = ex * ex + ey * ey;
  const double t = l2 > 0.0 ? std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + t * ex), p.y - (a.y + t * ey));
}

// The least width of a polygon: over its edges, the extent of its points across the edge's
// line (exact for a convex polygon, an upper bound for others).
double least_width(const std::vector<Vec2>& p) noexcept {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    const double ex = p[i].x - p[j].x, ey = p[i].y - p[j].y;
    const double len = std::hypot(ex, ey);
    if (len <= 0.0) continue;
    double lo = 0.0, hi = 0.0;
    for (const Vec2& q : p) {
      const double d = ((q.x - p[j].x) * ey - (q.y - p[j].y) * ex) / len;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    best = std::min(best, hi - lo);
  }
  return best;
}

}  // namespace

GroundTruth::GroundTruth(const World& world, RobotAbility ability) : world_(&world), ability_(ability) {
  const Scene& s = world.scene();
  relief_gap_.assign(s.relief.size(), 0);
  // Gaps first: their edges are not steps.
  for (std::size_t i = 0; i < s.relief.size(); ++i) {
    const Relief& r = s.relief[i];
    if (r.kind != ReliefKind::ditch && r.kind != ReliefKind::hole) continue;
    // The rim: the mean ground just outside the edges' midpoints (relief offsets only: the
    // waves are the same either side).
    double rim = 0.0;
    double inner = 0.0;
    int n = 0;
    const auto& p = r.polygon;
    for (std::size_t k = 0, j = p.size() - 1; k < p.size(); j = k++) {
      const double mx = 0.5 * (p[j].x + p[k].x), my = 0.5 * (p[j].y + p[k].y);
      const double len = std::hypot(p[k].x - p[j].x, p[k].y - p[j].y);
      const double nx = (p[k].y - p[j].y) / len * kEdgeProbeM, ny = -(p[k].x - p[j].x) / len * kEdgeProbeM;
      const bool left_in = world.relief_at(mx - nx, my - ny) == static_cast<int>(i);
      const double ox = left_in ? mx + nx : mx - nx, oy = left_in ? my + ny : my - ny;
      const double ix = left_in ? mx - nx : mx + nx, iy = left_in ? my - ny : my + ny;
      if (world.relief_at(ix, iy) != static_cast<int>(i)) continue;  // covered by later relief
      rim += world.relief_offset_m(ox, oy);
      inner += world.relief_offset_m(ix, iy);
      ++n;
    }
    if (n == 0) continue;
    const double depth = (rim - inner) / n;
    if (depth <= ability_.gap_depth_m) continue;
    const double width = least_width(p);
    relief_gap_[i] = width > ability_.max_gap_m ? 1 : 2;
    if (relief_gap_[i] != 1) continue;
    TerrainFeature f;
    f.kind = FeatureKind::gap;
    f.relief = static_cast<int>(i);
    f.a_m = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    f.b_m = {-f.a_m.x, -f.a_m.y};
    for (const Vec2& q : p) {
      f.a_m = {std::min(f.a_m.x, q.x), std::min(f.a_m.y, q.y)};
      f.b_m = {std::max(f.b_m.x, q.x), std::max(f.b_m.y, q.y)};
    }
    f.height_m = depth;
    f.width_m = width;
    features_.push_back(f);
  }
  // Steps: each edge in pieces of at most kEdgePieceM, probed either side; consecutive pieces
  // with the same neighbour outside and a rise beyond free_step_m make one feature (its
  // largest rise), so an edge partly covered by later relief is listed where it steps.
  for (std::size_t i = 0; i < s.relief.size(); ++i) {
    if (relief_gap_[i] != 0) continue;
    const auto& p = s.relief[i].polygon;
    for (std::size_t k = 0, j = p.size() - 1; k < p.size(); j = k++) {
      const double ex = p[k].x - p[j].x, ey = p[k].y - p[j].y;
      const double len = std::hypot(ex, ey);
      const double nx = ey / len * kEdgeProbeM, ny = -ex / len * kEdgeProbeM;
      const auto pieces = static_cast<std::size_t>(std::max(1.0, std::ceil(len / kEdgePieceM)));
      std::optional<TerrainFeature> run;
      int run_outside = -2;
      const auto close = [&] {
        if (run) features_.push_back(*run);
        run.reset();
      };
      for (std::size_t q = 0; q < pieces; ++q) {
        const double t0 = static_cast<double>(q) / static_cast<double>(pieces);
        const double t1 = static_cast<double>(q + 1) / static_cast<double>(pieces);
        const double mx = p[j].x + 0.5 * (t0 + t1) * ex, my = p[j].y + 0.5 * (t0 + t1) * ey;
        const bool left_in = world.relief_at(mx - nx, my - ny) == static_cast<int>(i);
        const double ox = left_in ? mx + nx : mx - nx, oy = left_in ? my + ny : my - ny;
        const double ix = left_in ? mx - nx : mx + nx, iy = left_in ? my - ny : my + ny;
        const int outside = world.relief_at(ox, oy);
        // Not a step here: covered by later relief, reported by the later of two polygons
        // sharing it, part of a gap's rim, or within the normal gait's clearance.
        const double rise = world.relief_offset_m(ix, iy) - world.relief_offset_m(ox, oy);
        if (world.relief_at(ix, iy) != static_cast<int>(i) || outside > static_cast<int>(i) ||
            (outside >= 0 && relief_gap_[static_cast<std::size_t>(outside)] != 0) ||
            std::abs(rise) <= ability_.free_step_m) {
          close();
          continue;
        }
        if (run && outside != run_outside) close();
        if (!run) {
          run.emplace();
          run->kind = FeatureKind::step;
          run->relief = static_cast<int>(i);
          run->edge = static_cast<int>(j);
          run->a_m = {p[j].x + t0 * ex, p[j].y + t0 * ey};
          run_outside = outside;
        }
        run->b_m = {p[j].x + t1 * ex, p[j].y + t1 * ey};
        run->width_m = std::hypot(run->b_m.x - run->a_m.x, run->b_m.y - run->a_m.y);
        if (std::abs(rise) > std::abs(run->height_m)) run->height_m = rise;
      }
      close();
    }
  }
}

CellTruth GroundTruth::cell(double x_m, double y_m, double cell_m) const noexcept {
  const World& w = *world_;
  CellTruth t;
  double sum = 0.0;
  for (int j = 0; j < kMeanSamples; ++j) {
    for (int i = 0; i < kMeanSamples; ++i) {
      const double px = x_m + cell_m * ((i + 0.5) / kMeanSamples - 0.5);
      const double py = y_m + cell_m * ((j + 0.5) / kMeanSamples - 0.5);
      sum += w.surface_height_m(px, py);
    }
  }
  t.height_m = sum / (kMeanSamples * kMeanSamples);
  const double half = 0.5 * cell_m + ability_.foot_radius_m;
  t.min_height_m = std::numeric_limits<double>::infinity();
  t.max_height_m = -std::numeric_limits<double>::infinity();
  double rise = 0.0;  // of an obstacle above the ground under the foot
  bool in_gap = false;
  bool in_narrow = false;
  for (int j = 0; j < kFootSamples; ++j) {
    for (int i = 0; i < kFootSamples; ++i) {
      const double px = x_m + half * (2.0 * i / (kFootSamples - 1) - 1.0);
      const double py = y_m + half * (2.0 * j / (kFootSamples - 1) - 1.0);
      int ob = -1;
      const double h = w.surface_height_m(px, py, &ob);
      t.min_height_m = std::min(t.min_height_m, h);
      t.max_height_m = std::max(t.max_height_m, h);
      if (ob >= 0) rise = std::max(rise, h - w.ground_height_m(px, py));
      const int r = w.relief_at(px, py);
      if (r >= 0) {
        in_gap = in_gap || relief_gap_[static_cast<std::size_t>(r)] == 1;
        in_narrow = in_narrow || relief_gap_[static_cast<std::size_t>(r)] == 2;
      }
    }
  }
  t.step_m = std::max(t.max_height_m - t.min_height_m, rise);
  t.slope_rad = std::acos(std::clamp(w.ground_normal(x_m, y_m).z(), -1.0, 1.0));
  int ob = -1;
  (void)w.surface_height_m(x_m, y_m, &ob);
  t.obstacle = ob;
  t.relief = w.relief_at(x_m, y_m);
  t.material =
      ob >= 0 ? w.scene().obstacles[static_cast<std::size_t>(ob)].material : w.ground_material(x_m, y_m);
  const RobotAbility& a = ability_;
  if (in_gap) {
    t.negotiability = Negotiability::gap;
  } else if (t.step_m > a.max_step_m || t.slope_rad > a.max_slope_rad) {
    t.negotiability = Negotiability::obstacle;
  } else if (in_narrow || t.step_m > a.free_step_m || t.slope_rad > a.free_slope_rad) {
    t.negotiability = Negotiability::rough;
  } else {
    t.negotiability = Negotiability::free;
  }
  return t;
}

Status GroundTruth::grid(Vec2 corner_m, double cell_m, std::size_t nx, std::size_t ny,
                         std::span<CellTruth> out) const noexcept {
  if (out.size() != nx * ny || !(cell_m > 0.0)) return fail(Error::invalid_argument);
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      out[j * nx + i] = cell(corner_m.x + (static_cast<double>(i) + 0.5) * cell_m,
                             corner_m.y + (static_cast<double>(j) + 0.5) * cell_m, cell_m);
    }
  }
  return ok();
}

double GroundTruth::distance_m(const TerrainFeature& f, Vec2 p_m) const noexcept {
  if (f.kind == FeatureKind::step) return segment_distance(f.a_m, f.b_m, p_m);
  const auto& poly = world_->scene().relief[static_cast<std::size_t>(f.relief)].polygon;
  if (world_->relief_at(p_m.x, p_m.y) == f.relief) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0, j = poly.size() - 1; k < poly.size(); j = k++) {
    best = std::min(best, segment_distance(poly[j], poly[k], p_m));
  }
  return best;
}

}  // namespace footing::sim::world
