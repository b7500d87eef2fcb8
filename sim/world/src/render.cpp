// The camera's view: per-material procedural textures, sun and shade, plumb_bob lens,
// sensor noise. Colours are computed in linear light and encoded with a 2.2 gamma.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "footing/sim/world/world.hpp"
#include "noise.hpp"

namespace footing::sim::world {
namespace {

using detail::fbm;
using detail::value_noise;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Eigen::Vector3d mix(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) noexcept {
  return a + (b - a) * std::clamp(t, 0.0, 1.0);
}

// A dark line of width w_m every period_m along x and y (sidewalk joints), averaged over
// the pixel footprint so it fades instead of aliasing at a distance.
double joints(double x, double y, double period_m, double w_m, double footprint_m) noexcept {
  auto line = [&](double v) {
    const double d = std::abs(v / period_m - std::round(v / period_m)) * period_m;  // to the nearest joint
    const double half = 0.5 * std::max(w_m, footprint_m);
    return d < half ? std::min(1.0, w_m / std::max(w_m, footprint_m)) : 0.0;
  };
  return std::max(line(x), line(y));
}

struct GammaLut {
  std::array<std::uint8_t, 4097> v{};
  GammaLut() {
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(static_cast<double>(i) / 4096.0, 1.0 / 2.2)));
  }
};

}  // namespace

Eigen::Vector3d World::albedo(TerrainClass material, double x, double y, double fp) const noexcept {
  const std::uint64_t seed = scene_.seed * 0x100000001B3ULL;
  switch (material) {
    case TerrainClass::grass: {
      // Lush and dry patches (metres), clumps (decimetres), blades and the shadows between
      // them (centimetres), bright tips; soil shows through here and there.
      const Eigen::Vector3d lush(0.050, 0.15, 0.028);
      const Eigen::Vector3d dry(0.16, 0.16, 0.050);
      const double patchiness = 0.5 + 0.5 * fbm(x, y, seed + 11, 0.4, 3, fp);
      Eigen::Vector3d c = mix(lush, dry, patchiness * patchiness * 0.9);
      const double clumps = fbm(x, y, seed + 12, 5.0, 2, fp);
      const double blades = fbm(x, y, seed + 13, 45.0, 3, fp);
      c *= 1.0 + 0.25 * clumps + 0.55 * blades;
      const double tips = std::clamp(fbm(x, y, seed + 15, 90.0, 2, fp) * 2.0 - 0.6, 0.0, 1.0);
      c = mix(c, Eigen::Vector3d(0.20, 0.26, 0.09), 0.5 * tips);
      const double soil = std::clamp((value_noise(x * 2.5, y * 2.5, seed + 14) - 0.86) * 8.0, 0.0, 1.0);
      return mix(c, Eigen::Vector3d(0.09, 0.065, 0.04), soil);
    }
    case TerrainClass::sand: {
      const Eigen::Vector3d base(0.42, 0.34, 0.21);
      const double tone = fbm(x, y, seed + 21, 0.6, 3, fp);
      Eigen::Vector3d c = base * (1.0 + 0.12 * tone);
      const double warp = fbm(x, y, seed + 22, 1.0, 2, fp);
      const double ripple_visible = std::clamp(2.0 - 4.0 * fp * 1.6, 0.0, 1.0);  // 10 cm ripples
      c *= 1.0 + 0.08 * ripple_visible * std::sin(kTwoPi * (x * 6.0 + y * 2.5 + 2.0 * warp));
      c *= 1.0 + 0.10 * fbm(x, y, seed + 23, 60.0, 2, fp);  // grains
      return c;
    }
    case TerrainClass::concrete: {
      const Eigen::Vector3d base(0.30, 0.30, 0.285);
      Eigen::Vector3d c = base * (1.0 + 0.10 * fbm(x, y, seed + 31, 0.8, 3, fp));  // stains
      c *= 1.0 + 0.12 * fbm(x, y, seed + 32, 50.0, 3, fp);                         // aggregate
      c *= 1.0 - 0.5 * joints(x, y, 1.2, 0.012, fp);
      return c;
    }
    case TerrainClass::metal: {
      // Cast iron: dark, with rust, and a raised diamond pattern 5 cm apart.
      const Eigen::Vector3d iron(0.085, 0.085, 0.095);
      const Eigen::Vector3d rust(0.20, 0.095, 0.045);
      Eigen::Vector3d c = mix(iron, rust, 0.5 + 0.6 * fbm(x, y, seed + 41, 3.0, 3, fp));
      const double u = (x + y) / 0.05;
      const double v = (x - y) / 0.05;
      const double diamond = std::abs(u - std::round(u)) + std::abs(v - std::round(v));  // 0 centre .. 1 edge
      const double visible = std::clamp(2.0 - 4.0 * fp / 0.05, 0.0, 1.0);
      c *= 1.0 + visible * (diamond < 0.45 ? 0.35 : -0.10);
      return c;
    }
    case TerrainClass::unknown: break;
  }
  return {0.2, 0.2, 0.2};
}

