// The route protocol's localisation test (route_protocol.hpp).
#include "route_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "footing/bench/thread_cpu.hpp"

namespace footing::bench::localisation_protocol {
namespace {

float wrap(float a) noexcept {
  constexpr float kPi = std::numbers::pi_v<float>;
  while (a > kPi) a -= 2.0F * kPi;
  while (a < -kPi) a += 2.0F * kPi;
  return a;
}

// Pose p moved by an increment in its own frame.
loc::Pose2 compose(const loc::Pose2& p, const loc::OdometryIncrement& u) noexcept {
  const float c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  return {p.x_m + c * u.dx_m - s * u.dy_m, p.y_m + s * u.dx_m + c * u.dy_m, wrap(p.yaw_rad + u.dyaw_rad)};
}

float distance(const loc::Pose2& a, const loc::Pose2& b) noexcept {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

void snapshot(const loc::ParticleFilter& f, TestResult& r) {
  std::vector<std::array<float, 2>> s(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) s[i] = {f.x_m()[i], f.y_m()[i]};
  r.snapshots.push_back(std::move(s));
}

loc::ParticleFilterCounts minus(const loc::ParticleFilterCounts& a, const loc::ParticleFilterCounts& b) {
  return {a.predicts - b.predicts,          a.updates - b.updates,     a.no_information - b.no_information,
          a.degenerate - b.degenerate,      a.resamples - b.resamples, a.too_large - b.too_large,
          a.invalid_cells - b.invalid_cells};
}

}  // namespace

std::vector<hil::CapturedObservation> select_cells(std::span<const hil::CapturedObservation> run,
                                                   const loc::ObservationGrid& kept,
                                                   const loc::ObservationGrid& part) {
  const long every = std::max(1L, std::lround(double(part.spacing_m) / double(kept.spacing_m)));
  const float eps = 1e-3F;
  std::vector<hil::CapturedObservation> out;
  for (const hil::CapturedObservation& o : run) {
    hil::CapturedObservation s;
    s.t_s = o.t_s;
    s.world_from_robot = o.world_from_robot;
    for (const loc::ObservedCell& c : o.cells) {
      if (c.x_m < part.x_min_m - eps || c.x_m > part.x_max_m + eps || c.y_m < part.y_min_m - eps ||
          c.y_m > part.y_max_m + eps) {
        continue;
      }
      const long ix = std::lround(double(c.x_m - part.x_min_m) / double(kept.spacing_m));
      const long iy = std::lround(double(c.y_m - part.y_min_m) / double(kept.spacing_m));
      if (ix % every == 0 && iy % every == 0) s.cells.push_back(c);
    }
    if (!s.cells.empty()) out.push_back(std::move(s));
  }
  return out;
}

Detailed<TestResult> run_test(loc::ParticleFilter& filter, std::span<const hil::CapturedObservation> run,
                              const TestConfig& cfg) {
  if (run.size() < 2) return fail(Error::invalid_argument, "the run has fewer than two observations");
  std::mt19937_64 g(cfg.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double scale_sign = (g() & 1U) != 0 ? 1.0 : -1.0;
  const double bias_sign = (g() & 1U) != 0 ? 1.0 : -1.0;
  const OdometryDrift& d = cfg.drift;

  TestResult r;
  const loc::ParticleFilterCounts before = filter.counts();
  const loc::Pose2 start = loc::pose2_of(run[0].world_from_robot);
  filter.reset_gaussian(start, cfg.start_sigma_xy_m, cfg.start_sigma_yaw_rad);
  loc::Pose2 odometry = start;
  std::vector<double> update_ms;
  update_ms.reserve(run.size());
  double cells = 0.0;
  const std::size_t middle = run.size() / 2;
  for (std::size_t k = 0; k < run.size(); ++k) {
    const hil::CapturedObservation& o = run[k];
    // Timed: predict + update + report (the first observation only weighs the start in).
    const double t0 = thread_cpu_ms();
    if (k > 0) {
      // The true increment, then what the odometry makes of it (drawn outside the timing
      // would be cleaner; a few normals are nothing beside 2000 particles).
      const loc::OdometryIncrement truth =
          loc::OdometryIncrement::between(run[k - 1].world_from_robot, o.world_from_robot);
      const double dist = std::hypot(double(truth.dx_m), double(truth.dy_m));
      const double dt = o.t_s - run[k - 1].t_s;
      const double scale = 1.0 + scale_sign * d.scale_error;
      loc::OdometryIncrement u;
      u.dx_m = float(double(truth.dx_m) * scale + d.trans_noise_per_m * dist * normal(g));
      u.dy_m = float(double(truth.dy_m) * scale + d.trans_noise_per_m * dist * normal(g));
      u.dyaw_rad = float(double(truth.dyaw_rad) + bias_sign * d.yaw_rate_bias_radps * dt +
                         d.yaw_noise_per_m * dist * normal(g));
      odometry = compose(odometry, u);
      filter.predict(u);
    }
    if (auto st = filter.update(o.cells); !st) {
      return fail(st.error(), "update at t = " + std::to_string(o.t_s) + " s refused");
    }
    const loc::LocalisationReport rep = filter.report();
    if (k > 0) update_ms.push_back(thread_cpu_ms() - t0);

    TrackPoint p;
    p.t_s = o.t_s;
    p.truth = loc::pose2_of(o.world_from_robot);
    p.estimate = rep.mean;
    p.odometry = odometry;
    p.spread_m = std::hypot(rep.std_x_m, rep.std_y_m);
    p.ess_fraction = rep.ess_fraction;
    p.error_m = distance(p.estimate, p.truth);
    p.odometry_error_m = distance(p.odometry, p.truth);
    p.cells = static_cast<std::uint32_t>(o.cells.size());
    cells += double(o.cells.size());
    r.max_error_m = std::max(r.max_error_m, double(p.error_m));
    r.odometry_max_error_m = std::max(r.odometry_max_error_m, double(p.odometry_error_m));
    if (p.error_m > cfg.success_radius_m && r.first_failure_s < 0.0) r.first_failure_s = o.t_s;
    r.track.push_back(p);
    if (k == 0 || k == middle || k + 1 == run.size()) snapshot(filter, r);
  }
  r.updates = run.size();
  r.final_error_m = r.track.back().error_m;
  r.succeeded = r.first_failure_s < 0.0;
  r.mean_cells = cells / double(run.size());
  std::sort(update_ms.begin(), update_ms.end());
  r.median_update_ms = update_ms[update_ms.size() / 2];
  r.counts = minus(filter.counts(), before);
  return r;
}

ImageRgb8 draw_test(const loc::SavedMap& map, const loc::ParticleFilter& filter, const TestResult& r,
                    int cells_per_pixel) {
  const int k = std::max(cells_per_pixel, 1);
  const int w = std::max(1, static_cast<int>(map.width) / k),
            h = std::max(1, static_cast<int>(map.height) / k);
  ImageRgb8 img;
  img.resize(w, h);
  constexpr std::array<std::array<std::uint8_t, 3>, 4> kClass = {
      {{70, 140, 60}, {205, 180, 110}, {150, 150, 150}, {70, 110, 190}}};  // grass sand concrete metal
  const auto put = [&](int px, int py, std::array<std::uint8_t, 3> c) {
    if (px < 0 || py < 0 || px >= w || py >= h) return;
    std::uint8_t* q =
        img.data.data() + static_cast<std::size_t>(h - 1 - py) * img.stride_bytes + 3U * std::size_t(px);
    q[0] = c[0];
    q[1] = c[1];
    q[2] = c[2];
  };
  for (int py = 0; py < h; ++py) {
    for (int px = 0; px < w; ++px) {
      // The pixel's most frequent class over its cells; black if any cell is occupied.
      std::array<int, 5> votes{};
      bool occupied = false;
      for (int dy = 0; dy < k; ++dy) {
        for (int dx = 0; dx < k; ++dx) {
          const std::size_t i =
              map.index(static_cast<std::uint32_t>(px * k + dx), static_cast<std::uint32_t>(py * k + dy));
          if (filter.map_occupancy(i) > 0.75F) occupied = true;
          if ((map.flags[i] & loc::kCellLabelled) != 0) {
            const auto& p = map.probability[i];
            ++votes[static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin())];
          } else {
            ++votes[4];
          }
        }
      }
      const auto best =
          static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
      put(px, py,
          occupied   ? std::array<std::uint8_t, 3>{0, 0, 0}
          : best < 4 ? kClass[best]
                     : std::array<std::uint8_t, 3>{40, 40, 40});
    }
  }
  const auto to_px = [&](float x, float y) {
    return std::array<int, 2>{
        static_cast<int>(std::floor((double(x) - map.origin_x_m) / (double(map.cell_m) * k))),
        static_cast<int>(std::floor((double(y) - map.origin_y_m) / (double(map.cell_m) * k)))};
  };
  for (const auto& s : r.snapshots) {
    for (const auto& p : s) {
      const auto q = to_px(p[0], p[1]);
      put(q[0], q[1], {230, 60, 230});
    }
  }
  for (const TrackPoint& t : r.track) {
    const auto a = to_px(t.truth.x_m, t.truth.y_m), b = to_px(t.odometry.x_m, t.odometry.y_m),
               c = to_px(t.estimate.x_m, t.estimate.y_m);
    put(a[0], a[1], {255, 255, 255});
    put(b[0], b[1], {255, 150, 0});
    put(c[0], c[1], {230, 30, 30});
  }
  return img;
}

}  // namespace footing::bench::localisation_protocol
