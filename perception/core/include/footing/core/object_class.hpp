// Issue 19 (seed 003, chapter 6): the classes of the objects beside a legged robot's path.
// Shared by the simulated world's truth, the object classifier, its model file and the
// trainer's CSV (the class column holds to_string()). Never renumber: model files and, later,
// the CAN obstacle message store the number.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace footing {

enum class ObjectClass : std::uint8_t {
  unknown = 0,  // no object (ground, nothing hit) or not classified
  post = 1,     // bollard, lamp post, sign post: thin, tall, hard
  trunk = 2,    // tree trunk: thicker, bark
  bush = 3,     // bush or hedge: soft, porous
  bench = 4,    // park bench: a seat on legs, often a backrest
  wall = 5,     // wall or fence: long, thin in one direction
  rock = 6,     // rock or boulder on the ground
};

inline constexpr std::size_t kObjectClassCount = 7;  // unknown included

inline constexpr std::array<ObjectClass, 6> kObjectClasses = {
    ObjectClass::post, ObjectClass::trunk, ObjectClass::bush,
    ObjectClass::bench, ObjectClass::wall, ObjectClass::rock};

constexpr std::string_view to_string(ObjectClass c) noexcept {
  switch (c) {
    case ObjectClass::unknown: return "unknown";
    case ObjectClass::post: return "post";
    case ObjectClass::trunk: return "trunk";
    case ObjectClass::bush: return "bush";
    case ObjectClass::bench: return "bench";
    case ObjectClass::wall: return "wall";
    case ObjectClass::rock: return "rock";
  }
  return "unknown";
}

// Parses a lower-case class name; nullopt for anything else.
constexpr std::optional<ObjectClass> object_class_from_string(std::string_view s) noexcept {
  for (std::uint8_t i = 0; i < kObjectClassCount; ++i) {
    const auto c = static_cast<ObjectClass>(i);
    if (to_string(c) == s) return c;
  }
  return std::nullopt;
}

}  // namespace footing
