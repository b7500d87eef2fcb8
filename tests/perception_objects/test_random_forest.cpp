// The object forest file (random_forest.hpp; docs/file-formats.md, "Object forest file")
// and its evaluator. The match with sklearn's predict_proba is object_forest_cli_test.py's.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "alloc_counter.hpp"
#include "footing/core/le_bytes.hpp"
#include "footing/objects/random_forest.hpp"

using namespace footing;
using namespace footing::objects;

namespace {

ForestNode split(std::uint16_t feature, float threshold, std::uint32_t left, std::uint32_t right) {
  return ForestNode{feature, threshold, left, right};
}
ForestNode leaf(std::uint32_t row) {
  return ForestNode{kLeafFeature, 0.0F, row, 0};
}

// Two features (height_m, width_m), three classes (post, bush, wall), two trees:
//   tree 0: height <= 1.0 ? (width <= 0.3 ? post-ish : bush) : wall
//   tree 1: width <= 0.5 ? post : wall
ForestModel two_tree_model() {
  ForestModel m;
  m.feature_names = {"height_m", "width_m"};
  m.classes = {ObjectClass::post, ObjectClass::bush, ObjectClass::wall};
  ForestTree t0;
  t0.nodes = {split(0, 1.0F, 1, 4), split(1, 0.3F, 2, 3), leaf(0), leaf(1), leaf(2)};
  t0.leaf_probability = {0.75F, 0.25F, 0.0F, 0.0F, 1.0F, 0.0F, 0.0F, 0.0F, 1.0F};
  ForestTree t1;
  t1.nodes = {split(1, 0.5F, 1, 2), leaf(0), leaf(1)};
  t1.leaf_probability = {1.0F, 0.0F, 0.0F, 0.0F, 0.0F, 1.0F};
  m.trees = {t0, t1};
  m.training_rows = 12;
  m.seed = 3;
  m.cv_accuracy = 0.9;
  m.note = "by hand";
  return m;
}

DetailedError decode_error(const ForestModel& m) {
  const auto r = decode_forest_model(encode_forest_model(m));
  REQUIRE_FALSE(r);
  return r.error();
}

}  // namespace

TEST_CASE("an object forest survives encode and decode unchanged") {
  const ForestModel m = two_tree_model();
  REQUIRE(check_forest_model(m));
  const auto bytes = encode_forest_model(m);
  CHECK(std::memcmp(bytes.data(), "FTRF", 4) == 0);
  const auto back = decode_forest_model(bytes);
  REQUIRE(back);
  CHECK(back->feature_names == m.feature_names);
  CHECK(back->classes == m.classes);
  REQUIRE(back->trees.size() == 2);
  for (std::size_t t = 0; t < 2; ++t) {
    REQUIRE(back->trees[t].nodes.size() == m.trees[t].nodes.size());
    for (std::size_t i = 0; i < m.trees[t].nodes.size(); ++i) {
      CHECK(back->trees[t].nodes[i].feature == m.trees[t].nodes[i].feature);
      CHECK(back->trees[t].nodes[i].threshold == m.trees[t].nodes[i].threshold);
      CHECK(back->trees[t].nodes[i].left == m.trees[t].nodes[i].left);
      CHECK(back->trees[t].nodes[i].right == m.trees[t].nodes[i].right);
    }
    CHECK(back->trees[t].leaf_probability == m.trees[t].leaf_probability);
  }
  CHECK(back->training_rows == 12);
  CHECK(back->seed == 3);
  CHECK(back->cv_accuracy == 0.9);
  CHECK(back->note == "by hand");
  CHECK(encode_forest_model(*back) == bytes);
}

TEST_CASE("an object forest file cut anywhere is refused") {
  const auto bytes = encode_forest_model(two_tree_model());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const auto r = decode_forest_model(std::span(bytes).first(n));
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Error::truncated);
  }
}

TEST_CASE("an object forest file with any bit flipped is refused") {
  const auto bytes = encode_forest_model(two_tree_model());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto b = bytes;
      b[i] ^= static_cast<std::uint8_t>(1U << bit);
      const auto r = decode_forest_model(b);
      REQUIRE_FALSE(r);
      if (i >= 16) CHECK(r.error().code == Error::checksum_mismatch);
    }
  }
}

