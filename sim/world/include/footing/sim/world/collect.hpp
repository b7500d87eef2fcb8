// Collection mode: labelled laser readings of each material across ranges and incidence
// angles, as the paper collected 1-3 million readings per terrain with a UTM-30LX
// (docs/simulation.md, "Collection"). Every reading is a ray cast from a sensor placed
// above a large patch of one material, answered by the same return model World::scan
// uses; readings the sensor would report as an error code are dropped and counted.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string_view>

#include "footing/core/error.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/sim/world/scene.hpp"

namespace footing::sim::world {

enum class CollectGeometry : std::uint8_t {
  // The sensor at a height in [min_height_m, max_height_m] (never above the range), over
  // gently undulating ground: incidence follows the height as it does on the robot.
  ground,
  // Incidence uniform in [0, max_incidence_rad] whatever the range (sensor held anywhere).
  uniform,
};

struct CollectOptions {
  std::uint64_t per_material = 1'000'000;  // valid readings per material
  double min_range_m = 0.3;
  double max_range_m = 5.0;
  CollectGeometry geometry = CollectGeometry::ground;
  double min_height_m = 0.2;
  double max_height_m = 0.5;
  double max_incidence_rad = 1.48;  // uniform geometry only (85 degrees)
  std::uint64_t seed = 1;
};

// One labelled reading, as footing-train reads it (docs/file-formats.md).
struct Reading {
  float range_m = 0.0F;        // measured (noisy, mm resolution)
  float intensity = 0.0F;      // raw sensor units
  TerrainClass material = TerrainClass::unknown;
  float incidence_rad = 0.0F;  // true incidence of the beam on the surface
};

struct CollectStats {
  std::array<std::uint64_t, kTerrainClassCount> readings{};  // delivered
  std::array<std::uint64_t, kTerrainClassCount> dropped{};   // error codes (weak echo, ...)
};

// Calls `sink` for each reading: per_material readings of grass, then sand, concrete,
// metal. The laser model is the scene's. invalid_argument for a bad range or height
// interval. Deterministic for (laser model, options). O(total readings); allocates only
// a small single-material world per material.
Status collect_readings(const LaserModel& laser, const CollectOptions& options,
                        const std::function<void(const Reading&)>& sink, CollectStats* stats = nullptr);

inline constexpr std::string_view kReadingsCsvHeader = "range_m,intensity,material,incidence_rad";

// Formats one CSV line (no newline) into buf; returns the length. buf must hold 64 bytes.
std::size_t format_reading_csv(const Reading& r, char* buf) noexcept;

}  // namespace footing::sim::world
