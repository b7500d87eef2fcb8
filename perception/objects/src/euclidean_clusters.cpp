#include "footing/objects/euclidean_clusters.hpp"

#include <algorithm>
#include <cmath>

#include <nanoflann.hpp>

namespace footing::objects {

namespace {

// The squared distance between a query and a point, summed in the order nanoflann's
// L2_Simple_Adaptor sums it (x, y, z from zero), so both searches draw the same boundary.
inline float squared_distance(const float* q, float x, float y, float z) noexcept {
  float d = 0.0F;
  const float dx = q[0] - x, dy = q[1] - y, dz = q[2] - z;
  d += dx * dx;
  d += dy * dy;
  d += dz * dz;
  return d;
}

inline std::uint32_t cell_hash(std::int32_t cx, std::int32_t cy, std::int32_t cz) noexcept {
  // The spatial hash of Teschner et al. (2003), as perception/obstacles' box search uses.
  return (static_cast<std::uint32_t>(cx) * 73856093U) ^ (static_cast<std::uint32_t>(cy) * 19349663U) ^
         (static_cast<std::uint32_t>(cz) * 83492791U);
}

}  // namespace

// nanoflann's view of the selection: point k is cloud point selected_[k], read in place.
struct EuclideanClusterer::KdTree {
  struct Adaptor {
    const EuclideanClusterer* owner = nullptr;
    [[nodiscard]] std::size_t kdtree_get_point_count() const noexcept { return owner->selected_count_; }
    [[nodiscard]] float kdtree_get_pt(std::uint32_t k, std::size_t dim) const noexcept {
      const std::uint32_t i = owner->selected_[k];
      const PointCloud& c = *owner->cloud_;
      return dim == 0 ? c.x_m[i] : (dim == 1 ? c.y_m[i] : c.z_m[i]);
    }
    template <class Box>
    bool kdtree_get_bbox(Box& /*box*/) const noexcept {
      return false;  // nanoflann computes it
    }
  };
  using Metric = nanoflann::L2_Simple_Adaptor<float, Adaptor, float, std::uint32_t>;
  using Index = nanoflann::KDTreeSingleIndexAdaptor<Metric, Adaptor, 3, std::uint32_t>;

  // A result set that takes each neighbour straight into the growth queue: no result
  // vector, so a search allocates nothing.
  struct Grow {
    EuclideanClusterer* owner;
    float radius_sq;
    [[nodiscard]] std::size_t size() const noexcept { return 0; }
    [[nodiscard]] bool full() const noexcept { return true; }
    [[nodiscard]] float worstDist() const noexcept { return radius_sq; }
    bool addPoint(float dist_sq, std::uint32_t k) noexcept {
      if (dist_sq < radius_sq) owner->visit(k);
      return true;
    }
  };

  KdTree(const EuclideanClusterer* owner, std::size_t leaf, std::size_t max_points)
      : adaptor{owner},
        index(3, adaptor,
              nanoflann::KDTreeSingleIndexAdaptorParams(
                  std::max<std::size_t>(leaf, 1),
                  nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)) {
    index.vAcc.reserve(max_points);  // buildIndex() resizes it to the selection: no reallocation
  }

  Adaptor adaptor;
  Index index;
};

EuclideanClusterer::EuclideanClusterer(const ClusterConfig& config)
    : config_(config),
      cluster_of_point_(config.max_points, -1),
      selected_(config.max_points),
      visited_(config.max_points),
      queue_(config.max_points),
      members_(config.max_points),
      clusters_(config.max_clusters),
      bucket_start_(config.search == NeighbourSearch::voxel_hash ? config.hash_buckets + 1 : 0),
      bucket_of_(config.search == NeighbourSearch::voxel_hash ? config.max_points : 0),
      order_(config.search == NeighbourSearch::voxel_hash ? config.max_points : 0) {
  if (config.search == NeighbourSearch::kd_tree) {
    tree_ = std::make_unique<KdTree>(this, config.kd_leaf_points, config.max_points);
  }
}

EuclideanClusterer::~EuclideanClusterer() = default;

bool EuclideanClusterer::config_valid() const noexcept {
  const ClusterConfig& c = config_;
  if (!(c.radius_m > 0.0F) || !std::isfinite(c.radius_m)) return false;
  if (c.min_points > c.max_cluster_points) return false;
  if (c.search == NeighbourSearch::kd_tree && c.kd_leaf_points == 0) return false;
  if (c.search == NeighbourSearch::voxel_hash &&
      (c.hash_buckets == 0 || (c.hash_buckets & (c.hash_buckets - 1)) != 0))
    return false;
  return true;
}

Result<ClusterSummary> EuclideanClusterer::cluster(const PointCloud& cloud,
                                                   std::span<const obstacles::GroundLabel> labels) noexcept {
  const std::size_t n = cloud.size();
  if (!config_valid() || labels.size() != n) {
    counters_.rejected.increment();
    return fail(Error::invalid_argument);
  }
  if (n > config_.max_points) {
    counters_.rejected.increment();
    return fail(Error::capacity_exceeded);
  }
  ClusterSummary summary;
  summary.points = n;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] != obstacles::GroundLabel::obstacle) continue;
    ++summary.selected;
    if (!std::isfinite(cloud.x_m[i]) || !std::isfinite(cloud.y_m[i]) || !std::isfinite(cloud.z_m[i])) {
      ++summary.invalid;
      continue;
    }
    selected_[k++] = static_cast<std::uint32_t>(i);
  }
  selected_count_ = k;
  return run(cloud, summary);
}