Eigen::Vector3d World::albedo(Surface surface, double x, double y, double fp) const noexcept {
  // Issue 15's surfaces (ours). On vertical faces x is the horizontal and y 1.7 x the
  // height (render_rows); vegetation volumes pass (x + y, height) as well.
  const std::uint64_t seed = scene_.seed * 0x100000001B3ULL + 0x15ULL;
  switch (surface) {
    case Surface::stone: {
      // Weathered grey-beige stone, lichen patches, grain.
      Eigen::Vector3d c(0.33, 0.31, 0.27);
      c *= 1.0 + 0.18 * fbm(x, y, seed + 61, 3.0, 3, fp);
      const double lichen = std::clamp((value_noise(x * 6.0, y * 6.0, seed + 62) - 0.75) * 5.0, 0.0, 1.0);
      c = mix(c, Eigen::Vector3d(0.30, 0.32, 0.16), 0.6 * lichen);
      return c * (1.0 + 0.10 * fbm(x, y, seed + 63, 60.0, 2, fp));
    }
    case Surface::bark: {
      // Dark brown with vertical furrows (fine across, long along the trunk).
      Eigen::Vector3d c(0.13, 0.09, 0.06);
      const double furrows = fbm(x * 4.0, y * 0.25, seed + 71, 8.0, 3, fp);
      c *= 1.0 + 0.45 * furrows;
      const double moss = std::clamp((value_noise(x * 2.0, y * 1.0, seed + 72) - 0.7) * 4.0, 0.0, 1.0);
      return mix(c, Eigen::Vector3d(0.10, 0.15, 0.05), 0.5 * moss);
    }
    case Surface::wood: {
      // Weathered timber: grey-brown, grain along the height.
      Eigen::Vector3d c(0.30, 0.24, 0.17);
      c *= 1.0 + 0.20 * fbm(x * 3.0, y * 0.3, seed + 81, 20.0, 3, fp);
      return c * (1.0 + 0.08 * fbm(x, y, seed + 82, 2.0, 2, fp));
    }
    case Surface::masonry: {
      // Brick courses 7.5 cm high, 22.5 cm long, with mortar joints.
      Eigen::Vector3d c(0.36, 0.17, 0.11);
      c *= 1.0 + 0.15 * fbm(x, y, seed + 91, 4.0, 3, fp);
      const double h = y / 1.7;  // the height
      const double course = std::floor(h / 0.075);
      const double u = x / 0.225 + 0.5 * std::fmod(std::abs(course), 2.0);
      const double visible = std::clamp(2.0 - 4.0 * fp / 0.075, 0.0, 1.0);
      const double joint = (std::abs(h / 0.075 - std::round(h / 0.075)) < 0.08 ||
                            std::abs(u - std::round(u)) < 0.03)
                               ? 1.0
                               : 0.0;
      return mix(c, Eigen::Vector3d(0.45, 0.43, 0.40), visible * joint);
    }
    case Surface::painted: {
      // Dark green paint, chipped here and there to rust.
      const Eigen::Vector3d paint(0.05, 0.12, 0.07);
      const double chips = std::clamp((value_noise(x * 15.0, y * 15.0, seed + 101) - 0.85) * 8.0, 0.0, 1.0);
      return mix(paint, Eigen::Vector3d(0.20, 0.10, 0.05), chips);
    }
    case Surface::leaves: {
      // Leaves a few centimetres across, dark and light greens, brown twigs between them.
      const Eigen::Vector3d dark(0.035, 0.09, 0.025);
      const Eigen::Vector3d light(0.09, 0.19, 0.05);
      Eigen::Vector3d c = mix(dark, light, 0.5 + 0.5 * fbm(x, y, seed + 111, 12.0, 3, fp));
      const double twigs = std::clamp((value_noise(x * 25.0, y * 25.0, seed + 112) - 0.82) * 6.0, 0.0, 1.0);
      return mix(c, Eigen::Vector3d(0.14, 0.09, 0.05), twigs);
    }
    case Surface::stems: {
      // Tall grass: green blades and straw-brown dry stems, streaks along the height.
      const Eigen::Vector3d green(0.06, 0.15, 0.035);
      const Eigen::Vector3d straw(0.24, 0.20, 0.09);
      const double dry = 0.5 + 0.5 * fbm(x, y * 0.2, seed + 121, 0.8, 2, fp);
      const double blades = fbm(x * 4.0, y * 0.3, seed + 122, 12.0, 3, fp);
      Eigen::Vector3d c = mix(green, straw, dry * dry + 0.3 * blades);
      return c * (1.0 + 0.4 * blades);
    }
    case Surface::none: break;
  }
  return {0.2, 0.2, 0.2};
}

