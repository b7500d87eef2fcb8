// The object forest's checks and its file encoding (random_forest.hpp; layout in
// docs/file-formats.md, "Object forest file"). Every field little-endian through
// Boost.Endian, the CRC Boost's crc_32_type (le_bytes.hpp), as the obstacle model's file.
// The Python writer (tools/footing_train_objects.py) writes the same bytes.
#include <bit>
#include <cmath>

#include "footing/core/framed_file.hpp"
#include "footing/core/le_bytes.hpp"
#include "footing/objects/random_forest.hpp"

namespace footing::objects {
namespace {

constexpr FileFrame kFrame{{'F', 'T', 'R', 'F'}, kForestFormatVersion, "an object forest"};  // framed_file.hpp
constexpr std::size_t kNodeBytes = 14;    // u16 feature, f32 threshold, u32 left, u32 right
constexpr double kLeafSumTolerance = 1e-4;

using le_bytes::Reader;
using le_bytes::Writer;

std::unexpected<DetailedError> invalid(std::string message) {
  return fail(Error::invalid_argument, std::move(message));
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxFeatureNameBytes) return false;
  for (const char c : s) {
    if (c < 0x21 || c > 0x7E || c == ',') return false;
  }
  return true;
}

bool valid_class(std::uint8_t v) {
  return v < kObjectClassCount;
}

Detailed<void> check_tree(const ForestTree& t, std::size_t tree, std::size_t features, std::size_t classes) {
  const std::string where = "tree " + std::to_string(tree) + ": ";
  const std::size_t n = t.nodes.size();
  if (n == 0 || n > kMaxTreeNodes)
    return invalid(where + std::to_string(n) + " nodes, outside 1.." + std::to_string(kMaxTreeNodes));
  std::size_t leaves = 0;
  for (const ForestNode& node : t.nodes) leaves += node.feature == kLeafFeature ? 1U : 0U;
  if (t.leaf_probability.size() != leaves * classes) {
    return invalid(where + std::to_string(t.leaf_probability.size()) + " leaf probabilities for " +
                   std::to_string(leaves) + " leaves of " + std::to_string(classes) + " classes");
  }
  // Children after their parent: one pass in index order sees every parent before its
  // children, so the depth and "child of exactly one node" are known when a node is reached.
  std::vector<std::uint8_t> depth(n, 0);
  std::vector<std::uint8_t> is_child(n, 0);
  std::vector<std::uint8_t> leaf_used(leaves, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const ForestNode& node = t.nodes[i];
    const std::string at = where + "node " + std::to_string(i) + ": ";
    if (i > 0 && is_child[i] == 0) return invalid(at + "is no node's child");
    if (node.feature == kLeafFeature) {
      if (node.left >= leaves)
        return invalid(at + "leaf row " + std::to_string(node.left) + " outside 0.." +
                       std::to_string(leaves - 1));
      if (leaf_used[node.left] != 0)
        return invalid(at + "leaf row " + std::to_string(node.left) + " used twice");
      leaf_used[node.left] = 1;
      if (node.right != 0 || std::bit_cast<std::uint32_t>(node.threshold) != 0)
        return invalid(at + "leaf with a right child or a threshold");
      continue;
    }
    if (node.feature >= features)
      return invalid(at + "feature " + std::to_string(node.feature) + " outside 0.." +
                     std::to_string(features - 1));
    if (!std::isfinite(node.threshold)) return invalid(at + "threshold is not finite");
    for (const std::uint32_t c : {node.left, node.right}) {
      if (c <= i || c >= n)
        return invalid(at + "child " + std::to_string(c) + " not after the node and below " +
                       std::to_string(n));
      if (is_child[c] != 0)
        return invalid(at + "child " + std::to_string(c) + " is already another node's child");
      is_child[c] = 1;
      depth[c] = static_cast<std::uint8_t>(depth[i] + 1);
      if (depth[c] > kMaxTreeDepth) return invalid(at + "deeper than " + std::to_string(kMaxTreeDepth));
    }
  }
  for (std::size_t l = 0; l < leaves; ++l) {
    double sum = 0.0;
    for (std::size_t c = 0; c < classes; ++c) {
      const float p = t.leaf_probability[l * classes + c];
      if (!(std::isfinite(p) && p >= 0.0F && p <= 1.0F))
        return invalid(where + "leaf row " + std::to_string(l) + ": probability outside [0, 1]");
      sum += static_cast<double>(p);
    }
    if (std::abs(sum - 1.0) > kLeafSumTolerance)
      return invalid(where + "leaf row " + std::to_string(l) + ": probabilities sum to " +
                     std::to_string(sum));
  }
  return {};
}

}  // namespace

