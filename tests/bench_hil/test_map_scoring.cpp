// The terrain map's scores (bench/hil/src/map_scoring.hpp, docs/bench.md "The terrain map's
// scores") on a small synthetic map fed with the truth's own heights and labels, and on
// wrong labels, a step and gait decisions, so each figure can be seen to move.
#include <catch2/catch.hpp>
#include <cmath>

#include "footing/bench/hil/map_metrics.hpp"
#include "footing/bench/hil/map_report.hpp"
#include "footing/bench/hil/map_scoring.hpp"
#include "footing/sim/world/scene.hpp"
#include "footing/sim/world/truth.hpp"

using namespace footing;
using namespace footing::bench::hil;
namespace fw = footing::sim::world;

namespace {

// Concrete ground, grass beyond x = 0.4, a 12 cm raised block from x = 1.0 to 1.4.
constexpr const char* kScene = R"(name: block
seed: 3
ground: {default_material: concrete}
patches:
  - {material: grass, polygon: [[0.4, -3], [3, -3], [3, 3], [0.4, 3]]}
relief:
  - {kind: raised, height_m: 0.12, polygon: [[1.0, -0.3], [1.4, -0.3], [1.4, 0.3], [1.0, 0.3]]}
robot: {speed_mps: 0.0}
)";

constexpr Nanoseconds kNow = 5 * kNsPerS;

struct Fixture {
  fw::World world{*fw::parse_scene(kScene)};
  fw::GroundTruth truth{world};
  mapping::TerrainMapConfig config = [] {
    mapping::TerrainMapConfig c;
    c.cells = 50;  // 2 m at 4 cm
    return c;
  }();
  mapping::TerrainMap map{config};
  CellwiseLayer cellwise{config.cell_m};
  mapping::ZoneLayout layout;
  MapScorer scorer{truth, layout, config.cells};
  PointCloud cloud;
  std::vector<TerrainClass> labels;

  // One scan: a point at every cell centre of the window at the truth's height, labelled
  // with the truth's material, except where `wrong` says so.
  template <typename Wrong>
  void scan(Wrong wrong) {
    cloud.clear();
    labels.clear();
    const auto [ox, oy] = map.origin_cell();
    for (int j = 0; j < config.cells; ++j) {
      for (int i = 0; i < config.cells; ++i) {
        const float x = (static_cast<float>(ox + i) + 0.5F) * config.cell_m;
        const float y = (static_cast<float>(oy + j) + 0.5F) * config.cell_m;
        const fw::CellTruth t = truth.cell(x, y, config.cell_m);
        Point p;
        p.x_m = x;
        p.y_m = y;
        p.z_m = static_cast<float>(t.height_m);
        p.stamp_ns = kNow;
        (void)cloud.push_back(p);
        labels.push_back(wrong(i, j) ? TerrainClass::sand : t.material);
      }
    }
    mapping::ScanInput in;
    in.cloud = &cloud;
    in.sensor_origin_robot_m = {0.0F, 0.0F, 0.4F};
    in.labels = labels.data();
    map.add_scan(in);
    cellwise.add_scan(cloud, labels, Eigen::Isometry3f::Identity());
  }

  template <typename Wrong>
  void build(Wrong wrong) {
    cloud.reserve(static_cast<std::size_t>(config.cells * config.cells));
    map.move_to({0.8F, 0.0F, 0.0F});
    for (int s = 0; s < 3; ++s) scan(wrong);
    map.update_geometry();
    (void)map.spatial_step(kNow);
    scorer.score_cells(map, cellwise, kNow);
  }
};

Eigen::Isometry3d robot_at(double x) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  return p;
}

}  // namespace

TEST_CASE("map scores: a map made of the truth scores perfectly on every layer", "[map_scoring]") {
  Fixture f;
  f.build([](int, int) { return false; });
  const MapMetrics& m = f.scorer.metrics();
  CHECK(m.evaluations == 1);
  CHECK(m.spatio_temporal.cells > 2000);
  CHECK(m.cellwise.accuracy() == 1.0);
  CHECK(m.temporal.accuracy() == 1.0);
  CHECK(m.spatial.accuracy() == 1.0);
  CHECK(m.spatio_temporal.accuracy() == 1.0);
  CHECK(m.spatio_temporal.min_recall() == 1.0);
  CHECK(std::isnan(m.spatio_temporal.recall(1)));  // no sand in the truth
  CHECK(m.elevation_rmse_m() < 0.01);
  CHECK(m.tpr(1) > 0.9);  // free
  CHECK(m.false_obstacle_rate() < 0.01);
}

