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
  const ImageRgb8 img = scene_image();
  const PointCloud sweep = scene_sweep();
  const PointCloud line = scene_line(3);
  ThresholdClassifier stub;

  // The counter sees allocations at all.
  footing::test::AllocationCounter counter;
  { const std::vector<int> v(10); CHECK(counter.allocations() > 0); }

  segmentation::FelzenszwalbSegmenter fh(64, 48);
  auto labels = fh.make_labels();
  counter.mark();
  REQUIRE(fh.segment(img, {0.8F, 300.0F, 20}, labels));
  CHECK(counter.allocations() == 0);

  for (auto kind : {SegmenterKind::laser, SegmenterKind::intensity, SegmenterKind::cloud, SegmenterKind::color}) {
    BatchConfig cfg;
    cfg.max_points = 2048;
    cfg.grid = {64, 64};
    cfg.segmenter.kind = kind;
    // The Intensity segmenter's range normalisation path too.
    cfg.segmenter.intensity_reference.range_lo_m = 0.2F;
    cfg.segmenter.intensity_reference.bin_m = 0.05F;
    cfg.segmenter.intensity_reference.log_mean.assign(100, 7.0F);
    BatchTerrainClassifier batch(scene_camera(), cfg);
    counter.mark();
    REQUIRE(batch.run(img, sweep, camera_from_robot(), stub));
    REQUIRE(batch.run(img, sweep, camera_from_robot(), stub));
    CHECK(counter.allocations() == 0);
  }

  StreamingConfig scfg;
  scfg.max_points_per_line = kSteps;
  StreamingTerrainClassifier stream(scene_camera(), scfg);
  counter.mark();
  REQUIRE(stream.on_image(img));
  for (int i = 0; i < 5; ++i) REQUIRE(stream.on_scan_line(line, camera_from_robot(), stub));
  REQUIRE(stream.on_image(img));
  CHECK(counter.allocations() == 0);
}
