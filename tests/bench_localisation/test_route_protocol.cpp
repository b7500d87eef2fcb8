// The route protocol's test (bench/localisation/route_protocol.hpp) and its run files
// (run_files.hpp), on the synthetic site the filter's own tests use.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "footing/platform/read_file.hpp"
#include "route_protocol.hpp"
#include "run_files.hpp"
#include "synthetic_site.hpp"

using namespace footing;
using namespace footing::localisation;
namespace lp = footing::bench::localisation_protocol;
namespace hil = footing::bench::hil;
namespace site = footing::localisation::test_site;

namespace {

// The site's walk as a run's observations, one per step, 0.4 s apart.
std::vector<hil::CapturedObservation> walk(const site::Site& s, std::uint32_t seed) {
  std::mt19937 g(seed);
  std::vector<hil::CapturedObservation> run;
  double t = 0.0;
  for (const Pose2& p : site::path()) {
    hil::CapturedObservation o;
    o.t_s = t;
    t += 0.4;
    o.world_from_robot =
        Eigen::Translation3f(p.x_m, p.y_m, 0.0F) * Eigen::AngleAxisf(p.yaw_rad, Eigen::Vector3f::UnitZ());
    s.observe(p, g, o.cells);
    run.push_back(std::move(o));
  }
  return run;
}

ParticleFilter filter_on(const SavedMap& m) {
  ParticleFilterConfig c;
  c.seed = 5;
  auto f = ParticleFilter::create(m, c);
  REQUIRE(f);
  return std::move(*f);
}

std::string temp_stem(const char* name) {
  return std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/" + name;
}

}  // namespace

TEST_CASE("a run localised on its site's map stays on the truth while dead reckoning drifts off") {
  const site::Site s(true, true);
  const auto run = walk(s, 3);
  ParticleFilter f = filter_on(s.saved_map());
  lp::TestConfig cfg;
  cfg.drift.scale_error = 0.05;  // harsher than the default: dead reckoning must fail
  cfg.drift.yaw_rate_bias_radps = 0.02;
  const auto r = lp::run_test(f, run, cfg);
  REQUIRE(r);
  CHECK(r->updates == run.size());
  CHECK(r->track.size() == run.size());
  CHECK(r->snapshots.size() == 3);
  CHECK(r->odometry_max_error_m > 1.0);
  CHECK(r->succeeded);
  CHECK(r->max_error_m < 0.5);
  CHECK(r->first_failure_s < 0.0);
  CHECK(r->median_update_ms > 0.0);
  CHECK(r->counts.updates == run.size());
  CHECK(r->mean_cells == Approx(256.0));

  // The picture: the map's size over two cells a pixel, the tracks and particles drawn.
  const ImageRgb8 img = lp::draw_test(s.saved_map(), f, *r, 2);
  CHECK(img.width == 160);
  CHECK(img.height == 100);
  std::size_t white = 0, magenta = 0, red = 0;
  for (std::size_t i = 0; i + 2 < img.data.size(); i += 3) {
    const std::uint8_t* q = img.data.data() + i;
    white += q[0] == 255 && q[1] == 255 && q[2] == 255 ? 1U : 0U;
    magenta += q[0] == 230 && q[1] == 60 && q[2] == 230 ? 1U : 0U;
    red += q[0] == 230 && q[1] == 30 && q[2] == 30 ? 1U : 0U;
  }
  CHECK(white > 20);
  CHECK(magenta > 20);
  CHECK(red > 0);
}

TEST_CASE("a run localised on another place's map fails and says when") {
  const site::Site s(true, true);
  const auto run = walk(s, 3);
  const site::Site flat(false, false);  // all grass, no boxes: nothing to correct the drift with
  ParticleFilter f = filter_on(flat.saved_map());
  lp::TestConfig cfg;
  cfg.drift.scale_error = 0.05;
  cfg.drift.yaw_rate_bias_radps = 0.02;
  const auto r = lp::run_test(f, run, cfg);
  REQUIRE(r);
  CHECK_FALSE(r->succeeded);
  CHECK(r->first_failure_s > 0.0);
  CHECK(r->max_error_m > 0.5);

  std::vector<hil::CapturedObservation> one(run.begin(), run.begin() + 1);
  CHECK(lp::run_test(f, one, cfg).error().code == Error::invalid_argument);
}

