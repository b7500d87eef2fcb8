// The bench's per-class scores (issue 20): precision, recall and F1 per class, the macro
// F1 over the classes present, the weakest class, and where the report writes them.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "footing/bench/hil/report.hpp"

using namespace footing;
using namespace footing::bench::hil;
namespace fs = std::filesystem;

namespace {

// grass: 90 right, 10 called metal; concrete: 50 right; metal: 5 right, 5 unknown.
ComboResult scored() {
  ComboResult c;
  c.segmenter = pipeline::SegmenterKind::color;
  c.classifier = BenchClassifier::likelihood;
  auto& g = c.per_class[static_cast<std::size_t>(TerrainClass::grass)];
  auto& k = c.per_class[static_cast<std::size_t>(TerrainClass::concrete)];
  auto& m = c.per_class[static_cast<std::size_t>(TerrainClass::metal)];
  g.true_positive = 90;
  g.false_negative = 10;
  k.true_positive = 50;
  m.true_positive = 5;
  m.false_negative = 5;
  m.false_positive = 10;
  c.points = 160;
  c.correct = 145;
  c.unknown = 5;
  return c;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("per-class precision, recall and F1; absent classes are left out", "[hil][classes]") {
  const ComboResult c = scored();
  const ClassQuality metal = class_quality(c, TerrainClass::metal);
  CHECK(metal.present);
  CHECK(metal.precision == Approx(5.0 / 15.0));
  CHECK(metal.recall == Approx(0.5));
  CHECK(metal.f1 == Approx(2.0 * (1.0 / 3.0) * 0.5 / (1.0 / 3.0 + 0.5)));
  const ClassQuality grass = class_quality(c, TerrainClass::grass);
  CHECK(grass.precision == Approx(1.0));
  CHECK(grass.recall == Approx(0.9));
  CHECK_FALSE(class_quality(c, TerrainClass::sand).present);
  // Mean over grass, concrete and metal only.
  CHECK(macro_f1(c) == Approx((grass.f1 + 1.0 + metal.f1) / 3.0));
  REQUIRE(weakest_class(c).has_value());
  CHECK(*weakest_class(c) == TerrainClass::metal);
  CHECK_FALSE(weakest_class(ComboResult{}).has_value());
  // A class labelled but not in the truth scores F1 0.
  ComboResult phantom;
  phantom.per_class[static_cast<std::size_t>(TerrainClass::sand)].false_positive = 3;
  CHECK(class_quality(phantom, TerrainClass::sand).present);
  CHECK(class_quality(phantom, TerrainClass::sand).f1 == 0.0);
}

TEST_CASE("segment sizes: per sweep, median and the median point's segment", "[hil][classes]") {
  ComboResult c;
  CHECK(segment_size_summary(c).median == 0.0);
  c.segment_sizes = {1, 1, 1, 2, 95};  // 100 points in 5 segments over 2 sweeps
  c.sweeps = 2;
  const SegmentSizeSummary z = segment_size_summary(c);
  CHECK(z.per_sweep == 2.5);
  CHECK(z.median == 1.0);
  CHECK(z.point_median == 95.0);  // most points are in the big segment
  c.segment_sizes = {4, 10, 3, 7};
  CHECK(segment_size_summary(c).median == 5.5);
  CHECK(segment_size_summary(c).point_median == 7.0);  // 3+4+7 = 14 of 24 points
}

TEST_CASE("metrics.csv and table.md carry F1, macro-F1 and the weakest class", "[hil][classes][report]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-class-scores-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ScenarioResult r;
  r.scenario = "tiny";
  r.combos = {scored()};
  r.streaming = scored();
  BenchOptions o;
  o.segmenters = {pipeline::SegmenterKind::color};
  o.classifiers = {BenchClassifier::likelihood};
  REQUIRE(write_report(dir.string(), {r}, o).has_value());
  const std::string csv = slurp(dir / "metrics.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  CHECK(header.ends_with(",latency_max_ms,macro_f1,f1_grass,f1_sand,f1_concrete,f1_metal,sweeps,segments_per_sweep,"
                         "segment_median_points,segment_point_median_points"));
  CHECK(csv.find("\ntiny,color,likelihood,0.9062,160,5,") != std::string::npos);
  const std::string md = slurp(dir / "table.md");
  CHECK(md.find("weakest class metal (precision 0.33, recall 0.50, F1 0.40)") != std::string::npos);
  CHECK(md.find("| color | likelihood | 90.6 % |") != std::string::npos);
  CHECK(md.find("| 0.33 / 0.50 / 0.40 |") != std::string::npos);
  const std::string confusion = slurp(dir / "confusion.csv");
  CHECK(confusion.starts_with(
      "scenario,segmenter,classifier,truth,label_unknown,label_grass,label_sand,label_concrete,label_metal\n"));
  fs::remove_all(dir);
}
