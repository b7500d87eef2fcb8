// The objects of each sweep: clusters, features and truth (object_evaluation.hpp).
#include "footing/bench/hil/object_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace footing::bench::hil {

namespace {

constexpr std::size_t kMaxPoints = 32768;  // ObstacleEvaluation's sweep capacity

objects::ClusterConfig cluster_config() {
  objects::ClusterConfig c;
  c.max_points = kMaxPoints;
  return c;  // 003's 0.2 m radius, the clusterer's other defaults (docs/objects.md)
}

objects::ObjectFeatureConfig feature_config() {
  objects::ObjectFeatureConfig c;
  c.max_points = kMaxPoints;
  return c;
}

// Whether a feature is a column of the rows (object_evaluation.hpp: colour never, the soft
// share only with the soft/hard classifier's labels).
bool written(objects::ObjectFeature f, bool with_soft_share) noexcept {
  using F = objects::ObjectFeature;
  if (f == F::red || f == F::green || f == F::blue) return false;
  if (f == F::soft_share) return with_soft_share;
  return true;
}

}  // namespace

std::string object_features_preamble(bool with_soft_share) {
  std::string s = "# footing object features, version 1\nscenario,sweep,cluster,object,purity,class";
  const auto& names = objects::object_feature_names();
  for (std::size_t f = 0; f < objects::kObjectFeatureCount; ++f) {
    if (written(static_cast<objects::ObjectFeature>(f), with_soft_share)) s += "," + std::string(names[f]);
  }
  return s + '\n';
}

ObjectEvaluation::ObjectEvaluation(std::string scenario, std::ostream* features, bool with_soft_share,
                                   ObjectMetrics& metrics)
    : scenario_(std::move(scenario)),
      out_(features),
      with_soft_share_(with_soft_share),
      m_(metrics),
      clusterer_(cluster_config()),
      extractor_(feature_config()) {
  m_.evaluated = true;
}

void ObjectEvaluation::evaluate_sweep(std::int64_t sweep, const PointCloud& cloud,
                                      std::span<const obstacles::GroundLabel> labels,
                                      const obstacles::Plane& plane, std::span<const ObjectClass> truth,
                                      std::span<const std::int32_t> object,
                                      std::span<const obstacles::ObstacleKind> kinds) {
  const auto summary = clusterer_.cluster(cloud, labels);
  if (!summary) {
    ++m_.refused_sweeps;
    return;
  }
  ++m_.sweeps;
  m_.clusters += summary->clusters;
  m_.small_clusters += summary->small_clusters;
  m_.small_points += summary->small_points;
  m_.large_clusters += summary->large_clusters;
  m_.overflow_clusters += summary->overflow_clusters;
  m_.invalid_points += summary->invalid;
  const auto clusters = clusterer_.clusters();
  char buf[64];
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    const auto members = clusterer_.members(clusters[c]);
    // The truth: the object (class and index) most of the members came from.
    std::array<std::uint32_t, kObjectClassCount> by_class{};
    for (const std::uint32_t i : members) ++by_class[static_cast<std::size_t>(truth[i])];
    const auto best =
        static_cast<std::size_t>(std::max_element(by_class.begin(), by_class.end()) - by_class.begin());
    const auto cls = static_cast<ObjectClass>(best);
    // Of that class, the most frequent object index (two objects of one class can touch);
    // a cluster of ground or grass returns has no object, its purity is the class's share.
    std::int32_t obj = -1;
    std::uint32_t obj_count = by_class[best];
    if (cls != ObjectClass::unknown) {
      obj_count = 0;
      counts_.clear();
      for (const std::uint32_t i : members) {
        if (truth[i] != cls) continue;
        const std::uint32_t n = ++counts_[object[i]];
        if (n > obj_count || (n == obj_count && object[i] < obj)) {
          obj_count = n;
          obj = object[i];
        }
      }
    }
    m_.members += members.size();
    m_.pure_members += obj_count;
    ++m_.clusters_by_class[best];

    objects::ObjectFeatureInput in;
    in.cloud = &cloud;
    in.members = members;
    in.ground = &plane;
    if (with_soft_share_) in.kind = kinds;
    const auto f = extractor_.compute(in);
    if (!f) {
      ++m_.feature_failures;
      continue;
    }
    if (out_ == nullptr) continue;
    const auto v = f->vector();
    bool finite = true;
    for (std::size_t k = 0; k < objects::kObjectFeatureCount; ++k) {
      if (written(static_cast<objects::ObjectFeature>(k), with_soft_share_))
        finite = finite && std::isfinite(v[k]);
    }
    if (!finite) {  // e.g. no soft share in a sweep the soft/hard classifier did not label
      ++m_.rows_not_finite;
      continue;
    }
    std::ostream& o = *out_;
    std::snprintf(buf, sizeof buf, ",%.4f",
                  static_cast<double>(obj_count) / static_cast<double>(members.size()));
    o << scenario_ << ',' << sweep << ',' << c << ',' << obj << buf
      << ',' << to_string(cls);
    for (std::size_t k = 0; k < objects::kObjectFeatureCount; ++k) {
      if (!written(static_cast<objects::ObjectFeature>(k), with_soft_share_)) continue;
      std::snprintf(buf, sizeof buf, ",%.6g", static_cast<double>(v[k]));
      o << buf;
    }
    o << '\n';
    ++m_.rows;
  }
}

}  // namespace footing::bench::hil