TEST_CASE("map scores: isolated wrong labels cost the cell-wise layer, the CRF fixes them", "[map_scoring]") {
  Fixture f;
  // One wrong cell in every 5 x 5 block: each has 8 right neighbours.
  f.build([](int i, int j) { return i % 5 == 2 && j % 5 == 2; });
  const MapMetrics& m = f.scorer.metrics();
  CHECK(m.cellwise.accuracy() < 0.97);
  CHECK(m.temporal.accuracy() < 0.97);  // three scans of the same wrong label
  CHECK(m.spatial.accuracy() > 0.99);
  CHECK(m.spatio_temporal.accuracy() > 0.99);
  // The wrong cells are sand: sand's precision is 0 in the cell-wise layer, grass loses recall.
  CHECK(m.cellwise.precision(1) == 0.0);
  CHECK(m.cellwise.min_recall() < 0.97);
}

TEST_CASE("map scores: a step is reported ahead, measured, reached and handled by the gait",
          "[map_scoring]") {
  Fixture f;
  f.build([](int, int) { return false; });
  // Hips at 0.35 m: the block's near edge 0.65 m ahead.
  f.scorer.check_features(f.map, robot_at(0.2), 5.0);
  loco::GaitDecision high;
  high.params.gait = loco::Gait::high_step;
  high.reason = loco::DecisionReason::step_ahead;
  f.scorer.gait_decision(high, robot_at(0.2));
  f.scorer.check_features(f.map, robot_at(0.83), 6.0);  // hips 0.02 m from the edge
  const MapMetrics& m = f.scorer.metrics();
  int reached = 0;
  for (const auto& o : m.features) {
    if (!o.reached) continue;
    ++reached;
    CHECK_FALSE(o.gap);
    CHECK(o.reported);
    CHECK(o.report_distance_m == Approx(0.65).margin(0.01));
    CHECK(o.measured_height_m == Approx(0.12).margin(0.02));
    CHECK(o.gait_handled);
  }
  CHECK(reached == 1);
  CHECK(m.min_report_m(false) == Approx(0.65).margin(0.01));
  CHECK(std::isnan(m.min_report_m(true)));  // no gap
  CHECK(m.gait_handled()[0] == 1);
}

TEST_CASE("map scores: a stop on flat ground is counted, one before a step is not", "[map_scoring]") {
  Fixture f;
  loco::GaitDecision stop;
  stop.params.gait = loco::Gait::stand;
  stop.reason = loco::DecisionReason::obstacle_ahead;
  f.scorer.gait_decision(stop, robot_at(-3.0));  // 1.5 m of free concrete ahead
  f.scorer.gait_decision(stop, robot_at(0.2));   // the block 0.65 m ahead
  CHECK(f.scorer.metrics().decisions == 2);
  CHECK(f.scorer.metrics().flat_decisions == 1);
  CHECK(f.scorer.metrics().flat_stops == 1);
}

TEST_CASE("map scores: rates and minima from counts", "[map_scoring]") {
  MapMetrics m;
  m.neg_cells = 100;
  m.neg_truth = {0, 80, 10, 10, 0};
  m.neg_hit = {0, 76, 5, 9, 0};
  m.neg_called = {0, 80, 8, 12, 0};
  CHECK(m.tpr(1) == Approx(0.95));
  CHECK(m.fpr(1) == Approx(4.0 / 20.0));  // 4 non-free cells called free
  CHECK(m.fpr(3) == Approx(3.0 / 90.0));
  CHECK(m.max_fpr() == Approx(0.2));
  CHECK(std::isnan(m.tpr(4)));
  FeatureOutcome a, b, c;
  a.reached = true, a.reported = true, a.report_distance_m = 1.4;
  b.reached = true, b.reported = false;                             // reached unreported: 0
  c.reached = false, c.reported = true, c.report_distance_m = 0.2;  // not reached: ignored
  m.features = {a, c};
  CHECK(m.min_report_m(false) == Approx(1.4));
  m.features.push_back(b);
  CHECK(m.min_report_m(false) == 0.0);
  ScenarioResult r;
  r.scenario = "s";
  r.map = m;
  const std::string header = map_metrics_header();
  CHECK(header.rfind("scenario,cellwise,temporal,spatial,spatio_temporal,min_class_recall,elevation_rmse_m,"
                     "negotiability_tpr_free,negotiability_tpr_obstacle,negotiability_fpr,min_step_report_m,"
                     "min_gap_report_m,false_obstacle_rate,",
                     0) == 0);
  const std::string row = map_metrics_row(r);
  CHECK(std::count(row.begin(), row.end(), ',') == std::count(header.begin(), header.end(), ','));
  CHECK(row.rfind("s,,,,,,,0.9500,0.9000,0.2000,0.0000,,", 0) == 0);  // no cells scored: empty
}
