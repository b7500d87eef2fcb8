// A picture of terrain labels framed for a reader: a title line above it and a legend
// strip below it (one swatch per class in the terrain palette's colours, unknown as the
// picture shows it, and a scale bar when the picture has one scale). For pictures C++
// writes at run time, where no plotting library runs: footingd's --overlay and the
// bench's quick-look pictures. Text is the 5x7 bitmap font (bitmap_font.hpp).
#pragma once

#include <string_view>

#include "footing/core/image.hpp"
#include "footing/core/terrain_palette.hpp"

namespace footing {

struct LegendFrame {
  std::string_view title;        // the line above the picture
  Rgb8 unknown_colour{0, 0, 0};  // how the picture shows a point or cell without a label
  std::string_view unknown_label = "no label";
  // Pixels per metre where the whole picture has one scale (a bird's-eye map): a scale bar
  // of 0.1, 0.2, 0.5, 1, 2, 5 or 10 m, the longest up to a quarter of the width. 0: none
  // (a camera image is a perspective view: its metres per pixel change with range).
  double px_per_m = 0.0;
  std::string_view note;  // after the legend, e.g. "perspective view: no scale"
};

// The font's scale for a picture `width` pixels wide: 2 from 480 px, else 1.
constexpr int legend_text_scale(int width) noexcept {
  return width >= 480 ? 2 : 1;
}
// Rows the title line adds above a picture `width` wide.
int legend_title_height(int width) noexcept;
// Rows the legend strip adds below it (more than one line of entries where they do not fit).
int legend_strip_height(int width, const LegendFrame& frame) noexcept;

// The picture (copied, unchanged) between its title line and its legend strip: as wide as
// the picture, legend_title_height() + picture.height + legend_strip_height() high.
// Allocates the new image (not for the real-time loop).
ImageRgb8 frame_terrain_picture(const ImageRgb8& picture, const LegendFrame& frame);

}  // namespace footing
