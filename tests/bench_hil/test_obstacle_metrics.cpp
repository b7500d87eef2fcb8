// The bench's ground-against-truth scoring (obstacle_evaluation.hpp) and
// obstacle_metrics.csv's rows (obstacle_metrics.hpp; docs/bench.md, "The ground against
// the per-return truth").
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/bench/hil/obstacle_evaluation.hpp"
#include "footing/bench/hil/obstacle_metrics.hpp"

using namespace footing;
using namespace footing::bench::hil;
namespace world = footing::sim::world;

namespace {

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

class Identity final : public geometry::PoseSource {
 public:
  [[nodiscard]] std::optional<Eigen::Isometry3f> world_from_robot(Nanoseconds) const noexcept override {
    return Eigen::Isometry3f::Identity();
  }
};

geometry::CameraModel camera() {
  geometry::CameraIntrinsics in;
  in.width_px = 64;
  in.height_px = 48;
  in.fx_px = in.fy_px = 50.0;
  in.cx_px = 32.0;
  in.cy_px = 24.0;
  return *geometry::CameraModel::create(in);
}

// One scan line: flat ground 1..3 m ahead across 61 steps; steps 20..29 hit a wall 0.3 m
// high at 2 m (hard, object 4); step 40's true ground return gave no point.
void scan_line(std::uint32_t line, PointCloud& pts, sim::ScanTruth& truth) {
  truth.first_step = 100;
  truth.cluster = 1;
  truth.steps.assign(61, world::SimReturn{});
  const float x = 1.0F + 0.05F * static_cast<float>(line);
  for (std::uint16_t s = 0; s < 61; ++s) {
    const float y = -1.5F + 0.05F * static_cast<float>(s);
    const bool wall = s >= 20 && s < 30;
    truth.steps[s].kind = wall ? world::ReturnKind::hard : world::ReturnKind::ground;
    truth.steps[s].object = wall ? 4 : -1;
    if (s == 40) continue;
    Point p;
    p.x_m = wall ? 2.0F : x;
    p.y_m = y;
    p.z_m = wall ? 0.3F : 0.0F;
    p.range_m = std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m);
    p.scan_index = line;
    p.step_index = static_cast<std::uint16_t>(100 + s);
    pts.push_back(p);
  }
}

}  // namespace

TEST_CASE("the ground of a sweep is scored against each return's truth, and drops are counted") {
  const geometry::CameraModel cam = camera();
  ObstacleMetrics m;
  std::ostringstream features;
  ObstacleEvaluation eval("test", cam, Eigen::Isometry3f::Identity(), Eigen::Vector3f(0.0F, 0.0F, 0.38F),
                          &features, m);
  const Identity poses;
  eval.on_sweep(0, nullptr);
  for (std::uint32_t line = 0; line < 20; ++line) {
    PointCloud pts;
    pts.reserve(64);
    sim::ScanTruth truth;
    scan_line(line, pts, truth);
    onboard_core::LineResult r;
    r.points = &pts;
    eval.add_line(r, &truth, poses);
  }
  // A line whose truth is no longer kept: its points are counted, not scored.
  PointCloud lost;
  lost.reserve(4);
  lost.push_back(Point{1.0F, 0.0F, 0.0F, 0.0F, 1.0F, 0, 99, 100, 0.0F});
  onboard_core::LineResult r;
  r.points = &lost;
  eval.add_line(r, nullptr, poses);
  eval.evaluate();

  CHECK(m.evaluated);
  CHECK(m.sweeps == 1);
  CHECK(m.refused == 0);
  CHECK(m.ground == 20 * 50);
  CHECK(m.hard == 20 * 10);
  CHECK(m.soft == 0);
  CHECK(m.ground_kept == m.ground);
  CHECK(m.hard_rejected == m.hard);
  CHECK(m.no_point_ground == 20);
  CHECK(m.no_point_hard == 0);
  CHECK(m.no_truth == 1);
  CHECK(m.ground_inlier_kept() == Approx(1.0));
  CHECK(m.obstacle_rejected() == Approx(1.0));
  // One feature row per obstacle point with its truth.
  CHECK(m.feature_rows == 200);
  const std::string rows = features.str();
  REQUIRE(!rows.empty());
  const auto first = fields(rows.substr(0, rows.find('\n')));
  CHECK(first.size() == 6 + 23);
  CHECK(first[0] == "test");
  CHECK(first[3] == "hard");
  CHECK(first[4] == "4");
}

namespace {

// A linear soft/hard model on f22 (height above the sweep's ground): hard above
// threshold_m, soft below.
obstacles::ObstacleModel height_model(double threshold_m) {
  obstacles::ObstacleModel m;
  m.kernel = obstacles::KernelKind::linear;
  m.features = {obstacles::Feature::ground_z};
  m.offset = {0.0};
  m.scale = {1.0};
  m.classes = {obstacles::ObstacleKind::soft, obstacles::ObstacleKind::hard};
  m.sv_per_class = {1, 1};
  m.support_vectors = {1.0, 1.0};
  m.coefficients = {-0.5, -0.5};  // w = -1: decision threshold - z, > 0 votes soft
  m.rho = {-threshold_m};
  return m;
}

// Ground as scan_line's, a wall 0.3 m high at 2 m (steps 20..29, hard, object 4), a post
// 0.3 m high in the near zone, 0.3 m ahead of the robot origin (steps 30..32, hard,
// object 5), and grass 0.1 m high (steps 45..50, soft, object 0).
void scene_line(std::uint32_t line, PointCloud& pts, sim::ScanTruth& truth) {
  truth.first_step = 100;
  truth.cluster = 1;
  truth.steps.assign(61, world::SimReturn{});
  const float x = 1.0F + 0.05F * static_cast<float>(line);
  for (std::uint16_t s = 0; s < 61; ++s) {
    const float y = -1.5F + 0.05F * static_cast<float>(s);
    const bool wall = s >= 20 && s < 30, post = s >= 30 && s < 33, grass = s >= 45 && s <= 50;
    auto& t = truth.steps[s];
    t.kind = wall || post ? world::ReturnKind::hard : grass ? world::ReturnKind::soft : world::ReturnKind::ground;
    t.object = wall ? 4 : post ? 5 : grass ? 0 : -1;
    Point p;
    p.x_m = wall ? 2.0F : post ? 0.3F : x;
    p.y_m = post ? 0.05F * static_cast<float>(s - 30) : y;
    p.z_m = wall || post ? 0.3F : grass ? 0.1F : 0.0F;
    p.range_m = std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m);
    p.scan_index = line;
    p.step_index = static_cast<std::uint16_t>(100 + s);
    pts.push_back(p);
  }
}