TEST_CASE("select_cells keeps the rectangle and the spacing asked for") {
  hil::CapturedObservation o;
  o.world_from_robot = Eigen::Isometry3f::Identity();
  const ObservationGrid kept{-1.0F, 1.0F, -1.0F, 1.0F, 0.25F};
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 8; ++j) {
      ObservedCell c;
      c.x_m = -1.0F + 0.25F * float(i);
      c.y_m = -1.0F + 0.25F * float(j);
      o.cells.push_back(c);
    }
  }
  hil::CapturedObservation empty = o;
  empty.cells.clear();
  const std::vector<hil::CapturedObservation> run = {o, empty};
  const auto half = lp::select_cells(run, kept, {0.0F, 1.0F, -1.0F, 1.0F, 0.25F});
  REQUIRE(half.size() == 1);  // the observation without cells is dropped
  CHECK(half[0].cells.size() == 5 * 9);
  for (const ObservedCell& c : half[0].cells) CHECK(c.x_m >= 0.0F);
  const auto sparse = lp::select_cells(run, kept, {-1.0F, 1.0F, -1.0F, 1.0F, 0.5F});
  REQUIRE(sparse.size() == 1);
  CHECK(sparse[0].cells.size() == 5 * 5);
}

TEST_CASE("a kept run reads back as written; a damaged observations file is refused naming the line") {
  const site::Site s(true, true);
  hil::LocalisationCapture cap;
  cap.route_map = s.saved_map();
  cap.observations = walk(s, 4);
  cap.observations.resize(3);
  cap.observations[1].cells[7].height_m = std::nanf("");
  cap.observations[2].cells[0].probability = {};
  const std::string stem = temp_stem("footing_route_protocol_run");
  REQUIRE(lp::write_run(stem, cap));
  hil::LocalisationCapture back;
  REQUIRE(lp::read_run(stem, back));
  CHECK(back.route_map.width == cap.route_map.width);
  CHECK(back.route_map.elevation_m == cap.route_map.elevation_m);
  REQUIRE(back.observations.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& a = cap.observations[k];
    const auto& b = back.observations[k];
    CHECK(b.t_s == Approx(a.t_s));
    CHECK(b.world_from_robot.translation().isApprox(a.world_from_robot.translation()));
    REQUIRE(b.cells.size() == a.cells.size());
    for (std::size_t i = 0; i < a.cells.size(); ++i) {
      CHECK(b.cells[i].x_m == a.cells[i].x_m);
      CHECK(b.cells[i].y_m == a.cells[i].y_m);
      CHECK((std::isnan(a.cells[i].height_m) ? std::isnan(b.cells[i].height_m)
                                             : b.cells[i].height_m == a.cells[i].height_m));
      CHECK(b.cells[i].probability == a.cells[i].probability);
    }
  }

  // Line 3's x becomes text; then an index that skips one.
  const std::string csv = stem + "_observations.csv";
  auto read = platform::read_file(csv);
  REQUIRE(read);
  const std::string text = *read;
  const auto line_start = [&](int n) {
    std::size_t p = 0;
    for (int i = 1; i < n; ++i) p = text.find('\n', p) + 1;
    return p;
  };
  std::string bad = text;
  const std::size_t l3 = line_start(3);
  const std::size_t f7 = [&] {
    std::size_t p = l3;
    for (int i = 0; i < 6; ++i) p = bad.find(',', p) + 1;
    return p;
  }();
  bad.replace(f7, bad.find(',', f7) - f7, "x");
  { std::ofstream(csv) << bad; }
  auto r = lp::read_run(stem, back);
  REQUIRE_FALSE(r);
  CHECK(r.error().message.find("_observations.csv:3: cell_x_m") != std::string::npos);

  bad = text;
  bad.replace(line_start(3), 1, "2");
  { std::ofstream(csv) << bad; }
  r = lp::read_run(stem, back);
  REQUIRE_FALSE(r);
  CHECK(r.error().message.find(":3: observation") != std::string::npos);

  { std::ofstream(csv) << "observation,t_s\n"; }
  r = lp::read_run(stem, back);
  REQUIRE_FALSE(r);
  CHECK(r.error().message.find(":1: not the observations header") != std::string::npos);
  std::remove(csv.c_str());
  std::remove((stem + ".ftlm").c_str());
}
