#include <catch2/catch.hpp>

#include <vector>

#include "footing/pipeline/batch.hpp"
#include "footing/pipeline/streaming.hpp"
#include "pipeline_scene.hpp"

using namespace footing;
using namespace footing::pipeline;
using namespace footing::pipeline::test;

namespace {

BatchConfig config_for(SegmenterKind kind) {
  BatchConfig c;
  c.max_points = 2048;
  c.grid = {64, 64};
  c.segmenter.kind = kind;
  c.segmenter.felzenszwalb = {0.0F, 300.0F, 20};
  c.min_points = 5;
  return c;
}

TerrainClass expected(const PointCloud& c, std::size_t i) {
  return c.y_m[i] > 0.0F ? TerrainClass::grass : TerrainClass::concrete;
}

}  // namespace

TEST_CASE("batch Algorithm 1 labels every point of the scene with each segmenter") {
  const auto cam = scene_camera();
  const ImageRgb8 img = scene_image();
  const PointCloud sweep = scene_sweep();
  for (auto kind : {SegmenterKind::laser, SegmenterKind::intensity, SegmenterKind::cloud, SegmenterKind::color}) {
    INFO("segmenter " << static_cast<int>(kind));
    BatchTerrainClassifier batch(cam, config_for(kind));
    ThresholdClassifier stub;
    const auto s = batch.run(img, sweep, camera_from_robot(), stub);
    REQUIRE(s);
    CHECK(s->points == sweep.size());
    CHECK(s->projection.visible == sweep.size());
    CHECK(s->points_unsegmented == 0);
    CHECK(s->segments_classified == static_cast<std::uint32_t>(stub.calls));
    const auto labels = batch.point_labels();
    REQUIRE(labels.size() == sweep.size());
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < sweep.size(); ++i) wrong += labels[i] != expected(sweep, i);
    // Laser patches straddling the grass/concrete border take one class for all points.
    if (kind == SegmenterKind::laser) {
      CHECK(wrong <= static_cast<std::size_t>(kLines * 3));
    } else {
      CHECK(wrong == 0);
    }
  }
}

TEST_CASE("batch Color gives a dense per-pixel label image") {
  BatchTerrainClassifier batch(scene_camera(), config_for(SegmenterKind::color));
  ThresholdClassifier stub;
  REQUIRE(batch.run(scene_image(), scene_sweep(), camera_from_robot(), stub));
  const auto dense = batch.dense_labels();
  REQUIRE(dense.size() == 64 * 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      REQUIRE(dense[static_cast<std::size_t>(y * 64 + x)] == (x < 32 ? TerrainClass::grass : TerrainClass::concrete));
}

TEST_CASE("segments with too few points stay unknown") {
  auto cfg = config_for(SegmenterKind::color);
  cfg.min_points = 100000;
  BatchTerrainClassifier batch(scene_camera(), cfg);
  ThresholdClassifier stub;
  const auto s = batch.run(scene_image(), scene_sweep(), camera_from_robot(), stub);
  REQUIRE(s);
  CHECK(s->segments == 2);
  CHECK(s->segments_classified == 0);
  CHECK(stub.calls == 0);
  for (auto l : batch.point_labels()) CHECK(l == TerrainClass::unknown);
  for (auto l : batch.dense_labels()) CHECK(l == TerrainClass::unknown);
}

TEST_CASE("batch refuses a wrong image size and an oversized cloud") {
  BatchConfig cfg = config_for(SegmenterKind::color);
  cfg.max_points = 10;
  BatchTerrainClassifier batch(scene_camera(), cfg);
  ThresholdClassifier stub;
  ImageRgb8 small;
  small.resize(32, 24);
  CHECK(batch.run(small, scene_line(0), camera_from_robot(), stub).error() == Error::invalid_argument);
  CHECK(batch.run(scene_image(), scene_sweep(), camera_from_robot(), stub).error() == Error::capacity_exceeded);
}

TEST_CASE("streaming: labels update line by line and reset with each image") {
  StreamingConfig cfg;
  cfg.max_points_per_image = 4096;
  cfg.max_points_per_line = kSteps;
  cfg.min_points = 30;
  cfg.felzenszwalb = {0.0F, 300.0F, 20};
  StreamingTerrainClassifier stream(scene_camera(), cfg);
  ThresholdClassifier stub;

  // Before any image: no data yet, not an error.
  auto u = stream.on_scan_line(scene_line(0), camera_from_robot(), stub);
  REQUIRE(u);
  CHECK_FALSE(u->have_image);
  CHECK(stream.counters().lines_without_image.value() == 1);
  CHECK(stream.terrain_at(5, 5) == TerrainClass::unknown);

  REQUIRE(stream.on_image(scene_image()));
  // Line 0 gives each half 20 points: below min_points, still unknown.
  u = stream.on_scan_line(scene_line(0), camera_from_robot(), stub);
  REQUIRE(u);
  CHECK(u->have_image);
  CHECK(u->projection.visible == static_cast<std::size_t>(kSteps));
  CHECK(u->segments_updated == 0);
  CHECK(stream.terrain_at(5, 5) == TerrainClass::unknown);
  // Line 1 brings each half to 40 points: both segments are classified now.
  u = stream.on_scan_line(scene_line(1), camera_from_robot(), stub);
  REQUIRE(u);
  CHECK(u->segments_updated == 2);
  CHECK(stream.terrain_at(5, 40) == TerrainClass::grass);
  CHECK(stream.terrain_at(60, 3) == TerrainClass::concrete);
  const auto labels = stream.line_labels();
  REQUIRE(labels.size() == static_cast<std::size_t>(kSteps));
  const PointCloud l1 = scene_line(1);
  for (std::size_t i = 0; i < labels.size(); ++i) CHECK(labels[i] == expected(l1, i));
  std::vector<TerrainClass> dense(64 * 48);
  stream.render(dense);
  CHECK(dense[10] == TerrainClass::grass);
  CHECK(dense[63] == TerrainClass::concrete);

  // A new image forgets the evidence.
  REQUIRE(stream.on_image(scene_image()));
  CHECK(stream.terrain_at(5, 40) == TerrainClass::unknown);
}

TEST_CASE("streaming: the evidence pool is bounded and its overflow counted") {
  StreamingConfig cfg;
  cfg.max_points_per_image = 50;
  cfg.max_points_per_line = kSteps;
  cfg.min_points = 1;
  cfg.felzenszwalb = {0.0F, 300.0F, 20};
  StreamingTerrainClassifier stream(scene_camera(), cfg);
  ThresholdClassifier stub;
  REQUIRE(stream.on_image(scene_image()));
  REQUIRE(stream.on_scan_line(scene_line(0), camera_from_robot(), stub));
  const auto u = stream.on_scan_line(scene_line(1), camera_from_robot(), stub);
  REQUIRE(u);
  CHECK(u->pool_full == 30);
  CHECK(stream.counters().points_pool_full.value() == 30);
  PointCloud too_long;
  too_long.reserve(kSteps + 1);
  for (int s = 0; s <= kSteps; ++s) too_long.push_back(scene_point(2, s % kSteps));
  CHECK(stream.on_scan_line(too_long, camera_from_robot(), stub).error() == Error::capacity_exceeded);
}
