// A 5x7 bitmap font for the few words a picture written at run time needs (a title line,
// a legend, a scale bar's label): footingd's --overlay, the bench's quick-look pictures,
// footing-train's --plot. Our own dozen lines rather than a font library: such pictures
// are written where no plotting library runs (on the robot, from C++). Offline figures
// are drawn with matplotlib instead (bench/hil/tools/report_figures.py).
//
// Upper-case letters, digits and " .,:;-_()/%=+<>'"; lower case is drawn as upper case,
// anything else as a blank. Allocates nothing.
#pragma once

#include <string_view>

#include "footing/core/image.hpp"
#include "footing/core/terrain_palette.hpp"

namespace footing {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

// Pixels `text` takes at `scale` (each font pixel a scale x scale square): advance x
// characters, without the last column of spacing.
constexpr int text_width(std::string_view text, int scale = 1) noexcept {
  return text.empty() ? 0 : (static_cast<int>(text.size()) * kGlyphAdvance - 1) * scale;
}

// Draws `text` with its top-left corner at (x, y); pixels outside the image are skipped.
void draw_text(ImageRgb8& image, int x, int y, std::string_view text, Rgb8 colour, int scale = 1) noexcept;

// True when the font has a glyph for c (after upper-casing); others draw as blanks.
bool has_glyph(char c) noexcept;

}  // namespace footing