TEST_CASE("an object forest file's header faults are named") {
  auto bytes = encode_forest_model(two_tree_model());
  auto b = bytes;
  b[0] = 'X';
  CHECK(decode_forest_model(b).error().code == Error::parse_error);
  b = bytes;
  b[4] = 2;
  CHECK(decode_forest_model(b).error().code == Error::version_mismatch);
  b = bytes;
  b.push_back(0);
  CHECK(decode_forest_model(b).error().code == Error::parse_error);
  const auto crc = decode_forest_model([&] {
    auto c = bytes;
    c.back() ^= 0x10;
    return c;
  }());
  CHECK(crc.error().message.starts_with("crc mismatch: stored 0x"));
}

TEST_CASE("absurd forest content with a valid CRC is refused, naming tree and node") {
  SECTION("child index out of range") {
    auto m = two_tree_model();
    m.trees[1].nodes[0].right = 3;
    const auto e = decode_error(m);
    CHECK(e.code == Error::invalid_argument);
    CHECK(e.message.find("tree 1: node 0: child 3") != std::string::npos);
  }
  SECTION("a cycle: a child before its parent") {
    auto m = two_tree_model();
    m.trees[0].nodes[1].left = 0;
    CHECK(decode_error(m).message.find("tree 0: node 1: child 0 not after the node") != std::string::npos);
  }
  SECTION("a node that is two nodes' child") {
    auto m = two_tree_model();
    m.trees[0].nodes[1].right = 4;
    m.trees[0].nodes[1].left = 3;
    const auto e = decode_error(m);
    CHECK(e.code == Error::invalid_argument);
  }
  SECTION("feature index >= the feature count") {
    auto m = two_tree_model();
    m.trees[0].nodes[1].feature = 2;
    CHECK(decode_error(m).message.find("tree 0: node 1: feature 2 outside 0..1") != std::string::npos);
  }
  SECTION("NaN threshold") {
    auto m = two_tree_model();
    m.trees[0].nodes[0].threshold = std::numeric_limits<float>::quiet_NaN();
    CHECK(decode_error(m).message.find("tree 0: node 0: threshold is not finite") != std::string::npos);
  }
  SECTION("leaf probabilities that do not sum to 1") {
    auto m = two_tree_model();
    m.trees[1].leaf_probability[0] = 0.5F;
    CHECK(decode_error(m).message.find("tree 1: leaf row 0") != std::string::npos);
  }
  SECTION("a leaf row used twice") {
    auto m = two_tree_model();
    m.trees[1].nodes[2].left = 0;
    CHECK(decode_error(m).message.find("used twice") != std::string::npos);
  }
  SECTION("classes not ascending, or not an ObjectClass") {
    auto m = two_tree_model();
    m.classes = {ObjectClass::wall, ObjectClass::bush, ObjectClass::post};
    CHECK(decode_error(m).code == Error::invalid_argument);
    m.classes = {ObjectClass::post, ObjectClass::bush, static_cast<ObjectClass>(9)};
    CHECK(decode_error(m).message.find("is no ObjectClass") != std::string::npos);
  }
  SECTION("feature names twice or empty") {
    auto m = two_tree_model();
    m.feature_names = {"height_m", "height_m"};
    CHECK(decode_error(m).message.find("listed twice") != std::string::npos);
    m.feature_names = {"height_m", ""};
    CHECK(decode_error(m).code == Error::invalid_argument);
  }
  SECTION("too deep") {
    ForestModel m = two_tree_model();
    ForestTree t;  // a chain of kMaxTreeDepth + 1 splits
    for (std::uint32_t i = 0; i <= kMaxTreeDepth; ++i) {
      t.nodes.push_back(split(0, 0.0F, 2 * i + 1, 2 * i + 2));
      t.nodes.push_back(leaf(i));
      t.leaf_probability.insert(t.leaf_probability.end(), {1.0F, 0.0F, 0.0F});
    }
    // Node 2i splits to leaf 2i+1 and to node 2i+2; the last leaf is 65 edges deep.
    t.nodes.push_back(leaf(kMaxTreeDepth + 1));
    t.leaf_probability.insert(t.leaf_probability.end(), {1.0F, 0.0F, 0.0F});
    m.trees.push_back(t);
    CHECK(decode_error(m).message.find("deeper than 64") != std::string::npos);
  }
}

