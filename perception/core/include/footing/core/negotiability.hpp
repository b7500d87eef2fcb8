// How a legged robot can cross a patch of ground, judged from its shape (the terrain map's
// negotiability layer, perception/mapping). The numeric values are the wire values the
// CAN contract uses for shape (locomotion_if): never renumber.
//
// Unknown is never free: a cell nobody has measured, or measured too poorly, is unknown,
// and a gait selector must treat it as at least as bad as rough.
#pragma once

#include <cstdint>
#include <string_view>

namespace footing {

enum class Negotiability : std::uint8_t {
  unknown = 0,   // no (or too uncertain) height data
  free = 1,      // flat enough for the normal gait
  rough = 2,     // passable with care: a climbable step, a slope, uneven ground
  obstacle = 3,  // beyond the robot's ability: a step too high, a slope too steep
  gap = 4,       // a hole or drop the robot cannot step over or down into
};

inline constexpr std::size_t kNegotiabilityCount = 5;

constexpr std::string_view to_string(Negotiability n) noexcept {
  switch (n) {
    case Negotiability::unknown: return "unknown";
    case Negotiability::free: return "free";
    case Negotiability::rough: return "rough";
    case Negotiability::obstacle: return "obstacle";
    case Negotiability::gap: return "gap";
  }
  return "unknown";
}

// How bad a class is for a planner that must take the worst of several cells: gap and
// obstacle stop the robot, rough slows it, unknown ranks above free (never free).
constexpr int severity(Negotiability n) noexcept {
  switch (n) {
    case Negotiability::free: return 0;
    case Negotiability::unknown: return 1;
    case Negotiability::rough: return 2;
    case Negotiability::obstacle: return 3;
    case Negotiability::gap: return 4;
  }
  return 1;
}

}  // namespace footing