double World::irradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Nanoseconds t_ns) const noexcept {
  const Lighting& l = scene_.lighting;
  double direct = l.sun_intensity * std::max(0.0, n.dot(sun_dir_));
  if (l.cloud_period_s > 0.0) {
    const double t = static_cast<double>(t_ns) * 1e-9;
    direct *= 1.0 - l.cloud_depth * 0.5 * (1.0 - std::cos(kTwoPi * t / l.cloud_period_s));
  }
  if (direct > 0.0) {
    double shade = 0.0;
    const double r = scene_.ground.edge_roughness_m;
    const double qx = p.x() + r * (2.0 * value_noise(p.x() * 3.0, p.y() * 3.0, scene_.seed ^ 0x5AD1ULL) - 1.0);
    const double qy = p.y() + r * (2.0 * value_noise(p.x() * 3.0, p.y() * 3.0, scene_.seed ^ 0x5AD2ULL) - 1.0);
    for (std::size_t i = 0; i < l.shade.size(); ++i) {
      const auto& b = shade_bounds_[i];
      if (qx < b.min_x || qx > b.max_x || qy < b.min_y || qy > b.max_y) continue;
      // Even-odd test, as for patches.
      bool in = false;
      const auto& poly = l.shade[i].polygon;
      for (std::size_t a = 0, c = poly.size() - 1; a < poly.size(); c = a++) {
        if ((poly[a].y > qy) != (poly[c].y > qy) &&
            qx < (poly[c].x - poly[a].x) * (qy - poly[a].y) / (poly[c].y - poly[a].y) + poly[a].x)
          in = !in;
      }
      if (in) shade = std::max(shade, l.shade[i].strength);
    }
    direct *= 1.0 - shade;
  }
  if (direct > 0.0) {
    const Eigen::Vector3d o = p + 1e-4 * n;
    for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
      if (cast_obstacle(i, o, sun_dir_, 50.0)) {
        direct = 0.0;
        break;
      }
    }
  }
  return l.ambient + direct;
}

void World::render(Nanoseconds t_ns, ImageRgb8& image, LabelImage* labels, unsigned threads) const {
  const CameraMount& cam = scene_.sensor.camera;
  if (image.width != cam.width_px || image.height != cam.height_px) image.resize(cam.width_px, cam.height_px);
  if (labels != nullptr && (labels->width != cam.width_px || labels->height != cam.height_px))
    labels->resize(cam.width_px, cam.height_px);
  image.stamp_ns = t_ns;
  const int bands = static_cast<int>(std::clamp(threads, 1U, 64U));
  if (bands == 1) {
    render_rows(t_ns, image, labels, 0, cam.height_px);
    return;
  }
  // Bands of rows, one thread each; every pixel's noise depends only on its index, so the
  // image is the same whatever the number of threads.
  std::vector<std::thread> workers;
  for (int b = 1; b < bands; ++b) {
    workers.emplace_back([&, b] {
      render_rows(t_ns, image, labels, cam.height_px * b / bands, cam.height_px * (b + 1) / bands);
    });
  }
  render_rows(t_ns, image, labels, 0, cam.height_px / bands);
  for (auto& w : workers) w.join();
}

