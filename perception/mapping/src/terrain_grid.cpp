#include "footing/mapping/terrain_grid.hpp"

#include <algorithm>
#include <cmath>

namespace footing::mapping {

TerrainGrid::TerrainGrid(const TerrainGridConfig& config) : config_(config) {
  config_.cells = std::max(config_.cells, 8);
  config_.cell_m = std::max(config_.cell_m, 0.005F);
  cells_.resize(static_cast<std::size_t>(config_.cells) * static_cast<std::size_t>(config_.cells));
}

void TerrainGrid::clear() noexcept {
  std::fill(cells_.begin(), cells_.end(), Cell{});
}

std::size_t TerrainGrid::index(std::int32_t cx, std::int32_t cy) const noexcept {
  const std::int32_t n = config_.cells;
  const auto mx = static_cast<std::size_t>(((cx % n) + n) % n);
  const auto my = static_cast<std::size_t>(((cy % n) + n) % n);
  return my * static_cast<std::size_t>(n) + mx;
}

void TerrainGrid::write(float x_m, float y_m, TerrainClass terrain, float confidence, Nanoseconds stamp_ns) noexcept {
  if (terrain == TerrainClass::unknown || !std::isfinite(x_m) || !std::isfinite(y_m)) return;
  const auto cx = static_cast<std::int32_t>(std::floor(x_m / config_.cell_m));
  const auto cy = static_cast<std::int32_t>(std::floor(y_m / config_.cell_m));
  Cell& c = cells_[index(cx, cy)];
  c = Cell{cx, cy, stamp_ns, std::clamp(confidence, 0.0F, 1.0F), terrain};
  ++writes_;
}

const TerrainGrid::Cell* TerrainGrid::find(std::int32_t cx, std::int32_t cy, Nanoseconds now_ns) const noexcept {
  const Cell& c = cells_[index(cx, cy)];
  if (c.cx != cx || c.cy != cy || c.terrain == TerrainClass::unknown) return nullptr;
  if (now_ns - c.stamp_ns > config_.max_age_ns) return nullptr;
  return &c;
}

TerrainClass TerrainGrid::read(float x_m, float y_m, Nanoseconds now_ns, float* confidence) const noexcept {
  const auto cx = static_cast<std::int32_t>(std::floor(x_m / config_.cell_m));
  const auto cy = static_cast<std::int32_t>(std::floor(y_m / config_.cell_m));
  const Cell* c = find(cx, cy, now_ns);
  if (confidence != nullptr) *confidence = c != nullptr ? c->confidence : 0.0F;
  return c != nullptr ? c->terrain : TerrainClass::unknown;
}

ZoneEstimate TerrainGrid::vote(const Eigen::Isometry3f& odom_from_robot, float x0, float x1, float y0, float y1,
                               Nanoseconds now_ns) const noexcept {
  // Sample the rectangle at cell spacing in the robot frame; each sample reads one cell.
  std::array<std::uint32_t, kTerrainClassCount> count{};
  std::array<float, kTerrainClassCount> conf{};
  std::uint32_t samples = 0;
  const float step = config_.cell_m;
  for (float x = x0 + step / 2; x < x1; x += step) {
    for (float y = y0 + step / 2; y < y1; y += step) {
      const Eigen::Vector3f p = odom_from_robot * Eigen::Vector3f(x, y, 0.0F);
      ++samples;
      float c = 0.0F;
      const TerrainClass t = read(p.x(), p.y(), now_ns, &c);
      if (t == TerrainClass::unknown) continue;
      ++count[static_cast<std::size_t>(t)];
      conf[static_cast<std::size_t>(t)] += c;
    }
  }
  ZoneEstimate z;
  std::uint32_t labelled = 0;
  std::size_t best = 0;
  for (std::size_t k = 1; k < kTerrainClassCount; ++k) {  // count[0] (unknown) stays 0
    labelled += count[k];
    if (count[k] > count[best]) best = k;  // ties keep the lower class
  }
  z.cells = labelled;
  if (best == 0 || count[best] == 0 || samples == 0) return z;
  z.terrain = static_cast<TerrainClass>(best);
  // Agreement among the labelled cells, times their mean confidence, times coverage.
  const float agreement = static_cast<float>(count[best]) / static_cast<float>(labelled);
  const float mean_conf = conf[best] / static_cast<float>(count[best]);
  const float coverage = std::min(1.0F, 2.0F * static_cast<float>(labelled) / static_cast<float>(samples));
  z.confidence = agreement * mean_conf * coverage;
  return z;
}

ZoneEstimates TerrainGrid::zones(const Eigen::Isometry3f& odom_from_robot, const ZoneLayout& layout,
                                 Nanoseconds now_ns) const noexcept {
  ZoneEstimates out;
  for (std::size_t b = 0; b < 3; ++b) {
    const float x0 = layout.hip_x_m + layout.band_edges_m[b];
    const float x1 = layout.hip_x_m + layout.band_edges_m[b + 1];
    out.zone[b][0] = vote(odom_from_robot, x0, x1, 0.0F, layout.half_width_m, now_ns);
    out.zone[b][1] = vote(odom_from_robot, x0, x1, -layout.half_width_m, 0.0F, now_ns);
  }
  return out;
}

ChangeEstimate TerrainGrid::next_change(const Eigen::Isometry3f& odom_from_robot, const ZoneLayout& layout,
                                        Nanoseconds now_ns) const noexcept {
  ChangeEstimate ch;
  const float w = layout.half_width_m / 2;  // a strip centred on the walking line
  const float s = layout.change_step_m;
  // The class under the front hips: the first labelled strip slice.
  float d = 0.0F;
  for (; d < layout.change_lookahead_m; d += s) {
    const ZoneEstimate z = vote(odom_from_robot, layout.hip_x_m + d, layout.hip_x_m + d + s, -w, w, now_ns);
    if (z.terrain != TerrainClass::unknown) {
      ch.current = z.terrain;
      ch.current_confidence = z.confidence;
      break;
    }
  }
  if (ch.current == TerrainClass::unknown) return ch;
  int run = 0;
  float run_start = 0.0F;
  TerrainClass run_class = TerrainClass::unknown;
  float run_conf = 0.0F;
  for (; d < layout.change_lookahead_m; d += s) {
    const ZoneEstimate z = vote(odom_from_robot, layout.hip_x_m + d, layout.hip_x_m + d + s, -w, w, now_ns);
    if (z.terrain == TerrainClass::unknown) continue;  // gaps in the map do not break a run
    if (z.terrain == ch.current) {
      run = 0;
      continue;
    }
    if (run == 0 || z.terrain != run_class) {
      run = 1;
      run_start = d;
      run_class = z.terrain;
      run_conf = z.confidence;
    } else {
      ++run;
      run_conf = std::min(run_conf, z.confidence);
    }
    if (run >= layout.change_confirm_cells) {
      ch.found = true;
      ch.distance_m = run_start;
      ch.next = run_class;
      ch.next_confidence = run_conf;
      return ch;
    }
  }
  return ch;
}

}  // namespace footing::mapping
