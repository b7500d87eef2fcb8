// The one colour of each terrain class, for every picture of terrain labels Footing
// draws: footingd's --overlay, the bench report's images (labelled points over the
// camera image, the bird's-eye map) and footing-render --labels. The paper's Fig. 8
// colours: blue concrete, green grass, yellow sand, red metal; unknown (no label, the
// sky) is black. The table is in docs/architecture.md, "Terrain colours".
//
// Only pictures *of labels* use it. What the simulated camera shows (sim/world's
// material albedos, what the segmenter sees) is a rendering, not a palette.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "footing/core/image.hpp"
#include "footing/core/terrain_class.hpp"

namespace footing {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  friend constexpr bool operator==(const Rgb8&, const Rgb8&) = default;
};

// Indexed by TerrainClass's value.
inline constexpr std::array<Rgb8, kTerrainClassCount> kTerrainPalette = {{
    {0, 0, 0},       // unknown
    {30, 200, 40},   // grass
    {250, 220, 30},  // sand
    {40, 90, 255},   // concrete
    {230, 30, 30},   // metal
}};

constexpr Rgb8 terrain_colour(TerrainClass c) noexcept {
  const auto i = static_cast<std::size_t>(c);
  return i < kTerrainPalette.size() ? kTerrainPalette[i] : kTerrainPalette[0];
}

// The label view: each pixel the colour of its label (row-major, image.width x
// image.height labels). Returns false, drawing nothing, when the sizes differ.
inline bool paint_terrain_labels(std::span<const TerrainClass> labels, ImageRgb8& image) noexcept {
  const auto w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
  if (image.empty() || labels.size() != w * h) return false;
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const Rgb8 c = terrain_colour(labels[y * w + x]);
      std::uint8_t* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  }
  return true;
}

// The overlay: labels over a camera image, half-tinted so the picture stays readable;
// unknown pixels are darkened to a third, so what has no label stands out. Returns
// false, changing nothing, when the sizes differ.
inline bool tint_terrain_labels(std::span<const TerrainClass> labels, ImageRgb8& image) noexcept {
  const auto w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
  if (image.empty() || labels.size() != w * h) return false;
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const TerrainClass label = labels[y * w + x];
      std::uint8_t* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
      if (label == TerrainClass::unknown) {
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(p[k] / 3);
        continue;
      }
      const Rgb8 c = terrain_colour(label);
      p[0] = static_cast<std::uint8_t>((p[0] + c.r) / 2);
      p[1] = static_cast<std::uint8_t>((p[1] + c.g) / 2);
      p[2] = static_cast<std::uint8_t>((p[2] + c.b) / 2);
    }
  }
  return true;
}

}  // namespace footing
