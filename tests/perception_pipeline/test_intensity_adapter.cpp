#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <vector>

#include "footing/intensity/train.hpp"
#include "footing/pipeline/batch.hpp"
#include "footing/pipeline/intensity_classifier.hpp"
#include "pipeline_scene.hpp"

using namespace footing;
using namespace footing::pipeline;
using namespace footing::pipeline::test;

TEST_CASE("batch Algorithm 1 with the real intensity classifier behind the adapter") {
  // A small model: grass ~ N(1000, 60), concrete ~ N(3000, 60), ranges 2.9..3.5 m.
  std::mt19937 rng(1);
  std::normal_distribution<float> grass(1000.0F, 60.0F), concrete(3000.0F, 60.0F);
  std::uniform_real_distribution<float> range(2.9F, 3.5F);
  std::vector<float> r, in;
  std::vector<std::uint16_t> m;
  for (int i = 0; i < 1200; ++i) {  // small: the test also runs under qemu
    r.push_back(range(rng));
    in.push_back(grass(rng));
    m.push_back(0);
    r.push_back(range(rng));
    in.push_back(concrete(rng));
    m.push_back(1);
  }
  const std::vector<std::string> names = {"grass", "concrete"};
  intensity::TrainingOptions opt;
  opt.bin_m = 0.2;
  opt.min_per_bin = 200;
  opt.max_fit_samples = 256;
  const auto model = intensity::train({r, in, m, names}, opt);
  REQUIRE(model);
  const intensity::Classifier classifier(*model);
  IntensitySegmentClassifier adapter(classifier, intensity::Method::likelihood);

  BatchConfig cfg;
  cfg.max_points = 2048;
  cfg.grid = {64, 64};
  cfg.segmenter.felzenszwalb = {0.0F, 300.0F, 20};
  BatchTerrainClassifier batch(scene_camera(), cfg);
  const PointCloud sweep = scene_sweep();
  REQUIRE(batch.run(scene_image(), sweep, camera_from_robot(), adapter));
  const auto labels = batch.point_labels();
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    REQUIRE(labels[i] == (sweep.y_m[i] > 0.0F ? TerrainClass::grass : TerrainClass::concrete));
    CHECK(batch.point_confidence()[i] > 0.0F);
  }
}
