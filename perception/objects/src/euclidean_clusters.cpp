#include "footing/objects/euclidean_clusters.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include <nanoflann.hpp>

namespace footing::objects {

namespace {

// The squared distance between two points, summed in the order nanoflann's
// L2_Simple_Adaptor sums it (x, y, z from zero), so both methods draw the same boundary.
inline float squared_distance(float ax, float ay, float az, float bx, float by, float bz) noexcept {
  float d = 0.0F;
  const float dx = ax - bx, dy = ay - by, dz = az - bz;
  d += dx * dx;
  d += dy * dy;
  d += dz * dz;
  return d;
}

// Cells: side radius / sqrt(3), shrunk by 0.1 % so that rounding in floor(x / side) cannot
// put two points more than radius apart into one cell. Coordinates are packed in 21 bits
// each around 2^20; select() refuses points beyond 100 km or beyond 2^20 - 4 cells (6 km
// at radius 0.01 m; 100 km from radius 0.17 m up), which keeps every cell and its
// neighbours (up to two cells away) inside the packing.
constexpr float kCellShrink = 0.999F;
constexpr std::int64_t kCellBias = std::int64_t{1} << 20U;
constexpr float kMaxCoordinate_m = 1.0e5F;
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

constexpr std::uint64_t pack(std::int64_t cx, std::int64_t cy, std::int64_t cz) noexcept {
  return (static_cast<std::uint64_t>(cx + kCellBias) << 42U) |
         (static_cast<std::uint64_t>(cy + kCellBias) << 21U) | static_cast<std::uint64_t>(cz + kCellBias);
}
constexpr std::int64_t unpack(std::uint64_t key, unsigned shift) noexcept {
  return static_cast<std::int64_t>((key >> shift) & ((std::uint64_t{1} << 21U) - 1U)) - kCellBias;
}

// The 62 offsets (of the 124 within two cells on every axis) that are lexicographically
// positive: each unordered pair of cells is tested once. Nearest first (by the smallest
// distance two cells at that offset can have), so most far pairs are already joined
// through near ones when their turn comes. None can be pruned: even (2, 2, 2) cells can
// hold points 0.999 radius apart.
struct Offset {
  std::int8_t dx, dy, dz, gap;  // gap: sum over axes of (|d| - 1)^2 for |d| > 1
};
constexpr std::array<Offset, 62> make_offsets() noexcept {
  std::array<Offset, 62> out{};
  std::size_t n = 0;
  for (int dx = -2; dx <= 2; ++dx)
    for (int dy = -2; dy <= 2; ++dy)
      for (int dz = -2; dz <= 2; ++dz) {
        const bool positive = dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)));
        if (!positive) continue;
        int gap = 0;
        for (const int d : {dx, dy, dz})
          if (d < -1 || d > 1) gap += (d < 0 ? -d - 1 : d - 1) * (d < 0 ? -d - 1 : d - 1);
        out[n++] = Offset{static_cast<std::int8_t>(dx), static_cast<std::int8_t>(dy),
                          static_cast<std::int8_t>(dz), static_cast<std::int8_t>(gap)};
      }
  for (std::size_t i = 1; i < out.size(); ++i)  // stable insertion sort by gap
    for (std::size_t j = i; j > 0 && out[j - 1].gap > out[j].gap; --j) std::swap(out[j - 1], out[j]);
  return out;
}
constexpr std::array<Offset, 62> kOffsets = make_offsets();

