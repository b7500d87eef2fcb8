// The forest's evaluator (random_forest.hpp): the trees flattened into one node array at
// start-up, then a walk per tree and an average, allocation-free.
#include "footing/objects/random_forest.hpp"

#include <algorithm>
#include <cmath>

namespace footing::objects {

Detailed<RandomForest> RandomForest::create(const ForestModel& model) {
  if (auto c = check_forest_model(model); !c) return std::unexpected(c.error());
  RandomForest f;
  f.feature_names_ = model.feature_names;
  f.classes_ = model.classes;
  const std::size_t k = model.classes.size();
  std::size_t nodes = 0;
  std::size_t leaf_values = 0;
  for (const ForestTree& t : model.trees) {
    nodes += t.nodes.size();
    leaf_values += t.leaf_probability.size();
  }
  f.nodes_.reserve(nodes);
  f.leaf_probability_.reserve(leaf_values);
  f.roots_.reserve(model.trees.size());
  for (const ForestTree& t : model.trees) {
    const auto base = static_cast<std::uint32_t>(f.nodes_.size());
    const auto leaf_base = static_cast<std::uint32_t>(f.leaf_probability_.size());
    f.roots_.push_back(base);
    // Depth of each node (children come after their parent, so one pass).
    std::vector<std::uint32_t> depth(t.nodes.size(), 0);
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      ForestNode n = t.nodes[i];
      if (n.feature == kLeafFeature) {
        n.left = leaf_base + n.left * static_cast<std::uint32_t>(k);
        f.max_depth_ = std::max(f.max_depth_, depth[i]);
      } else {
        depth[n.left] = depth[n.right] = depth[i] + 1;
        n.left += base;
        n.right += base;
      }
      f.nodes_.push_back(n);
    }
    f.leaf_probability_.insert(f.leaf_probability_.end(), t.leaf_probability.begin(),
                               t.leaf_probability.end());
  }
  return f;
}

Detailed<RandomForest> RandomForest::load(std::span<const std::uint8_t> bytes) {
  auto model = decode_forest_model(bytes);
  if (!model) return std::unexpected(model.error());
  return create(*model);
}

Detailed<std::vector<std::size_t>> RandomForest::feature_positions(std::span<const std::string> names) const {
  std::vector<std::size_t> out;
  out.reserve(feature_names_.size());
  for (const std::string& wanted : feature_names_) {
    const auto it = std::find(names.begin(), names.end(), wanted);
    if (it == names.end())
      return fail(Error::invalid_argument,
                  "the model's feature '" + wanted + "' is not among the extractor's");
    out.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  return out;
}

Result<ObjectPrediction> RandomForest::predict(std::span<const float> features) const noexcept {
  if (features.size() != feature_names_.size()) return fail(Error::invalid_argument);
  for (const float v : features) {
    if (!std::isfinite(v)) return fail(Error::invalid_argument);
  }
  const std::size_t k = classes_.size();
  std::array<double, kObjectClassCount> sum{};
  const ForestNode* nodes = nodes_.data();
  const float* leaves = leaf_probability_.data();
  for (const std::uint32_t root : roots_) {
    const ForestNode* n = nodes + root;
    while (n->feature != kLeafFeature) {
      n = nodes + (features[n->feature] <= n->threshold ? n->left : n->right);
    }
    const float* p = leaves + n->left;
    for (std::size_t c = 0; c < k; ++c) sum[c] += static_cast<double>(p[c]);
  }
  ObjectPrediction out;
  const double trees = static_cast<double>(roots_.size());
  std::size_t best = 0;
  for (std::size_t c = 0; c < k; ++c) {
    const double p = sum[c] / trees;
    out.probability[static_cast<std::size_t>(classes_[c])] = p;
    if (p > sum[best] / trees) best = c;
  }
  out.label = classes_[best];
  return out;
}

}  // namespace footing::objects
