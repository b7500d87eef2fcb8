// See terrain_legend.hpp.
#include "footing/core/terrain_legend.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

#include "footing/core/bitmap_font.hpp"

namespace footing {
namespace {

constexpr Rgb8 kTitleBackground{32, 32, 32}, kTitleText{255, 255, 255};
constexpr Rgb8 kStripBackground{240, 240, 240}, kStripText{0, 0, 0};
constexpr std::array<double, 7> kScaleBarsM = {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0};

void fill(ImageRgb8& img, int x0, int y0, int x1, int y1, Rgb8 c) noexcept {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  }
}

struct ScaleBar {
  double metres = 0.0;
  int length_px = 0;
  std::array<char, 16> label{};
};

ScaleBar scale_bar(int width, double px_per_m) noexcept {
  ScaleBar bar;
  if (!(px_per_m > 0.0)) return bar;
  for (const double m : kScaleBarsM) {
    if (m * px_per_m <= width / 4.0) bar.metres = m;
  }
  if (bar.metres == 0.0) return bar;
  bar.length_px = static_cast<int>(bar.metres * px_per_m + 0.5);
  std::snprintf(bar.label.data(), bar.label.size(), "%g M", bar.metres);
  return bar;
}

// Lays the strip's entries out in rows (wrapping where a row is full), drawing them when
// `img` is given; returns the strip's height.
int layout_strip(int width, const LegendFrame& f, ImageRgb8* img, int top) noexcept {
  const int s = legend_text_scale(width), margin = 4 * s, box = kGlyphHeight * s, row_h = box + margin;
  int x = margin, y = top + margin;
  const auto place = [&](int entry_w) {
    if (x > margin && x + entry_w > width - margin) {
      x = margin;
      y += row_h;
    }
    const int at = x;
    x += entry_w + 3 * margin;
    return at;
  };
  const auto swatch = [&](Rgb8 c, std::string_view label) {
    const int at = place(box + 2 * s + text_width(label, s));
    if (img == nullptr) return;
    fill(*img, at, y, at + box, y + box, kStripText);  // a frame, so black and white swatches show
    fill(*img, at + 1, y + 1, at + box - 1, y + box - 1, c);
    draw_text(*img, at + box + 2 * s, y, label, kStripText, s);
  };
  for (const TerrainClass c : kMaterials) swatch(terrain_colour(c), to_string(c));
  swatch(f.unknown_colour, f.unknown_label);
  if (const ScaleBar bar = scale_bar(width, f.px_per_m); bar.length_px > 0) {
    const std::string_view label(bar.label.data(), std::strlen(bar.label.data()));
    const int at = place(bar.length_px + 2 * s + text_width(label, s));
    if (img != nullptr) {
      fill(*img, at, y + box / 2 - s, at + bar.length_px, y + box / 2 + s, kStripText);
      fill(*img, at, y, at + s, y + box, kStripText);
      fill(*img, at + bar.length_px - s, y, at + bar.length_px, y + box, kStripText);
      draw_text(*img, at + bar.length_px + 2 * s, y, label, kStripText, s);
    }
  }
  if (!f.note.empty()) {
    const int at = place(text_width(f.note, s));
    if (img != nullptr) draw_text(*img, at, y, f.note, kStripText, s);
  }
  return y + row_h - top;
}

}  // namespace

int legend_title_height(int width) noexcept {
  const int s = legend_text_scale(width);
  return kGlyphHeight * s + 8 * s;
}

int legend_strip_height(int width, const LegendFrame& frame) noexcept {
  return layout_strip(width, frame, nullptr, 0);
}

ImageRgb8 frame_terrain_picture(const ImageRgb8& picture, const LegendFrame& frame) {
  const int w = picture.width, title_h = legend_title_height(w), strip_h = legend_strip_height(w, frame);
  ImageRgb8 out;
  out.resize(w, title_h + picture.height + strip_h);
  out.stamp_ns = picture.stamp_ns;
  out.sequence = picture.sequence;
  fill(out, 0, 0, w, title_h, kTitleBackground);
  // A title too long for the picture at its scale is drawn at scale 1 (centred in the
  // same line) rather than cut off.
  const int s = legend_text_scale(w), ts = text_width(frame.title, s) <= w - 8 * s ? s : 1;
  draw_text(out, 4 * s, (title_h - kGlyphHeight * ts) / 2, frame.title, kTitleText, ts);
  for (int y = 0; y < picture.height; ++y) {
    std::copy_n(picture.row(y), static_cast<std::size_t>(w) * 3U, out.row(title_h + y));
  }
  fill(out, 0, title_h + picture.height, w, out.height, kStripBackground);
  layout_strip(w, frame, &out, title_h + picture.height);
  return out;
}

}  // namespace footing
