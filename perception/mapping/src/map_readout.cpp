#include "footing/mapping/map_readout.hpp"

#include <algorithm>
#include <cmath>

namespace footing::mapping {

namespace {

// Calls f(x_robot, y_robot, cell) for samples at cell spacing over a robot-frame rectangle.
template <typename F>
void sample(const TerrainMap& map, const Eigen::Isometry3f& odom_from_robot, float x0, float x1, float y0,
            float y1, Nanoseconds now_ns, F&& f) {
  const float step = map.config().cell_m;
  for (float x = x0 + step / 2; x < x1; x += step) {
    for (float y = y0 + step / 2; y < y1; y += step) {
      const Eigen::Vector3f p = odom_from_robot * Eigen::Vector3f(x, y, 0.0F);
      f(x, y, map.at(p.x(), p.y(), now_ns));
    }
  }
}

bool known(const CellView& c, const TerrainMap& map) {
  const float s = map.config().max_sigma_m;
  return c.observed && c.variance_m2 <= s * s;
}

ShapeZone zone(const TerrainMap& map, const Eigen::Isometry3f& odom_from_robot, float x0, float x1, float y0,
               float y1, float reference_m, const MapReadoutConfig& cfg, Nanoseconds now_ns) {
  ShapeZone z;
  std::array<std::uint32_t, kNegotiabilityCount> neg{};
  std::array<std::uint32_t, kTerrainClassCount> cls{};
  std::array<float, kTerrainClassCount> prob{};
  // Plane fit z = a + b x + c y over the known cells (robot frame, metres).
  Eigen::Matrix3f a = Eigen::Matrix3f::Zero();
  Eigen::Vector3f rhs = Eigen::Vector3f::Zero();
  sample(map, odom_from_robot, x0, x1, y0, y1, now_ns, [&](float x, float y, const CellView& c) {
    ++z.cells;
    ++neg[static_cast<std::size_t>(c.negotiability)];
    if (c.terrain != TerrainClass::unknown) {
      const auto k = static_cast<std::size_t>(c.terrain);
      ++cls[k];
      prob[k] += c.probability[k - 1];
    }
    if (!known(c, map)) return;
    ++z.known_cells;
    const float dh = c.elevation_m - reference_m;
    z.step_up_m = std::max(z.step_up_m, dh);
    z.step_down_m = std::max(z.step_down_m, -dh);
    const Eigen::Vector3f v(1.0F, x, y);
    a += v * v.transpose();
    rhs += v * dh;
  });
  if (z.known_cells >= 3 && a.determinant() > 1e-9F) {
    const Eigen::Vector3f coef = a.ldlt().solve(rhs);
    z.slope_rad = std::atan(std::sqrt(coef[1] * coef[1] + coef[2] * coef[2]));
  }
  const auto min_cells = static_cast<std::uint32_t>(std::max(cfg.min_hazard_cells, 1));
  if (neg[static_cast<std::size_t>(Negotiability::gap)] >= min_cells) {
    z.negotiability = Negotiability::gap;
  } else if (neg[static_cast<std::size_t>(Negotiability::obstacle)] >= min_cells) {
    z.negotiability = Negotiability::obstacle;
  } else if (neg[static_cast<std::size_t>(Negotiability::rough)] >= min_cells) {
    z.negotiability = Negotiability::rough;
  } else if (z.cells > 0 &&
             static_cast<float>(z.cells - neg[0]) >= cfg.min_known_fraction * static_cast<float>(z.cells)) {
    z.negotiability = Negotiability::free;
  }  // else unknown: too little of the zone is known to call it free
  std::size_t best = 0;
  std::uint32_t labelled = 0;
  for (std::size_t k = 1; k < kTerrainClassCount; ++k) {
    labelled += cls[k];
    if (cls[k] > cls[best]) best = k;  // ties keep the lower class
  }
  if (best != 0 && cls[best] > 0) {
    z.terrain = static_cast<TerrainClass>(best);
    z.terrain_confidence = (static_cast<float>(cls[best]) / static_cast<float>(labelled)) *
                           (prob[best] / static_cast<float>(cls[best]));
  }
  return z;
}

}  // namespace

ShapeZones shape_zones(const TerrainMap& map, const Eigen::Isometry3f& odom_from_robot,
                       const ZoneLayout& layout, const MapReadoutConfig& config,
                       Nanoseconds now_ns) noexcept {
  ShapeZones out;
  float sum = 0.0F;
  std::uint32_t n = 0;
  sample(map, odom_from_robot, 0.0F, layout.hip_x_m, -layout.half_width_m, layout.half_width_m, now_ns,
         [&](float, float, const CellView& c) {
           if (!known(c, map)) return;
           sum += c.elevation_m;
           ++n;
         });
  out.reference_from_map = n > 0;
  out.reference_m = n > 0 ? sum / static_cast<float>(n) : odom_from_robot.translation().z();
  for (std::size_t b = 0; b < 3; ++b) {
    const float x0 = layout.hip_x_m + layout.band_edges_m[b];
    const float x1 = layout.hip_x_m + layout.band_edges_m[b + 1];
    out.zone[b][0] =
        zone(map, odom_from_robot, x0, x1, 0.0F, layout.half_width_m, out.reference_m, config, now_ns);
    out.zone[b][1] =
        zone(map, odom_from_robot, x0, x1, -layout.half_width_m, 0.0F, out.reference_m, config, now_ns);
  }
  return out;
}

HazardAhead nearest_hazard(const TerrainMap& map, const Eigen::Isometry3f& odom_from_robot,
                           const ZoneLayout& layout, const MapReadoutConfig& config) noexcept {
  HazardAhead h;
  const float s = std::max(layout.change_step_m, map.config().cell_m);
  const auto min_cells = static_cast<std::uint32_t>(std::max(config.min_hazard_cells, 1));
  for (float d = 0.0F; d < layout.change_lookahead_m; d += s) {
    std::uint32_t gaps = 0, obstacles = 0;
    sample(map, odom_from_robot, layout.hip_x_m + d, layout.hip_x_m + d + s, -layout.half_width_m,
           layout.half_width_m, 0, [&](float, float, const CellView& c) {
             if (c.negotiability == Negotiability::gap) ++gaps;
             if (c.negotiability == Negotiability::obstacle) ++obstacles;
           });
    if (gaps >= min_cells || obstacles >= min_cells) {
      h.found = true;
      h.distance_m = d;
      h.kind = gaps >= min_cells ? Negotiability::gap : Negotiability::obstacle;
      return h;
    }
  }
  return h;
}

}  // namespace footing::mapping