void World::render_rows(Nanoseconds t_ns, ImageRgb8& image, LabelImage* labels, int row_begin, int row_end) const {
  static const GammaLut lut;
  const CameraMount& cam = scene_.sensor.camera;
  const Eigen::Isometry3d pose = camera_pose(t_ns);
  const Eigen::Matrix3d rot = pose.linear();
  const Eigen::Vector3d origin = pose.translation();
  const Lighting& l = scene_.lighting;
  const double exposure = l.exposure;
  // Sensor noise: one hash per channel gives four 16-bit uniforms whose sum (Irwin-Hall,
  // n = 4) is close to normal; a Box-Muller normal per channel would cost a third of
  // the frame.
  const std::uint64_t frame_key = mix64(scene_.seed ^ mix64(static_cast<std::uint64_t>(t_ns)) ^ 0xCA3E7AULL);
  std::uint64_t noise_index = 0;  // 3 x pixel index + channel
  auto pixel_noise = [&]() {
    const std::uint64_t h = mix64(frame_key + noise_index++);
    const double sum = static_cast<double>((h & 0xFFFFU) + ((h >> 16U) & 0xFFFFU) + ((h >> 32U) & 0xFFFFU) + (h >> 48U));
    return (sum / 65536.0 - 2.0) * 1.7320508075688772;  // mean 0, sigma 1
  };
  const Eigen::Vector3d sky_zenith(0.25, 0.40, 0.75);
  const Eigen::Vector3d sky_horizon(0.70, 0.75, 0.82);
  auto encode = [&](double linear) {
    double v = lut.v[static_cast<std::size_t>(std::clamp(linear, 0.0, 1.0) * 4096.0)];
    if (cam.noise_sigma > 0.0) v += cam.noise_sigma * pixel_noise();
    return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  };
  for (int v = row_begin; v < row_end; ++v) {
    std::uint8_t* row = image.row(v);
    for (int u = 0; u < cam.width_px; ++u) {
      const std::size_t idx =
          static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width_px) + static_cast<std::size_t>(u);
      noise_index = 3U * idx;
      const Eigen::Vector3d dir = rot * pixel_rays_[idx].cast<double>();
      const auto hit = cast(origin, dir, 60.0);
      Eigen::Vector3d colour;
      TerrainClass label = TerrainClass::unknown;
      if (hit) {
        const double cos_i = std::max(std::cos(hit->incidence_rad), 0.03);
        const double footprint = hit->range_m / cam.fx / cos_i;
        const Eigen::Vector3d& p = hit->point;
        // Vertical faces of obstacles take their texture from (horizontal, vertical).
        const bool vertical = std::abs(hit->normal.z()) < 0.5;
        const double tx = vertical ? p.x() + p.y() : p.x();
        const double ty = vertical ? p.z() * 1.7 : p.y();
        const Eigen::Vector3d base = hit->surface == Surface::none ? albedo(hit->material, tx, ty, footprint)
                                                                   : albedo(hit->surface, tx, ty, footprint);
        colour = base * irradiance(p, hit->normal, t_ns);
        // Haze: distant ground fades toward the horizon colour.
        colour = mix(colour, sky_horizon * 0.9, 1.0 - std::exp(-hit->range_m / 80.0));
        label = hit->material;
      } else {
        const double up = std::clamp(dir.z(), 0.0, 1.0);
        colour = mix(sky_horizon, sky_zenith, std::sqrt(up)) * (0.6 + 0.4 * (l.ambient + l.sun_intensity));
      }
      if (!scene_.vegetation.empty()) {
        // Issue 15: vegetation in front of the surface, as a medium: it covers the pixel by
        // 1 - transmittance (Beer-Lambert over every volume crossed), seen at the nearest
        // volume's mean depth of first contact, lit from above; the label follows whichever
        // covers more than half the pixel.
        const double reach = hit ? hit->range_m : 60.0;
        double tau = 0.0;
        double nearest = std::numeric_limits<double>::infinity();
        int which = -1;
        for (std::size_t j = 0; j < scene_.vegetation.size(); ++j) {
          const auto sp = vegetation_span(j, origin, dir, reach);
          if (!sp) continue;
          const double mu = scene_.vegetation[j].density_per_m;
          const double len = sp->exit_m - sp->enter_m;
          tau += mu * len;
          // The mean depth of first contact, given contact within the span.
          const double e = std::exp(-mu * len);
          const double depth = e < 1.0 ? 1.0 / mu - len * e / (1.0 - e) : 0.5 * len;
          if (sp->enter_m + depth < nearest) {
            nearest = sp->enter_m + depth;
            which = static_cast<int>(j);
          }
        }
        if (which >= 0) {
          const Vegetation& veg = scene_.vegetation[static_cast<std::size_t>(which)];
          const double alpha = 1.0 - std::exp(-tau);
          const Eigen::Vector3d q = origin + nearest * dir;
          const double footprint = nearest / cam.fx;
          Eigen::Vector3d c =
              albedo(veg.surface, q.x() + q.y(), 1.7 * (q.z() - ground_height_m(q.x(), q.y())), footprint) *
              irradiance(q, Eigen::Vector3d::UnitZ(), t_ns);
          c = mix(c, sky_horizon * 0.9, 1.0 - std::exp(-nearest / 80.0));
          colour = mix(colour, c, alpha);
          if (alpha > 0.5) label = veg.material;
        }
      }
      colour *= exposure;
      std::uint8_t* px = row + static_cast<std::size_t>(u) * 3U;
      px[0] = encode(colour.x());
      px[1] = encode(colour.y());
      px[2] = encode(colour.z());
      if (labels != nullptr) labels->labels[idx] = label;
    }
  }
}

}  // namespace footing::sim::world