TEST_CASE("counts beyond the limits are refused before allocating") {
  const auto bytes = encode_forest_model(two_tree_model());
  // Payload offset 4: u32 tree count; the first tree's node count follows the 26-byte
  // description, the 7-byte note, 3 classes and the names (1 + 8, 1 + 7).
  const auto patched = [&](std::size_t at, std::uint32_t v) {
    auto b = bytes;
    for (std::size_t i = 0; i < 4; ++i) b[16 + at + i] = static_cast<std::uint8_t>(v >> (8 * i));
    const std::uint32_t crc = le_bytes::crc32(std::span(b).subspan(16));
    for (std::size_t i = 0; i < 4; ++i) b[12 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
    return decode_forest_model(b);
  };
  const auto trees = patched(4, 0x80000000U);
  REQUIRE_FALSE(trees);
  CHECK(trees.error().message == "tree count 2147483648 outside 1..1000");
  const std::size_t first_tree = 26 + 7 + 3 + 9 + 8;
  const auto nodes = patched(first_tree, 999'999);
  REQUIRE_FALSE(nodes);
  CHECK(nodes.error().code == Error::truncated);
  CHECK(nodes.error().message.starts_with("tree 0: 999999 nodes and 3 leaves need"));
  const auto huge = patched(first_tree, 0xFFFFFFFFU);
  REQUIRE_FALSE(huge);
  CHECK(huge.error().message == "tree 0: 4294967295 nodes, outside 1..1000000");
}

TEST_CASE("the forest averages its trees' leaf probabilities and takes the argmax") {
  const auto forest = RandomForest::load(encode_forest_model(two_tree_model()));
  REQUIRE(forest);
  CHECK(forest->tree_count() == 2);
  CHECK(forest->node_count() == 8);
  CHECK(forest->max_depth() == 2);
  CHECK(forest->feature_count() == 2);
  const auto p = [&](float height_m, float width_m) {
    const float x[] = {height_m, width_m};
    const auto r = forest->predict(x);
    REQUIRE(r);
    return *r;
  };
  // tree 0 leaf 0 (0.75 post, 0.25 bush) + tree 1 post.
  auto a = p(0.5F, 0.2F);
  CHECK(a.label == ObjectClass::post);
  CHECK(a.probability[static_cast<std::size_t>(ObjectClass::post)] == 0.875);
  CHECK(a.probability[static_cast<std::size_t>(ObjectClass::bush)] == 0.125);
  CHECK(a.probability[static_cast<std::size_t>(ObjectClass::wall)] == 0.0);
  CHECK(a.probability[static_cast<std::size_t>(ObjectClass::rock)] == 0.0);
  // tree 0 bush + tree 1 wall: a tie, the first class in ascending order wins (numpy).
  auto b = p(0.5F, 0.6F);
  CHECK(b.probability[static_cast<std::size_t>(ObjectClass::bush)] == 0.5);
  CHECK(b.probability[static_cast<std::size_t>(ObjectClass::wall)] == 0.5);
  CHECK(b.label == ObjectClass::bush);
  // A value equal to the threshold goes left (x <= t), as sklearn's.
  CHECK(p(1.0F, 0.3F).probability[static_cast<std::size_t>(ObjectClass::post)] == 0.875);
  CHECK(p(std::nextafter(1.0F, 2.0F), 0.6F).label == ObjectClass::wall);
}

TEST_CASE("the forest refuses a feature vector of another length or with NaN, and allocates nothing") {
  const auto forest = RandomForest::load(encode_forest_model(two_tree_model()));
  REQUIRE(forest);
  const float three[] = {1.0F, 2.0F, 3.0F};
  CHECK(forest->predict(three).error() == Error::invalid_argument);
  CHECK(forest->predict(std::span<const float>()).error() == Error::invalid_argument);
  const float nan[] = {std::numeric_limits<float>::quiet_NaN(), 0.2F};
  CHECK(forest->predict(nan).error() == Error::invalid_argument);
  const float inf[] = {0.5F, std::numeric_limits<float>::infinity()};
  CHECK(forest->predict(inf).error() == Error::invalid_argument);
  const float ok[] = {0.5F, 0.2F};
  footing::test::AllocationCounter counter;
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) sum += forest->predict(ok)->probability[1];
  CHECK(counter.allocations() == 0);
  CHECK(sum == Approx(87.5));
}

TEST_CASE("the forest says where its features are in an extractor's vector") {
  const auto forest = RandomForest::load(encode_forest_model(two_tree_model()));
  REQUIRE(forest);
  const std::vector<std::string> extractor = {"points", "width_m", "planarity", "height_m"};
  const auto pos = forest->feature_positions(extractor);
  REQUIRE(pos);
  CHECK(*pos == std::vector<std::size_t>{3, 1});
  const std::vector<std::string> lacking = {"points", "height_m"};
  const auto e = forest->feature_positions(lacking);
  REQUIRE_FALSE(e);
  CHECK(e.error().message == "the model's feature 'width_m' is not among the extractor's");
}
