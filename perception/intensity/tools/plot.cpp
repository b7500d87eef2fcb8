// Drawing is by hand on purpose: a few lines, rectangles and core's 5x7 bitmap font are
// all a curve plot needs, and they keep the tool free of a plotting dependency. The same
// figure from the --summary CSV, drawn with matplotlib: bench/hil/tools/report_figures.py
// --curves. A material named for a terrain class (or mapped to one) takes the terrain
// palette's colour, as in every other picture of classes.
#include "plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>

#include "footing/core/bitmap_font.hpp"
#include "footing/core/terrain_palette.hpp"

namespace footing::intensity::tools {
namespace {

struct Rgb {
  std::uint8_t r, g, b;
};

constexpr Rgb kPalette[] = {{0, 140, 0}, {200, 150, 0}, {90, 90, 90},  {0, 90, 200},
                            {200, 0, 0}, {140, 0, 160}, {0, 160, 160}, {120, 70, 20}};

class Canvas {
 public:
  explicit Canvas(ImageRgb8& img) : img_(img) {}
  void set(int x, int y, Rgb c, double alpha = 1.0) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    std::uint8_t* p = img_.pixel(x, y);
    const auto mix = [alpha](std::uint8_t a, std::uint8_t b) {
      return static_cast<std::uint8_t>(
          std::lround(static_cast<double>(a) * (1.0 - alpha) + static_cast<double>(b) * alpha));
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
  // Text at scale 2 (10x14 pixels a glyph, 12 pixels advance): core's bitmap font.
  void text(int x, int y, std::string_view s, Rgb c) { draw_text(img_, x, y, s, Rgb8{c.r, c.g, c.b}, 2); }
  static int text_width(std::string_view s) { return footing::text_width(s, 2); }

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
  const int left = 90, right = width - 190, top = 64, bottom = height - 60;
  const auto colour_of = [&](std::size_t i) {
    const TerrainClass t = model.materials[i].terrain;
    if (t == TerrainClass::unknown) return kPalette[i % std::size(kPalette)];
    const Rgb8 p = terrain_colour(t);
    return Rgb{p.r, p.g, p.b};
  };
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
  const auto px = [&](double x) {
    return left + static_cast<int>(std::lround((x - x_lo) / (x_hi - x_lo) * (right - left)));
  };
  const auto py = [&](double y) {
    return bottom - static_cast<int>(std::lround((y - y_lo) / (y_hi - y_lo) * (bottom - top)));
  };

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
    const Rgb c = colour_of(i);
    for (std::uint32_t b = 0; b < m.bins.size(); ++b) {
      if (!m.bins[b].valid) continue;
      cv.rect(px(model.bin_lo_m(b)), py(m.bins[b].mean + m.bins[b].stddev), px(model.bin_lo_m(b + 1)) - 1,
              py(m.bins[b].mean - m.bins[b].stddev), c, 0.18);
    }
  }
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const MaterialModel& m = model.materials[i];
    const Rgb c = colour_of(i);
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
  cv.text(left - 60, 10, "FIG. 2: MEAN INTENSITY AGAINST RANGE PER MATERIAL", black);
  cv.text(left - 60, top - 26, "INTENSITY (RAW UNITS), MEAN AND 1 SD BAND", black);
  return img;
}

}  // namespace footing::intensity::tools
