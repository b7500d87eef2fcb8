// Euclidean clustering of one tilt sweep's non-ground returns (issue 19; paper 003, 6):
// two selected points are in the same cluster when a chain of selected points joins them
// with every link strictly shorter than radius_m (3D distance; 003 uses 0.2 m). The
// clusters are the connected components of that graph.
//
// Which points: cluster(cloud, labels) takes the ground estimator's labels and clusters
// the points labelled obstacle (above the ground band or below it); cluster_indices()
// takes any strictly ascending list of point indices. A selected point with a non-finite
// coordinate, or beyond the cells' range (ClusterSummary::invalid), is left out, counted.
//
// Two ways, both exact: they give the same clusters, the brute-force components
// (tests/perception_objects checks them against an all-pairs union-find on a sweep);
// docs/objects.md compares their cost.
//   cell_grid (default): the selected points are put in cubic cells of side
//     radius_m / sqrt(3) (a little less), found through an open-addressing hash of the
//     cell coordinates. Two points in one cell are closer than radius_m, so a cell is
//     connected; two cells up to two cells apart on every axis are joined (union-find)
//     as soon as one pair of their points is closer than radius_m, nearest offsets first,
//     skipping cells already joined and cells whose points' bounding boxes are radius_m
//     apart. On dense returns (a wall at 2.5 m: ~300 points in a 0.2 m disc) this reads
//     each point a few times where a radius search per point reads its whole ball. No
//     allocation after construction.
//   kd_tree: the textbook region growing (PCL's): one radius search per selected point in
//     nanoflann's KDTreeSingleIndexAdaptor over the selection, read in place from the
//     cloud's arrays; the search reports into a callback that appends unvisited neighbours
//     to the growth queue (no result vector). nanoflann 1.4.3 rebuilds its node pool on
//     every buildIndex(): it frees the last sweep's blocks and mallocs new 8 KiB ones
//     (ClusterSummary::tree_heap_bytes), the one heap use per sweep, by the library's own
//     allocator (malloc, not operator new). Kept as the library reference and for the
//     benchmark's comparison.
//
// Output, valid until the next call: a cluster id per point of the cloud (-1: not in a
// kept cluster), the kept clusters (ids 0.., in the order of their first selected point)
// and the member-index array each cluster points into (a cluster's members in ascending
// point index). Dropped, and counted per sweep (ClusterSummary) and in total
// (ClusterCounters): clusters smaller than min_points, larger than max_cluster_points, and
// those found when max_clusters were already kept. The same points in the same order give
// the same ids and members, whichever the method.
//
// Real-time contract: the constructor allocates every buffer (max_points, a hash table of
// the next power of two >= 2 max_points slots, max_clusters); cluster() throws nothing
// and, with cell_grid, allocates nothing; with kd_tree it allocates only nanoflann's node
// pool (above). Cost: cell_grid O(n) plus 62 hash probes per occupied cell and the point
// pairs tested between cells (ClusterSummary::pair_tests); kd_tree O(n log n) build plus
// one radius search per selected point. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "footing/core/counters.hpp"
#include "footing/core/error.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/obstacles/ground_plane.hpp"

namespace footing::objects {

enum class ClusterSearch : std::uint8_t { cell_grid, kd_tree };

struct ClusterConfig {
  std::size_t max_points = 32768;          // the largest cloud (capacity_exceeded beyond)
  float radius_m = 0.2F;                   // link distance (strictly shorter links join)
  std::size_t min_points = 5;              // smaller clusters are dropped (small)
  std::size_t max_cluster_points = 32768;  // larger clusters are dropped (large)
  std::size_t max_clusters = 256;          // clusters kept per sweep (overflow beyond)
  ClusterSearch search = ClusterSearch::cell_grid;
  std::size_t kd_leaf_points = 10;  // kd_tree: nanoflann's leaf_max_size
};

struct Cluster {
  std::uint32_t first = 0;  // index of its first member in members()
  std::uint32_t count = 0;  // members
};

struct ClusterSummary {
  std::size_t points = 0;                            // the cloud's points
  std::size_t selected = 0;                          // points asked for (labelled obstacle, or listed)
  std::size_t invalid = 0;                           // selected points with a non-finite coordinate, or one
                                                     // beyond +-100 km (less below radius 0.17 m: 2^20 cells)
  std::size_t clusters = 0;                          // clusters kept
  std::size_t clustered_points = 0;                  // their members
  std::size_t small_clusters = 0, small_points = 0;  // below min_points
  std::size_t large_clusters = 0, large_points = 0;  // above max_cluster_points
  std::size_t overflow_clusters = 0, overflow_points = 0;  // beyond max_clusters
  std::size_t cells = 0;                                   // cell_grid: occupied cells
  std::size_t pair_tests = 0;                              // cell_grid: point pairs tested between cells
  std::size_t radius_hits = 0;      // kd_tree: points the radius searches reported (visited or not)
  std::size_t tree_heap_bytes = 0;  // kd_tree: nanoflann's node pool this sweep (used + wasted)
};

// Totals over every call (relaxed atomics: read from other threads).
struct ClusterCounters {
  Counter sweeps;    // cluster() calls that clustered
  Counter rejected;  // calls refused (invalid_argument, capacity_exceeded)
  Counter invalid_points;
  Counter small_clusters;
  Counter large_clusters;
  Counter overflow_clusters;
};

class EuclideanClusterer {
 public:
  // Allocates every buffer (start-up only). Parameters are checked by cluster().
  explicit EuclideanClusterer(const ClusterConfig& config);
  ~EuclideanClusterer();
  EuclideanClusterer(const EuclideanClusterer&) = delete;
  EuclideanClusterer& operator=(const EuclideanClusterer&) = delete;

