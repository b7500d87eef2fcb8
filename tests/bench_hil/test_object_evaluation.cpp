// Issue 19: the bench's object rows (ObjectEvaluation): one row per cluster of the ground
// estimator's obstacle points, with the class most of its returns came from, that object,
// the purity, and only the columns the preamble names.
#include <catch2/catch.hpp>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "footing/bench/hil/object_evaluation.hpp"

using namespace footing;
using namespace footing::bench::hil;

namespace {

struct Sweep {
  PointCloud cloud;
  std::vector<obstacles::GroundLabel> labels;
  std::vector<ObjectClass> truth;
  std::vector<std::int32_t> object;
  Sweep() { cloud.reserve(4096); }
  // A vertical column of points at (x, y): n points 1 cm apart from z 0.05 m up.
  void column(float x, float y, int n, ObjectClass c, std::int32_t obj, obstacles::GroundLabel l) {
    for (int i = 0; i < n; ++i) {
      Point p;
      p.x_m = x;
      p.y_m = y + 0.001F * static_cast<float>(i % 3);
      p.z_m = 0.05F + 0.01F * static_cast<float>(i);
      p.intensity = 1000.0F + static_cast<float>(i);
      p.range_m = 2.0F;
      REQUIRE(cloud.push_back(p));
      labels.push_back(l);
      truth.push_back(c);
      object.push_back(obj);
    }
  }
};

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields(const std::string& l) {
  std::vector<std::string> out;
  std::istringstream in(l);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("object rows: a cluster per object, its majority class, object and purity") {
  Sweep s;
  // A post (object 3) of 40 returns with 10 returns of a bush (object 7) touching it, and
  // 30 returns of a rock (object 5) 1 m away; ground points are not clustered.
  s.column(2.0F, 0.0F, 40, ObjectClass::post, 3, obstacles::GroundLabel::obstacle);
  s.column(2.05F, 0.0F, 10, ObjectClass::bush, 7, obstacles::GroundLabel::obstacle);
  s.column(3.0F, 0.5F, 30, ObjectClass::rock, 5, obstacles::GroundLabel::obstacle);
  s.column(2.5F, -0.5F, 30, ObjectClass::unknown, -1, obstacles::GroundLabel::ground);

  std::ostringstream out;
  out << object_features_preamble(false);
  ObjectMetrics m;
  ObjectEvaluation ev("unit", &out, false, m);
  const obstacles::Plane plane{};  // z = 0
  ev.evaluate_sweep(4, s.cloud, s.labels, plane, s.truth, s.object, {});

  const auto l = lines(out.str());
  REQUIRE(l.size() == 4);  // comment, header, two rows
  CHECK(l[0] == "# footing object features, version 1");
  const auto header = fields(l[1]);
  CHECK(header[0] == "scenario");
  CHECK(header[5] == "class");
  for (const auto& h : header) {
    CHECK(h != "soft_share");  // no soft/hard labels given
    CHECK(h != "red");
  }
  const auto a = fields(l[2]);
  const auto b = fields(l[3]);
  REQUIRE(a.size() == header.size());
  REQUIRE(b.size() == header.size());
  CHECK(a[0] == "unit");
  CHECK(a[1] == "4");
  CHECK(a[3] == "3");  // the post
  CHECK(a[4] == "0.8000");
  CHECK(a[5] == "post");
  CHECK(b[3] == "5");
  CHECK(b[4] == "1.0000");
  CHECK(b[5] == "rock");
  CHECK(m.clusters == 2);
  CHECK(m.rows == 2);
  CHECK(m.members == 80);
  CHECK(m.pure_members == 70);
  CHECK(m.clusters_by_class[static_cast<std::size_t>(ObjectClass::post)] == 1);
  CHECK(m.clusters_by_class[static_cast<std::size_t>(ObjectClass::rock)] == 1);
}

TEST_CASE("object rows: small clusters are dropped and counted, no rows without a stream") {
  Sweep s;
  s.column(2.0F, 0.0F, 3, ObjectClass::post, 1, obstacles::GroundLabel::obstacle);  // below min_points
  s.column(4.0F, 0.0F, 20, ObjectClass::wall, 2, obstacles::GroundLabel::obstacle);
  ObjectMetrics m;
  ObjectEvaluation ev("unit", nullptr, false, m);
  ev.evaluate_sweep(0, s.cloud, s.labels, obstacles::Plane{}, s.truth, s.object, {});
  CHECK(m.sweeps == 1);
  CHECK(m.clusters == 1);
  CHECK(m.small_clusters == 1);
  CHECK(m.small_points == 3);
  CHECK(m.rows == 0);
  CHECK(m.clusters_by_class[static_cast<std::size_t>(ObjectClass::wall)] == 1);
}

TEST_CASE("object rows: with soft/hard labels the soft share is a column") {
  const std::string p = object_features_preamble(true);
  CHECK(p.find(",soft_share") != std::string::npos);
  CHECK(object_features_preamble(false).find(",soft_share") == std::string::npos);
}
