#include <catch2/catch.hpp>

#include <vector>

#include "alloc_counter.hpp"
#include "footing/pipeline/batch.hpp"
#include "footing/pipeline/streaming.hpp"
#include "pipeline_scene.hpp"

using namespace footing;
using namespace footing::pipeline;
using namespace footing::pipeline::test;

TEST_CASE("after construction, segmentation, batch and streaming calls allocate nothing") {
  if (!footing::test::kCountsAllocations) {
    WARN("allocation counting is off under AddressSanitizer");
    return;
  }
  const ImageRgb8 img = scene_image();
  const PointCloud sweep = scene_sweep();
  const PointCloud line = scene_line(3);
  ThresholdClassifier stub;

  // The counter sees allocations at all.
  std::size_t before = footing::test::g_allocations.load();
  { const std::vector<int> v(10); CHECK(footing::test::g_allocations.load() > before); }

  segmentation::FelzenszwalbSegmenter fh(64, 48);
  auto labels = fh.make_labels();
  before = footing::test::g_allocations.load();
  REQUIRE(fh.segment(img, {0.8F, 300.0F, 20}, labels));
  CHECK(footing::test::g_allocations.load() == before);

  for (auto kind : {SegmenterKind::laser, SegmenterKind::intensity, SegmenterKind::cloud, SegmenterKind::color}) {
    BatchConfig cfg;
    cfg.max_points = 2048;
    cfg.grid = {64, 64};
    cfg.segmenter.kind = kind;
    BatchTerrainClassifier batch(scene_camera(), cfg);
    before = footing::test::g_allocations.load();
    REQUIRE(batch.run(img, sweep, camera_from_robot(), stub));
    REQUIRE(batch.run(img, sweep, camera_from_robot(), stub));
    CHECK(footing::test::g_allocations.load() == before);
  }

  StreamingConfig scfg;
  scfg.max_points_per_line = kSteps;
  StreamingTerrainClassifier stream(scene_camera(), scfg);
  before = footing::test::g_allocations.load();
  REQUIRE(stream.on_image(img));
  for (int i = 0; i < 5; ++i) REQUIRE(stream.on_scan_line(line, camera_from_robot(), stub));
  REQUIRE(stream.on_image(img));
  CHECK(footing::test::g_allocations.load() == before);
}