ObstacleMetrics classify_scene(const obstacles::ObstacleModel& model) {
  const geometry::CameraModel cam = camera();
  ObstacleMetrics m;
  ObstacleEvaluation eval("test", cam, Eigen::Isometry3f::Identity(), Eigen::Vector3f(0.0F, 0.0F, 0.38F), nullptr,
                          m, &model);
  const Identity poses;
  eval.on_sweep(0, nullptr);
  for (std::uint32_t line = 0; line < 20; ++line) {
    PointCloud pts;
    pts.reserve(64);
    sim::ScanTruth truth;
    scene_line(line, pts, truth);
    onboard_core::LineResult r;
    r.points = &pts;
    eval.add_line(r, &truth, poses);
  }
  eval.evaluate();
  return m;
}

}  // namespace

TEST_CASE("with a model the classifier's columns are filled from the truth, near-zone hard returns counted") {
  SECTION("a model that tells them apart") {
    const ObstacleMetrics m = classify_scene(height_model(0.2));
    REQUIRE(m.classified_run);
    CHECK(m.soft == 20 * 6);
    CHECK(m.hard == 20 * 13);
    CHECK(m.classified_true(1) == m.soft_rejected);
    CHECK(m.classified_true(2) == m.hard_rejected);
    CHECK(m.classified[1][1] == m.soft_rejected);
    CHECK(m.classified[2][2] == m.hard_rejected);
    CHECK(m.hard_near == 20 * 3);
    CHECK(m.hard_near_soft_or_free == 0);
    const auto header = fields(obstacle_metrics_header());
    const auto row = fields(obstacle_metrics_row("scene", m));
    REQUIRE(row.size() == header.size());
    CHECK(row[1] == "1.0000");  // accuracy
    CHECK(row[2] == "1.0000");  // recall_soft
    CHECK(row[3] == "1.0000");  // recall_hard
    CHECK(row[4] == "0.0000");  // hard_as_soft_near
    const auto col = [&](const std::string& name) {
      for (std::size_t i = 0; i < header.size(); ++i) {
        if (header[i] == name) return row[i];
      }
      return std::string("missing column ") + name;
    };
    CHECK(col("n_hard_near") == "60");
    CHECK(col("n_hard_near_soft_or_free") == "0");
    CHECK(col("precision_hard") == "1.0000");
  }
  SECTION("a model that calls everything soft reports every near hard return as soft") {
    const ObstacleMetrics m = classify_scene(height_model(1.0));
    CHECK(m.recall(2) == Approx(0.0));
    CHECK(m.recall(1) == Approx(1.0));
    CHECK(m.hard_as_soft_near() == Approx(1.0));
    const auto row = fields(obstacle_metrics_row("scene", m));
    CHECK(row[3] == "0.0000");
    CHECK(row[4] == "1.0000");
  }
}

TEST_CASE("without a model obstacle_metrics.csv leaves the classifier's columns empty and gives the ground fractions") {
  ObstacleMetrics m;
  m.evaluated = true;
  m.ground = 200;
  m.ground_kept = 196;
  m.soft = 40;
  m.soft_rejected = 30;
  m.hard = 10;
  m.hard_rejected = 10;
  const auto header = fields(obstacle_metrics_header());
  const auto row = fields(obstacle_metrics_row("park_edge", m));
  REQUIRE(row.size() == header.size());
  REQUIRE(header.size() >= 7);
  CHECK(header[0] == "scenario");
  CHECK(header[1] == "accuracy");
  CHECK(header[4] == "hard_as_soft_near");
  CHECK(row[0] == "park_edge");
  for (int i = 1; i <= 4; ++i) CHECK(row[static_cast<std::size_t>(i)].empty());
  CHECK(header[5] == "ground_inlier_kept");
  CHECK(row[5] == "0.9800");
  CHECK(header[6] == "obstacle_rejected");
  CHECK(row[6] == "0.8000");
  CHECK(row[7] == "0.7500");  // soft_rejected
  CHECK(row[8] == "1.0000");  // hard_rejected
  // No returns of a kind: an empty field, not 0.
  ObstacleMetrics none;
  const auto empty = fields(obstacle_metrics_row("x", none));
  CHECK(empty[5].empty());
  CHECK(empty[6].empty());
}

TEST_CASE("the obstacle features file starts with its version and a header of 29 columns") {
  const std::string p = obstacle_features_preamble();
  const auto nl = p.find('\n');
  CHECK(p.substr(0, nl) == "# footing obstacle features, version 1");
  const std::string header = p.substr(nl + 1, p.size() - nl - 2);
  const auto h = fields(header);
  REQUIRE(h.size() == 29);
  CHECK(h[3] == "kind");
  CHECK(h[6] == "f1");
  CHECK(h[28] == "f23");
}
