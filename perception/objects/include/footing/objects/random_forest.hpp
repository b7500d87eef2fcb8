// The object classifier's random forest (issue 19; seed 003, chapter 6): trained by
// sklearn's RandomForestClassifier in perception/objects/tools/footing_train_objects.py,
// stored as a versioned, checksummed file (docs/file-formats.md, "Object forest file") and
// evaluated here in memory: each tree walked from its root to a leaf, the leaves' class
// probabilities averaged over the trees as sklearn's predict_proba does, the class the
// argmax (the first of equal ones, in the model's ascending class order, as numpy's).
//
// ForestModel is the file's content as plain data (encode/decode/check, not real-time:
// they allocate). RandomForest is the evaluator built from it once at start-up: one flat
// node array for all trees; predict() allocates nothing, throws nothing and touches only
// the nodes on its paths. Read-only once built; safe to share between threads.
//
// The model does not know the feature extractor's order: it stores its feature count and
// names, and predict() refuses a vector of another length. The caller maps its features
// to the model's names once, at start-up.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/core/object_class.hpp"

namespace footing::objects {

inline constexpr std::uint32_t kForestFormatVersion = 1;
// Limits checked on load, before anything of that size is allocated: a file that claims
// more is refused. 200 trees of a few thousand nodes is the paper's largest forest.
inline constexpr std::uint32_t kMaxForestTrees = 1000;
inline constexpr std::uint32_t kMaxTreeNodes = 1'000'000;
inline constexpr std::uint64_t kMaxForestNodes = 20'000'000;
inline constexpr std::uint32_t kMaxTreeDepth = 64;  // edges from the root to the deepest leaf
inline constexpr std::size_t kMaxForestFeatures = 256;
inline constexpr std::size_t kMaxFeatureNameBytes = 64;
inline constexpr std::size_t kMaxForestNoteBytes = 4096;
inline constexpr std::uint16_t kLeafFeature = 0xFFFF;  // a node's feature field: a leaf

// One node of a tree. Internal: x[feature] <= threshold goes to `left`, else (greater) to
// `right`; both children come after the node in its tree (sklearn's depth-first order),
// so a tree has no cycle. Leaf: feature == kLeafFeature, `left` is the leaf's row in the
// tree's leaf_probability table, right and threshold 0. The threshold is a float: sklearn
// compares the float32 feature with a double threshold, and for a float x, x <= t holds
// exactly when x <= the largest float not above t, which is what the trainer writes.
struct ForestNode {
  std::uint16_t feature = kLeafFeature;
  float threshold = 0.0F;
  std::uint32_t left = 0;
  std::uint32_t right = 0;
};

struct ForestTree {
  std::vector<ForestNode> nodes;        // nodes[0] is the root
  std::vector<float> leaf_probability;  // leaves x classes, row-major; each row sums to 1
};

struct ForestModel {
  std::vector<std::string> feature_names;  // the order predict() expects
  std::vector<ObjectClass> classes;        // ascending (sklearn's classes_); 2..7 of them
  std::vector<ForestTree> trees;
  // How it was trained (reported, not used): rows, sklearn's random_state, the
  // cross-validated accuracy (NaN: none), a free note (training files, sklearn's version).
  std::uint32_t training_rows = 0;
  std::uint32_t seed = 0;
  double cv_accuracy = 0.0;
  std::string note;
};

// The content is usable: 1..256 distinct feature names of 1..64 printable ASCII bytes
// without a comma; 2..7 classes, strictly ascending, each an ObjectClass; 1..1000 trees;
// each tree 1..1,000,000 nodes, every internal node's feature < the feature count, its
// threshold finite, its children in range and after it, every node but the root the child
// of exactly one node, depth <= 64; each leaf's row used once, its probabilities finite, in
// [0, 1], summing to 1 within 1e-4. invalid_argument, the message naming the tree and node.
[[nodiscard]] Detailed<void> check_forest_model(const ForestModel& model);

// The file: magic FTRF, version, payload size, CRC-32 of the payload, then the payload
// (docs/file-formats.md, "Object forest file"). Encode does not check.
[[nodiscard]] std::vector<std::uint8_t> encode_forest_model(const ForestModel& model);

// Refuses with a code and a message the caller prefixes with the file's name: truncated
// (shorter than the header or the payload it promises, or a section cut short), parse_error
// (another magic, trailing bytes, a reserved field not 0), version_mismatch,
// checksum_mismatch (a corrupted byte), invalid_argument (a count beyond the limits, and
// whatever check_forest_model() refuses: a good CRC says the bytes are as written, not that
// the writer was right).
[[nodiscard]] Detailed<ForestModel> decode_forest_model(std::span<const std::uint8_t> bytes);

// predict()'s answer: the probability of every ObjectClass (indexed by its number; 0 for a
// class the model does not have) and the most probable class.
struct ObjectPrediction {
  ObjectClass label = ObjectClass::unknown;
  std::array<double, kObjectClassCount> probability{};
};

class RandomForest {
 public:
  // From a model that passes check_forest_model() (it is run again here).
  [[nodiscard]] static Detailed<RandomForest> create(const ForestModel& model);
  // decode_forest_model() + create().
  [[nodiscard]] static Detailed<RandomForest> load(std::span<const std::uint8_t> bytes);

  // The class probabilities of one object, sklearn's predict_proba: each tree's leaf
  // probabilities summed (in double) and divided by the tree count. `features` in the
  // model's order (feature_names()). invalid_argument when its length is not the model's
  // feature count, or when a value is NaN or infinite: sklearn 1.2 refuses those at
  // training and prediction alike, so the forest has no rule for them and does not guess
  // (the caller counts the refusal and reports the object as unknown). No allocation.
  [[nodiscard]] Result<ObjectPrediction> predict(std::span<const float> features) const noexcept;

  // Where each of the model's features is in a caller's feature vector: for the names the
  // caller's extractor produces, in its order, out[j] is the position of the model's
  // feature j. invalid_argument naming the first model feature the caller lacks. For
  // start-up (allocates): the caller then gathers its values in the model's order.
  [[nodiscard]] Detailed<std::vector<std::size_t>> feature_positions(
      std::span<const std::string> names) const;

  [[nodiscard]] std::size_t feature_count() const noexcept { return feature_names_.size(); }
  [[nodiscard]] const std::vector<std::string>& feature_names() const noexcept { return feature_names_; }
  [[nodiscard]] const std::vector<ObjectClass>& classes() const noexcept { return classes_; }
  [[nodiscard]] std::size_t tree_count() const noexcept { return roots_.size(); }
  [[nodiscard]] std::size_t node_count() const noexcept { return nodes_.size(); }
  [[nodiscard]] std::uint32_t max_depth() const noexcept { return max_depth_; }

 private:
  RandomForest() = default;
  std::vector<std::string> feature_names_;
  std::vector<ObjectClass> classes_;
  // All trees' nodes; an internal node's children and a leaf's `left` (here: the offset of
  // its first probability in leaf_probability_) are indexes into the whole forest.
  std::vector<ForestNode> nodes_;
  std::vector<std::uint32_t> roots_;
  std::vector<float> leaf_probability_;
  std::uint32_t max_depth_ = 0;
};

}  // namespace footing::objects