Result<ClusterSummary> EuclideanClusterer::cluster_indices(const PointCloud& cloud,
                                                           std::span<const std::uint32_t> indices) noexcept {
  const std::size_t n = cloud.size();
  if (!config_valid()) {
    counters_.rejected.increment();
    return fail(Error::invalid_argument);
  }
  if (n > config_.max_points) {
    counters_.rejected.increment();
    return fail(Error::capacity_exceeded);
  }
  for (std::size_t j = 0; j < indices.size(); ++j) {
    if (indices[j] >= n || (j > 0 && indices[j] <= indices[j - 1])) {
      counters_.rejected.increment();
      return fail(Error::invalid_argument);
    }
  }
  ClusterSummary summary;
  summary.points = n;
  summary.selected = indices.size();
  std::size_t k = 0;
  for (const std::uint32_t i : indices) {
    if (!std::isfinite(cloud.x_m[i]) || !std::isfinite(cloud.y_m[i]) || !std::isfinite(cloud.z_m[i])) {
      ++summary.invalid;
      continue;
    }
    selected_[k++] = i;
  }
  selected_count_ = k;
  return run(cloud, summary);
}

Result<ClusterSummary> EuclideanClusterer::run(const PointCloud& cloud, ClusterSummary summary) noexcept {
  cloud_ = &cloud;
  points_ = cloud.size();
  std::fill_n(cluster_of_point_.begin(), points_, -1);
  std::fill_n(visited_.begin(), selected_count_, std::uint8_t{0});
  queue_tail_ = 0;
  members_count_ = 0;
  clusters_count_ = 0;

  const bool kd = config_.search == NeighbourSearch::kd_tree;
  if (kd) {
    tree_->index.buildIndex();
    summary.tree_heap_bytes = std::size_t{tree_->index.pool.usedMemory} + tree_->index.pool.wastedMemory;
  } else {
    build_hash();
  }

  for (std::size_t k = 0; k < selected_count_; ++k) {
    if (visited_[k] != 0) continue;
    const std::size_t start = queue_tail_;
    if (kd) {
      grow_kd(static_cast<std::uint32_t>(k));
    } else {
      grow_hash(static_cast<std::uint32_t>(k));
    }
    const std::size_t count = queue_tail_ - start;
    if (count < config_.min_points) {
      ++summary.small_clusters;
      summary.small_points += count;
    } else if (count > config_.max_cluster_points) {
      ++summary.large_clusters;
      summary.large_points += count;
    } else if (clusters_count_ >= config_.max_clusters) {
      ++summary.overflow_clusters;
      summary.overflow_points += count;
    } else {
      const auto id = static_cast<std::int32_t>(clusters_count_);
      clusters_[clusters_count_++] =
          Cluster{static_cast<std::uint32_t>(members_count_), static_cast<std::uint32_t>(count)};
      for (std::size_t q = start; q < queue_tail_; ++q) {
        const std::uint32_t i = selected_[queue_[q]];
        members_[members_count_++] = i;
        cluster_of_point_[i] = id;
      }
    }
  }
  summary.clusters = clusters_count_;
  summary.clustered_points = members_count_;
  counters_.sweeps.increment();
  counters_.invalid_points.increment(summary.invalid);
  counters_.small_clusters.increment(summary.small_clusters);
  counters_.large_clusters.increment(summary.large_clusters);
  counters_.overflow_clusters.increment(summary.overflow_clusters);
  return summary;
}

