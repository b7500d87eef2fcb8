// Drawing is by hand on purpose: a few lines, rectangles and a 5x7 bitmap font are all a
// curve plot needs, and they keep the tool free of a plotting dependency.
#include "plot.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>

namespace footing::intensity::tools {
namespace {

struct Rgb {
  std::uint8_t r, g, b;
};

// 5x7 glyphs, one byte per row, bit 4 is the leftmost pixel.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}}, {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
};

constexpr Rgb kPalette[] = {{0, 140, 0},   {200, 150, 0}, {90, 90, 90},  {0, 90, 200},
                            {200, 0, 0},   {140, 0, 160}, {0, 160, 160}, {120, 70, 20}};

class Canvas {
 public:
  explicit Canvas(ImageRgb8& img) : img_(img) {}
  void set(int x, int y, Rgb c, double alpha = 1.0) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    std::uint8_t* p = img_.pixel(x, y);
    const auto mix = [alpha](std::uint8_t a, std::uint8_t b) {
      return static_cast<std::uint8_t>(std::lround(static_cast<double>(a) * (1.0 - alpha) + static_cast<double>(b) * alpha));
    };
    p[0] = mix(p[0], c.r);
    p[1] = mix(p[1], c.g);
    p[2] = mix(p[2], c.b);
  }
  void rect(int x0, int y0, int x1, int y1, Rgb c, double alpha = 1.0) {
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y) {
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) set(x, y, c, alpha);
    }
  }
  void line(int x0, int y0, int x1, int y1, Rgb c, int thick = 1) {
    const int steps = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1});
    for (int i = 0; i <= steps; ++i) {
      const int x = x0 + (x1 - x0) * i / steps;
      const int y = y0 + (y1 - y0) * i / steps;
      rect(x - thick / 2, y - thick / 2, x + (thick - 1) / 2, y + (thick - 1) / 2, c);
    }
  }
  // Text at scale 2 (10x14 pixels a glyph, 12 pixels advance); unknown characters are blank.
  void text(int x, int y, std::string_view s, Rgb c) {
    constexpr int kScale = 2;
    for (const char raw : s) {
      const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(raw)));
      for (const Glyph& g : kFont) {
        if (g.c != ch) continue;
        for (int row = 0; row < 7; ++row) {
          for (int col = 0; col < 5; ++col) {
            if (((static_cast<unsigned>(g.rows[static_cast<std::size_t>(row)]) >> static_cast<unsigned>(4 - col)) & 1U) != 0U) {
              rect(x + col * kScale, y + row * kScale, x + col * kScale + kScale - 1, y + row * kScale + kScale - 1, c);
            }
          }
        }
      }
      x += 6 * kScale;
    }
  }
  static int text_width(std::string_view s) { return static_cast<int>(s.size()) * 12; }

 private:
  ImageRgb8& img_;
};

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks.
double nice_step(double span, int target) {
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string label(double v, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

ImageRgb8 plot_curves(const IntensityModel& model, int width, int height) {
  ImageRgb8 img;
  img.resize(width, height);
  std::fill(img.data.begin(), img.data.end(), std::uint8_t{255});
  Canvas cv(img);

  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const MaterialModel& m : model.materials) {
    for (std::uint32_t b = 0; b < m.bins.size(); ++b) {
      if (!m.bins[b].valid) continue;
      x_lo = std::min(x_lo, model.bin_lo_m(b));
      x_hi = std::max(x_hi, model.bin_lo_m(b + 1));
      y_lo = std::min(y_lo, m.bins[b].mean - m.bins[b].stddev);
      y_hi = std::max(y_hi, m.bins[b].mean + m.bins[b].stddev);
    }
  }
  const int left = 90, right = width - 190, top = 40, bottom = height - 60;
  const Rgb black{0, 0, 0}, grey{225, 225, 225};
  if (!(x_hi > x_lo) || !(y_hi > y_lo)) {
    cv.text(left, top, "NO VALID BINS", black);
    return img;
  }
  const double xs = nice_step(x_hi - x_lo, 8), ys = nice_step(y_hi - y_lo, 6);
  x_lo = std::floor(x_lo / xs) * xs;
  x_hi = std::ceil(x_hi / xs) * xs;
  y_lo = std::floor(y_lo / ys) * ys;
  y_hi = std::ceil(y_hi / ys) * ys;
  const auto px = [&](double x) { return left + static_cast<int>(std::lround((x - x_lo) / (x_hi - x_lo) * (right - left))); };
  const auto py = [&](double y) { return bottom - static_cast<int>(std::lround((y - y_lo) / (y_hi - y_lo) * (bottom - top))); };

  // Grid and ticks.
  for (double x = x_lo; x <= x_hi + xs * 1e-6; x += xs) {
    cv.line(px(x), top, px(x), bottom, grey);
    cv.line(px(x), bottom, px(x), bottom + 6, black);
    const std::string s = label(x, xs);
    cv.text(px(x) - Canvas::text_width(s) / 2, bottom + 10, s, black);
  }
  for (double y = y_lo; y <= y_hi + ys * 1e-6; y += ys) {
    cv.line(left, py(y), right, py(y), grey);
    cv.line(left - 6, py(y), left, py(y), black);
    const std::string s = label(y, ys);
    cv.text(left - 10 - Canvas::text_width(s), py(y) - 7, s, black);
  }

  // Bands first, then the mean curves on top of every band.
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const MaterialModel& m = model.materials[i];
    const Rgb c = kPalette[i % std::size(kPalette)];
    for (std::uint32_t b = 0; b < m.bins.size(); ++b) {
      if (!m.bins[b].valid) continue;
      cv.rect(px(model.bin_lo_m(b)), py(m.bins[b].mean + m.bins[b].stddev), px(model.bin_lo_m(b + 1)) - 1,
              py(m.bins[b].mean - m.bins[b].stddev), c, 0.18);
    }
  }
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const MaterialModel& m = model.materials[i];
    const Rgb c = kPalette[i % std::size(kPalette)];
    int last_x = -1, last_y = -1;
    for (std::uint32_t b = 0; b < m.bins.size(); ++b) {
      if (!m.bins[b].valid) {
        last_x = -1;
        continue;
      }
      const int x = px(model.bin_lo_m(b) + 0.5 * model.bin_m), y = py(m.bins[b].mean);
      if (last_x >= 0) cv.line(last_x, last_y, x, y, c, 2);
      last_x = x;
      last_y = y;
    }
    const int ly = top + 10 + static_cast<int>(i) * 24;
    cv.rect(right + 20, ly, right + 40, ly + 13, c);
    cv.text(right + 48, ly, m.name, black);
  }

  // Axes and titles.
  cv.line(left, top, left, bottom, black, 2);
  cv.line(left, bottom, right, bottom, black, 2);
  cv.text((left + right) / 2 - Canvas::text_width("RANGE (M)") / 2, bottom + 34, "RANGE (M)", black);
  cv.text(left - 60, top - 30, "MEAN INTENSITY (1 SD BAND)", black);
  return img;
}

}  // namespace footing::intensity::tools