Detailed<void> check_forest_model(const ForestModel& m) {
  const std::size_t d = m.feature_names.size();
  if (d == 0 || d > kMaxForestFeatures)
    return invalid("feature count " + std::to_string(d) + " outside 1.." +
                   std::to_string(kMaxForestFeatures));
  for (std::size_t j = 0; j < d; ++j) {
    if (!valid_name(m.feature_names[j]))
      return invalid("feature " + std::to_string(j) + ": name is not 1..64 printable bytes without a comma");
    for (std::size_t i = 0; i < j; ++i) {
      if (m.feature_names[i] == m.feature_names[j])
        return invalid("feature '" + m.feature_names[j] + "' listed twice");
    }
  }
  const std::size_t k = m.classes.size();
  if (k < 2 || k > kObjectClassCount)
    return invalid("class count " + std::to_string(k) + " outside 2.." + std::to_string(kObjectClassCount));
  for (std::size_t c = 0; c < k; ++c) {
    const auto v = static_cast<std::uint8_t>(m.classes[c]);
    if (!valid_class(v))
      return invalid("class " + std::to_string(c) + ": " + std::to_string(v) + " is no ObjectClass");
    if (c > 0 && v <= static_cast<std::uint8_t>(m.classes[c - 1]))
      return invalid("classes not strictly ascending at " + std::to_string(c));
  }
  if (m.trees.empty() || m.trees.size() > kMaxForestTrees) {
    return invalid("tree count " + std::to_string(m.trees.size()) + " outside 1.." +
                   std::to_string(kMaxForestTrees));
  }
  std::uint64_t total = 0;
  for (std::size_t t = 0; t < m.trees.size(); ++t) {
    total += m.trees[t].nodes.size();
    if (total > kMaxForestNodes)
      return invalid("more than " + std::to_string(kMaxForestNodes) + " nodes in all");
    if (auto c = check_tree(m.trees[t], t, d, k); !c) return c;
  }
  if (m.note.size() > kMaxForestNoteBytes)
    return invalid("note of " + std::to_string(m.note.size()) + " bytes, more than " +
                   std::to_string(kMaxForestNoteBytes));
  return {};
}

std::vector<std::uint8_t> encode_forest_model(const ForestModel& m) {
  std::vector<std::uint8_t> payload;
  Writer w(payload);
  w.u8(static_cast<std::uint8_t>(m.classes.size()));
  w.u8(0);  // reserved
  w.u16(static_cast<std::uint16_t>(m.feature_names.size()));
  w.u32(static_cast<std::uint32_t>(m.trees.size()));
  w.u32(m.training_rows);
  w.u32(m.seed);
  w.f64(m.cv_accuracy);
  w.u16(static_cast<std::uint16_t>(m.note.size()));
  w.bytes(m.note);
  for (const ObjectClass c : m.classes) w.u8(static_cast<std::uint8_t>(c));
  for (const std::string& name : m.feature_names) {
    w.u8(static_cast<std::uint8_t>(name.size()));
    w.bytes(name);
  }
  for (const ForestTree& t : m.trees) {
    std::uint32_t leaves = 0;
    for (const ForestNode& n : t.nodes) leaves += n.feature == kLeafFeature ? 1U : 0U;
    w.u32(static_cast<std::uint32_t>(t.nodes.size()));
    w.u32(leaves);
    for (const ForestNode& n : t.nodes) {
      w.u16(n.feature);
      w.u32(std::bit_cast<std::uint32_t>(n.threshold));
      w.u32(n.left);
      w.u32(n.right);
    }
    for (const float p : t.leaf_probability) w.u32(std::bit_cast<std::uint32_t>(p));
  }
  return frame_file(kFrame, payload);
}