void EuclideanClusterer::visit(std::uint32_t k) noexcept {
  if (visited_[k] != 0) return;
  visited_[k] = 1;
  queue_[queue_tail_++] = k;
}

void EuclideanClusterer::grow_kd(std::uint32_t seed) noexcept {
  KdTree::Grow grow{this, config_.radius_m * config_.radius_m};
  const nanoflann::SearchParams params(32, 0.0F, false);
  std::size_t head = queue_tail_;
  visit(seed);
  while (head < queue_tail_) {
    const std::uint32_t i = selected_[queue_[head++]];
    const float q[3] = {cloud_->x_m[i], cloud_->y_m[i], cloud_->z_m[i]};
    tree_->index.findNeighbors(grow, q, params);
  }
}

void EuclideanClusterer::build_hash() noexcept {
  const std::size_t buckets = config_.hash_buckets;
  const std::uint32_t mask = static_cast<std::uint32_t>(buckets - 1U);
  const float inv = 1.0F / config_.radius_m;
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0U);
  for (std::size_t k = 0; k < selected_count_; ++k) {
    const std::uint32_t i = selected_[k];
    const auto cx = static_cast<std::int32_t>(std::floor(cloud_->x_m[i] * inv));
    const auto cy = static_cast<std::int32_t>(std::floor(cloud_->y_m[i] * inv));
    const auto cz = static_cast<std::int32_t>(std::floor(cloud_->z_m[i] * inv));
    const std::uint32_t b = cell_hash(cx, cy, cz) & mask;
    bucket_of_[k] = b;
    ++bucket_start_[b];
  }
  // Inclusive prefix sums (bucket ends), then placing from the back turns each end into
  // its bucket's start and keeps k ascending within a bucket.
  for (std::size_t b = 1; b < buckets; ++b) bucket_start_[b] += bucket_start_[b - 1];
  bucket_start_[buckets] = static_cast<std::uint32_t>(selected_count_);
  for (std::size_t k = selected_count_; k-- > 0;)
    order_[--bucket_start_[bucket_of_[k]]] = static_cast<std::uint32_t>(k);
}

void EuclideanClusterer::grow_hash(std::uint32_t seed) noexcept {
  const std::uint32_t mask = static_cast<std::uint32_t>(config_.hash_buckets - 1U);
  const float inv = 1.0F / config_.radius_m;
  const float radius_sq = config_.radius_m * config_.radius_m;
  const PointCloud& c = *cloud_;
  std::size_t head = queue_tail_;
  visit(seed);
  while (head < queue_tail_) {
    const std::uint32_t i = selected_[queue_[head++]];
    const float q[3] = {c.x_m[i], c.y_m[i], c.z_m[i]};
    const auto cx = static_cast<std::int32_t>(std::floor(q[0] * inv));
    const auto cy = static_cast<std::int32_t>(std::floor(q[1] * inv));
    const auto cz = static_cast<std::int32_t>(std::floor(q[2] * inv));
    for (std::int32_t dx = -1; dx <= 1; ++dx) {
      for (std::int32_t dy = -1; dy <= 1; ++dy) {
        for (std::int32_t dz = -1; dz <= 1; ++dz) {
          const std::uint32_t b = cell_hash(cx + dx, cy + dy, cz + dz) & mask;
          for (std::uint32_t j = bucket_start_[b]; j < bucket_start_[b + 1]; ++j) {
            const std::uint32_t m = order_[j];
            if (visited_[m] != 0) continue;
            const std::uint32_t p = selected_[m];
            if (squared_distance(q, c.x_m[p], c.y_m[p], c.z_m[p]) < radius_sq) visit(m);
          }
        }
      }
    }
  }
}

std::span<const std::int32_t> EuclideanClusterer::cluster_of_point() const noexcept {
  return {cluster_of_point_.data(), points_};
}
std::span<const Cluster> EuclideanClusterer::clusters() const noexcept {
  return {clusters_.data(), clusters_count_};
}
std::span<const std::uint32_t> EuclideanClusterer::members() const noexcept {
  return {members_.data(), members_count_};
}

}  // namespace footing::objects