  // Clusters the points labelled GroundLabel::obstacle. invalid_argument: labels not
  // parallel to the cloud, bad parameters (radius_m not > 0, min_points >
  // max_cluster_points, kd_leaf_points 0); capacity_exceeded: more than max_points points.
  Result<ClusterSummary> cluster(const PointCloud& cloud,
                                 std::span<const obstacles::GroundLabel> labels) noexcept;
  // Clusters the listed points (strictly ascending indices into the cloud; invalid_argument
  // otherwise).
  Result<ClusterSummary> cluster_indices(const PointCloud& cloud,
                                         std::span<const std::uint32_t> indices) noexcept;

  // Per point of the last cloud: its cluster's id, -1 for none.
  [[nodiscard]] std::span<const std::int32_t> cluster_of_point() const noexcept;
  [[nodiscard]] std::span<const Cluster> clusters() const noexcept;
  // Point indices of every kept cluster, cluster by cluster (Cluster::first, count); in a
  // cluster, ascending.
  [[nodiscard]] std::span<const std::uint32_t> members() const noexcept;
  [[nodiscard]] std::span<const std::uint32_t> members(const Cluster& c) const noexcept {
    return members().subspan(c.first, c.count);
  }

  [[nodiscard]] const ClusterConfig& config() const noexcept { return config_; }
  [[nodiscard]] const ClusterCounters& counters() const noexcept { return counters_; }

 private:
  struct KdTree;  // nanoflann stays out of this header
  [[nodiscard]] bool config_valid() const noexcept;
  [[nodiscard]] bool select(const PointCloud& cloud, std::uint32_t i) noexcept;
  Result<ClusterSummary> run(const PointCloud& cloud, ClusterSummary summary) noexcept;
  // Each fills component_ (per k, 0.. in the order of the first k) and returns how many.
  std::size_t components_kd(ClusterSummary& summary) noexcept;
  std::size_t components_grid(ClusterSummary& summary) noexcept;
  void visit(std::uint32_t k) noexcept;
  [[nodiscard]] std::uint32_t find(std::uint32_t cell) noexcept;
  [[nodiscard]] std::int64_t cell_lookup(std::uint64_t key) const noexcept;

  ClusterConfig config_;
  float coordinate_limit_m_ = 0.0F;  // select() refuses points beyond (the cells' packing)
  const PointCloud* cloud_ = nullptr;
  std::size_t points_ = 0;
  std::vector<std::int32_t> cluster_of_point_;  // max_points
  // The selection, compact: selected_[k] is a cloud index; the search works on k.
  std::vector<std::uint32_t> selected_;
  std::size_t selected_count_ = 0;
  std::vector<std::uint32_t> component_;       // per k
  std::vector<std::uint32_t> component_size_;  // per component
  std::vector<std::int32_t> component_id_;     // per component: its cluster id or -1
  std::vector<std::uint32_t> members_;
  std::size_t members_count_ = 0;
  std::vector<Cluster> clusters_;
  std::size_t clusters_count_ = 0;
  // kd_tree: region growing.
  std::vector<std::uint8_t> visited_;  // per k
  std::vector<std::uint32_t> queue_;   // per k, growth order
  std::size_t queue_tail_ = 0;
  std::unique_ptr<KdTree> tree_;
  // cell_grid: cell keys in an open-addressing table (slot: key, cell), the cells' points
  // by counting sort, union-find over cells.
  struct Slot {
    std::uint64_t key;
    std::uint32_t cell;
  };
  std::vector<Slot> table_;
  std::vector<std::uint32_t> used_slots_;     // slots to clear next sweep
  std::vector<std::uint64_t> cell_key_;       // per cell
  std::vector<std::uint32_t> cell_of_;        // per k
  std::vector<std::uint32_t> cell_start_;     // per cell + 1
  std::vector<std::uint32_t> cell_points_;    // k by cell, ascending within a cell
  std::vector<std::uint32_t> parent_;         // per cell
  std::vector<std::int32_t> root_component_;  // per cell (a root's component, -1)
  struct CellBox {
    float lo[3], hi[3];
  };
  std::vector<CellBox> cell_box_;  // per cell: its points' bounding box
  std::size_t cells_ = 0;
  ClusterCounters counters_;
};

}  // namespace footing::objects
