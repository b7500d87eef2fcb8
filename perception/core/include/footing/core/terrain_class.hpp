// The terrain classes Footing reports. The numeric values are the wire values of the
// CAN contract (locomotion_if/footing.dbc, value table TerrainClass): never renumber.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace footing {

enum class TerrainClass : std::uint8_t {
  unknown = 0,
  grass = 1,
  sand = 2,
  concrete = 3,
  metal = 4,
};

inline constexpr std::size_t kTerrainClassCount = 5;

inline constexpr std::array<TerrainClass, 4> kMaterials = {
    TerrainClass::grass, TerrainClass::sand, TerrainClass::concrete, TerrainClass::metal};

constexpr std::string_view to_string(TerrainClass c) noexcept {
  switch (c) {
    case TerrainClass::unknown: return "unknown";
    case TerrainClass::grass: return "grass";
    case TerrainClass::sand: return "sand";
    case TerrainClass::concrete: return "concrete";
    case TerrainClass::metal: return "metal";
  }
  return "unknown";
}

// Parses a lower-case class name; nullopt for anything else.
constexpr std::optional<TerrainClass> terrain_class_from_string(std::string_view s) noexcept {
  for (std::uint8_t i = 0; i < kTerrainClassCount; ++i) {
    const auto c = static_cast<TerrainClass>(i);
    if (to_string(c) == s) return c;
  }
  return std::nullopt;
}

}  // namespace footing