std::size_t table_slots(std::size_t max_points) noexcept {
  return std::bit_ceil(std::max<std::size_t>(2U * max_points, 16U));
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
    std::size_t hits = 0;
    [[nodiscard]] std::size_t size() const noexcept { return 0; }
    [[nodiscard]] bool full() const noexcept { return true; }
    [[nodiscard]] float worstDist() const noexcept { return radius_sq; }
    bool addPoint(float dist_sq, std::uint32_t k) noexcept {
      if (dist_sq < radius_sq) {
        ++hits;
        owner->visit(k);
      }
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
      component_(config.max_points),
      component_size_(config.max_points),
      component_id_(config.max_points),
      members_(config.max_points),
      clusters_(config.max_clusters) {
  // Both methods refuse the same points (so they give the same clusters): those whose cell
  // coordinate, two cells out, would not fit the 21-bit packing, and anything beyond 100 km.
  const double side_m = double{config.radius_m} * double{kCellShrink} / std::sqrt(3.0);
  coordinate_limit_m_ =
      static_cast<float>(std::min(double{kMaxCoordinate_m}, double(kCellBias - 4) * side_m));
  if (config.search == ClusterSearch::kd_tree) {
    visited_.resize(config.max_points);
    queue_.resize(config.max_points);
    tree_ = std::make_unique<KdTree>(this, config.kd_leaf_points, config.max_points);
  } else {
    table_.assign(table_slots(config.max_points), Slot{kEmpty, 0});
    used_slots_.resize(config.max_points);
    cell_key_.resize(config.max_points);
    cell_of_.resize(config.max_points);
    cell_start_.resize(config.max_points + 1U);
    cell_points_.resize(config.max_points);
    parent_.resize(config.max_points);
    root_component_.resize(config.max_points);
    cell_box_.resize(config.max_points);
  }
}

EuclideanClusterer::~EuclideanClusterer() = default;

bool EuclideanClusterer::config_valid() const noexcept {
  const ClusterConfig& c = config_;
  if (!(c.radius_m > 0.0F) || !std::isfinite(c.radius_m)) return false;
  if (c.min_points > c.max_cluster_points) return false;
  if (c.search == ClusterSearch::kd_tree && c.kd_leaf_points == 0) return false;
  return true;
}

bool EuclideanClusterer::select(const PointCloud& cloud, std::uint32_t i) noexcept {
  const float x = cloud.x_m[i], y = cloud.y_m[i], z = cloud.z_m[i];
  const float limit = coordinate_limit_m_;
  // !(|v| < limit) is also true for NaN.
  if (!(std::fabs(x) < limit) || !(std::fabs(y) < limit) || !(std::fabs(z) < limit)) return false;
  selected_[selected_count_++] = i;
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
  selected_count_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] != obstacles::GroundLabel::obstacle) continue;
    ++summary.selected;
    if (!select(cloud, static_cast<std::uint32_t>(i))) ++summary.invalid;
  }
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
  selected_count_ = 0;
  for (const std::uint32_t i : indices)
    if (!select(cloud, i)) ++summary.invalid;
  return run(cloud, summary);
}