Detailed<ForestModel> decode_forest_model(std::span<const std::uint8_t> bytes) {
  auto framed = unframe_file(kFrame, bytes);
  if (!framed) return std::unexpected(framed.error());
  const auto payload = *framed;

  Reader r(payload);
  ForestModel m;
  const std::size_t k = r.u8();
  const std::uint8_t reserved = r.u8();
  const std::size_t d = r.u16();
  const std::size_t trees = r.u32();
  m.training_rows = r.u32();
  m.seed = r.u32();
  m.cv_accuracy = r.f64();
  const std::size_t note_bytes = r.u16();
  m.note = r.str(note_bytes);
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the forest's description");
  if (reserved != 0)
    return fail(Error::parse_error, "reserved byte is " + std::to_string(reserved) + ", not 0");
  if (note_bytes > kMaxForestNoteBytes)
    return invalid("note of " + std::to_string(note_bytes) + " bytes, more than " +
                   std::to_string(kMaxForestNoteBytes));
  if (k < 2 || k > kObjectClassCount)
    return invalid("class count " + std::to_string(k) + " outside 2.." + std::to_string(kObjectClassCount));
  if (d == 0 || d > kMaxForestFeatures)
    return invalid("feature count " + std::to_string(d) + " outside 1.." +
                   std::to_string(kMaxForestFeatures));
  if (trees == 0 || trees > kMaxForestTrees)
    return invalid("tree count " + std::to_string(trees) + " outside 1.." + std::to_string(kMaxForestTrees));
  for (std::size_t c = 0; c < k; ++c) {
    const std::uint8_t v = r.u8();
    if (!valid_class(v))
      return invalid("class " + std::to_string(c) + ": " + std::to_string(v) + " is no ObjectClass");
    m.classes.push_back(static_cast<ObjectClass>(v));
  }
  for (std::size_t j = 0; j < d; ++j) {
    const std::size_t len = r.u8();
    m.feature_names.push_back(r.str(len));
  }
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the classes or feature names");
  std::uint64_t total = 0;
  m.trees.resize(trees);
  for (std::size_t t = 0; t < trees; ++t) {
    const std::string where = "tree " + std::to_string(t) + ": ";
    const std::uint32_t n = r.u32();
    const std::uint32_t leaves = r.u32();
    if (!r.ok()) return fail(Error::truncated, where + "payload ends before its node count");
    if (n == 0 || n > kMaxTreeNodes)
      return invalid(where + std::to_string(n) + " nodes, outside 1.." + std::to_string(kMaxTreeNodes));
    if (leaves == 0 || leaves > n)
      return invalid(where + std::to_string(leaves) + " leaves for " + std::to_string(n) + " nodes");
    total += n;
    if (total > kMaxForestNodes)
      return invalid("more than " + std::to_string(kMaxForestNodes) + " nodes in all");
    // The sizes are known: check the bytes are there before allocating for them.
    const std::uint64_t need = std::uint64_t{n} * kNodeBytes + std::uint64_t{leaves} * k * 4;
    if (r.remaining() < need) {
      return fail(Error::truncated, where + std::to_string(n) + " nodes and " + std::to_string(leaves) +
                                        " leaves need " + std::to_string(need) + " bytes, " +
                                        std::to_string(r.remaining()) + " left");
    }
    ForestTree& tree = m.trees[t];
    tree.nodes.resize(n);
    for (ForestNode& node : tree.nodes) {
      node.feature = r.u16();
      node.threshold = std::bit_cast<float>(r.u32());
      node.left = r.u32();
      node.right = r.u32();
    }
    tree.leaf_probability.resize(std::size_t{leaves} * k);
    for (float& p : tree.leaf_probability) p = std::bit_cast<float>(r.u32());
  }
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the trees");
  if (r.remaining() != 0)
    return fail(Error::parse_error, std::to_string(r.remaining()) + " bytes after the last tree");
  if (auto c = check_forest_model(m); !c) return std::unexpected(c.error());
  return m;
}

}  // namespace footing::objects