Result<ClusterSummary> EuclideanClusterer::run(const PointCloud& cloud, ClusterSummary summary) noexcept {
  cloud_ = &cloud;
  points_ = cloud.size();
  std::fill_n(cluster_of_point_.begin(), points_, -1);
  members_count_ = 0;
  clusters_count_ = 0;
  const std::size_t components =
      config_.search == ClusterSearch::kd_tree ? components_kd(summary) : components_grid(summary);

  // Keep or drop each component, in the order of its first point; kept ones get ids 0...
  for (std::size_t c = 0; c < components; ++c) {
    const std::uint32_t size = component_size_[c];
    std::int32_t id = -1;
    if (size < config_.min_points) {
      ++summary.small_clusters;
      summary.small_points += size;
    } else if (size > config_.max_cluster_points) {
      ++summary.large_clusters;
      summary.large_points += size;
    } else if (clusters_count_ >= config_.max_clusters) {
      ++summary.overflow_clusters;
      summary.overflow_points += size;
    } else {
      id = static_cast<std::int32_t>(clusters_count_);
      clusters_[clusters_count_++] = Cluster{static_cast<std::uint32_t>(members_count_), 0};
      members_count_ += size;
    }
    component_id_[c] = id;
  }
  // Members in ascending point index (count is the fill cursor until the end).
  for (std::size_t k = 0; k < selected_count_; ++k) {
    const std::int32_t id = component_id_[component_[k]];
    if (id < 0) continue;
    const std::uint32_t i = selected_[k];
    Cluster& c = clusters_[static_cast<std::size_t>(id)];
    members_[c.first + c.count++] = i;
    cluster_of_point_[i] = id;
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

std::size_t EuclideanClusterer::components_kd(ClusterSummary& summary) noexcept {
  std::fill_n(visited_.begin(), selected_count_, std::uint8_t{0});
  queue_tail_ = 0;
  tree_->index.buildIndex();
  summary.tree_heap_bytes = std::size_t{tree_->index.pool.usedMemory} + tree_->index.pool.wastedMemory;
  KdTree::Grow grow{this, config_.radius_m * config_.radius_m, 0};
  const nanoflann::SearchParams params(32, 0.0F, false);
  std::size_t components = 0;
  for (std::size_t seed = 0; seed < selected_count_; ++seed) {
    if (visited_[seed] != 0) continue;
    std::size_t head = queue_tail_;
    const std::size_t start = head;
    visit(static_cast<std::uint32_t>(seed));
    while (head < queue_tail_) {
      const std::uint32_t i = selected_[queue_[head++]];
      const float q[3] = {cloud_->x_m[i], cloud_->y_m[i], cloud_->z_m[i]};
      tree_->index.findNeighbors(grow, q, params);
    }
    for (std::size_t j = start; j < queue_tail_; ++j)
      component_[queue_[j]] = static_cast<std::uint32_t>(components);
    component_size_[components++] = static_cast<std::uint32_t>(queue_tail_ - start);
  }
  summary.radius_hits = grow.hits;
  return components;
}

std::int64_t EuclideanClusterer::cell_lookup(std::uint64_t key) const noexcept {
  const std::size_t mask = table_.size() - 1U;
  const unsigned shift = 64U - static_cast<unsigned>(std::countr_zero(table_.size()));
  for (std::size_t s = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift);;
       s = (s + 1U) & mask) {
    if (table_[s].key == key) return table_[s].cell;
    if (table_[s].key == kEmpty) return -1;
  }
}

std::uint32_t EuclideanClusterer::find(std::uint32_t cell) noexcept {
  while (parent_[cell] != cell) {
    parent_[cell] = parent_[parent_[cell]];  // path halving
    cell = parent_[cell];
  }
  return cell;
}

std::size_t EuclideanClusterer::components_grid(ClusterSummary& summary) noexcept {
  const PointCloud& c = *cloud_;
  const float inv_side = std::sqrt(3.0F) / (config_.radius_m * kCellShrink);
  const float radius_sq = config_.radius_m * config_.radius_m;
  // 1. Cells (ids in the order of their first point) and each point's cell. The table
  //    has at least twice as many slots as points, so a free slot is always found.
  for (std::size_t u = 0; u < cells_; ++u) table_[used_slots_[u]].key = kEmpty;
  cells_ = 0;
  const std::size_t mask = table_.size() - 1U;
  const unsigned shift = 64U - static_cast<unsigned>(std::countr_zero(table_.size()));
  for (std::size_t k = 0; k < selected_count_; ++k) {
    const std::uint32_t i = selected_[k];
    const std::uint64_t key = pack(static_cast<std::int64_t>(std::floor(c.x_m[i] * inv_side)),
                                   static_cast<std::int64_t>(std::floor(c.y_m[i] * inv_side)),
                                   static_cast<std::int64_t>(std::floor(c.z_m[i] * inv_side)));
    std::size_t s = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift);
    while (table_[s].key != key && table_[s].key != kEmpty) s = (s + 1U) & mask;
    if (table_[s].key == kEmpty) {
      table_[s] = Slot{key, static_cast<std::uint32_t>(cells_)};
      used_slots_[cells_] = static_cast<std::uint32_t>(s);
      cell_key_[cells_] = key;
      cell_start_[cells_] = 0;
      ++cells_;
    }
    cell_of_[k] = table_[s].cell;
    ++cell_start_[table_[s].cell];
  }
  summary.cells = cells_;
  // 2. Points by cell (counting sort, from the back: ascending k within a cell).
  for (std::size_t u = 1; u < cells_; ++u) cell_start_[u] += cell_start_[u - 1];
  cell_start_[cells_] = static_cast<std::uint32_t>(selected_count_);
  for (std::size_t k = selected_count_; k-- > 0;)
    cell_points_[--cell_start_[cell_of_[k]]] = static_cast<std::uint32_t>(k);
  // Each cell's bounding box: a cell pair whose boxes are radius apart holds no close pair.
  for (std::size_t u = 0; u < cells_; ++u) {
    CellBox& b = cell_box_[u];
    const std::uint32_t i0 = selected_[cell_points_[cell_start_[u]]];
    b = CellBox{{c.x_m[i0], c.y_m[i0], c.z_m[i0]}, {c.x_m[i0], c.y_m[i0], c.z_m[i0]}};
    for (std::uint32_t p = cell_start_[u] + 1U; p < cell_start_[u + 1]; ++p) {
      const std::uint32_t i = selected_[cell_points_[p]];
      const float v[3] = {c.x_m[i], c.y_m[i], c.z_m[i]};
      for (int d = 0; d < 3; ++d) {
        b.lo[d] = std::min(b.lo[d], v[d]);
        b.hi[d] = std::max(b.hi[d], v[d]);
      }
    }
  }
  // 3. Join cells that hold a pair of points closer than the radius.
  for (std::size_t u = 0; u < cells_; ++u) parent_[u] = static_cast<std::uint32_t>(u);
  std::size_t pair_tests = 0;
  for (std::size_t a = 0; a < cells_; ++a) {
    const std::uint64_t key = cell_key_[a];
    const std::int64_t cx = unpack(key, 42U), cy = unpack(key, 21U), cz = unpack(key, 0U);
    for (const Offset& o : kOffsets) {
      const std::int64_t b = cell_lookup(pack(cx + o.dx, cy + o.dy, cz + o.dz));
      if (b < 0) continue;
      const auto ub = static_cast<std::uint32_t>(b);
      const std::uint32_t ra = find(static_cast<std::uint32_t>(a)), rb = find(ub);
      if (ra == rb) continue;
      const CellBox &ba = cell_box_[a], &bb = cell_box_[ub];
      float gap_sq = 0.0F;
      for (int d = 0; d < 3; ++d) {
        const float g = std::max({0.0F, ba.lo[d] - bb.hi[d], bb.lo[d] - ba.hi[d]});
        gap_sq += g * g;
      }
      if (!(gap_sq < radius_sq)) continue;
      bool linked = false;
      for (std::uint32_t p = cell_start_[a]; p < cell_start_[a + 1] && !linked; ++p) {
        const std::uint32_t i = selected_[cell_points_[p]];
        const float x = c.x_m[i], y = c.y_m[i], z = c.z_m[i];
        for (std::uint32_t q = cell_start_[ub]; q < cell_start_[ub + 1]; ++q) {
          const std::uint32_t j = selected_[cell_points_[q]];
          ++pair_tests;
          if (squared_distance(x, y, z, c.x_m[j], c.y_m[j], c.z_m[j]) < radius_sq) {
            linked = true;
            break;
          }
        }
      }
      if (linked) parent_[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  summary.pair_tests = pair_tests;
  // 4. Components in the order of their first point.
  std::fill_n(root_component_.begin(), cells_, -1);
  std::size_t components = 0;
  for (std::size_t k = 0; k < selected_count_; ++k) {
    const std::uint32_t r = find(cell_of_[k]);
    if (root_component_[r] < 0) {
      root_component_[r] = static_cast<std::int32_t>(components);
      component_size_[components++] = 0;
    }
    const auto comp = static_cast<std::uint32_t>(root_component_[r]);
    component_[k] = comp;
    ++component_size_[comp];
  }
  return components;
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
