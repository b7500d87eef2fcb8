#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/objects/euclidean_clusters.hpp"
#include "synthetic_sweep.hpp"

using namespace footing;
using namespace footing::objects;
using obstacles::GroundLabel;

namespace {

struct Xyz {
  float x, y, z;
};

PointCloud cloud_of(const std::vector<Xyz>& pts) {
  PointCloud c;
  c.reserve(pts.size());
  for (const Xyz& p : pts) {
    Point q;
    q.x_m = p.x;
    q.y_m = p.y;
    q.z_m = p.z;
    q.range_m = std::hypot(p.x, p.y);
    c.push_back(q);
  }
  return c;
}

// A vertical post: points every 5 cm from z = 0.05 to 1 m (20 points).
void add_post(std::vector<Xyz>& pts, float x, float y) {
  for (int k = 1; k <= 20; ++k) pts.push_back({x, y, 0.05F * static_cast<float>(k)});
}

std::vector<GroundLabel> all_obstacle(std::size_t n) {
  return std::vector<GroundLabel>(n, GroundLabel::obstacle);
}

ClusterConfig config_with(ClusterSearch s) {
  ClusterConfig c;
  c.max_points = 4096;
  c.search = s;
  return c;
}

// The connected components of "closer than r" by brute force (union-find over all pairs),
// each point labelled with the smallest selected index of its component.
std::vector<std::int64_t> brute_components(const PointCloud& c, std::span<const GroundLabel> labels,
                                           float r) {
  const std::size_t n = c.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0U);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] != GroundLabel::obstacle) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (labels[j] != GroundLabel::obstacle) continue;
      const float dx = c.x_m[i] - c.x_m[j], dy = c.y_m[i] - c.y_m[j], dz = c.z_m[i] - c.z_m[j];
      if (dx * dx + dy * dy + dz * dz < r * r) {
        const std::size_t a = find(i), b = find(j);
        parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  std::vector<std::int64_t> out(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] == GroundLabel::obstacle) out[i] = static_cast<std::int64_t>(find(i));
  return out;
}

}  // namespace

TEST_CASE("posts 0.5 m apart are two clusters, 0.15 m apart one") {
  for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
    INFO("search " << static_cast<int>(s));
    EuclideanClusterer clusterer(config_with(s));
    std::vector<Xyz> far;
    add_post(far, 2.0F, 0.0F);
    add_post(far, 2.0F, 0.5F);
    const PointCloud a = cloud_of(far);
    const auto la = all_obstacle(a.size());
    auto r = clusterer.cluster(a, la);
    REQUIRE(r.has_value());
    CHECK(r->clusters == 2);
    CHECK(r->clustered_points == 40);
    REQUIRE(clusterer.clusters().size() == 2);
    CHECK(clusterer.clusters()[0].count == 20);
    CHECK(clusterer.clusters()[1].count == 20);
    for (std::size_t i = 0; i < 20; ++i) CHECK(clusterer.cluster_of_point()[i] == 0);
    for (std::size_t i = 20; i < 40; ++i) CHECK(clusterer.cluster_of_point()[i] == 1);

    std::vector<Xyz> near;
    add_post(near, 2.0F, 0.0F);
    add_post(near, 2.0F, 0.15F);
    const PointCloud b = cloud_of(near);
    r = clusterer.cluster(b, all_obstacle(b.size()));
    REQUIRE(r.has_value());
    CHECK(r->clusters == 1);
    REQUIRE(clusterer.clusters().size() == 1);
    CHECK(clusterer.clusters()[0].count == 40);
    std::vector<std::uint32_t> m(clusterer.members().begin(), clusterer.members().end());
    std::sort(m.begin(), m.end());
    std::vector<std::uint32_t> all(40);
    std::iota(all.begin(), all.end(), 0U);
    CHECK(m == all);
  }
}

TEST_CASE("a chain of points 0.19 m apart is one cluster, 0.21 m apart none") {
  for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
    INFO("search " << static_cast<int>(s));
    EuclideanClusterer clusterer(config_with(s));
    std::vector<Xyz> chain, loose;
    for (int k = 0; k < 30; ++k) {
      // Diagonal in x-y and rising, so the links cross cell boundaries on every axis.
      const float t = static_cast<float>(k);
      chain.push_back({1.0F + 0.19F * t * 0.6F, -1.0F + 0.19F * t * 0.64F, 0.1F + 0.19F * t * 0.48F});
      loose.push_back({1.0F + 0.21F * t, 0.0F, 0.3F});
    }
    const PointCloud a = cloud_of(chain);
    auto r = clusterer.cluster(a, all_obstacle(a.size()));
    REQUIRE(r.has_value());
    CHECK(r->clusters == 1);
    CHECK(r->clustered_points == 30);
    const PointCloud b = cloud_of(loose);
    r = clusterer.cluster(b, all_obstacle(b.size()));
    REQUIRE(r.has_value());
    CHECK(r->clusters == 0);
    CHECK(r->small_clusters == 30);  // 30 singletons, each below min_points = 5
    CHECK(r->small_points == 30);
    for (const std::int32_t id : clusterer.cluster_of_point()) CHECK(id == -1);
  }
}

TEST_CASE("clusters below min_points are dropped and counted") {
  std::vector<Xyz> pts;
  pts.push_back({5.0F, 5.0F, 0.5F});  // alone
  add_post(pts, 2.0F, 0.0F);
  pts.push_back({3.0F, 1.0F, 0.2F});  // a pair
  pts.push_back({3.0F, 1.1F, 0.2F});
  const PointCloud c = cloud_of(pts);
  ClusterConfig cfg = config_with(ClusterSearch::kd_tree);
  cfg.min_points = 3;
  EuclideanClusterer clusterer(cfg);
  const auto r = clusterer.cluster(c, all_obstacle(c.size()));
  REQUIRE(r.has_value());
  CHECK(r->clusters == 1);
  CHECK(r->small_clusters == 2);
  CHECK(r->small_points == 3);
  CHECK(clusterer.cluster_of_point()[0] == -1);
  CHECK(clusterer.cluster_of_point()[1] == 0);
  CHECK(clusterer.cluster_of_point()[21] == -1);
  CHECK(clusterer.counters().small_clusters.value() == 2);
}

TEST_CASE("clusters beyond max_clusters or above max_cluster_points are dropped and counted") {
  std::vector<Xyz> pts;
  for (int k = 0; k < 4; ++k) add_post(pts, 2.0F, static_cast<float>(k));
  pts.push_back({6.0F, 0.0F, 0.2F});  // a small one, below max_cluster_points
  for (int k = 0; k < 6; ++k) pts.push_back({6.0F, 0.1F * static_cast<float>(k + 1), 0.2F});
  const PointCloud c = cloud_of(pts);
  ClusterConfig cfg = config_with(ClusterSearch::cell_grid);
  cfg.max_clusters = 2;
  cfg.max_cluster_points = 15;
  cfg.min_points = 3;
  EuclideanClusterer clusterer(cfg);
  const auto r = clusterer.cluster(c, all_obstacle(c.size()));
  REQUIRE(r.has_value());
  CHECK(r->large_clusters == 4);  // the posts (20 points each)
  CHECK(r->large_points == 80);
  CHECK(r->clusters == 1);
  CHECK(r->overflow_clusters == 0);

  cfg.max_cluster_points = 100;
  EuclideanClusterer two(cfg);
  const auto r2 = two.cluster(c, all_obstacle(c.size()));
  REQUIRE(r2.has_value());
  CHECK(r2->clusters == 2);
  CHECK(r2->overflow_clusters == 3);
  CHECK(r2->overflow_points == 47);
  CHECK(two.cluster_of_point()[0] == 0);
  CHECK(two.cluster_of_point()[20] == 1);
  CHECK(two.cluster_of_point()[40] == -1);
  CHECK(two.counters().overflow_clusters.value() == 3);
}

TEST_CASE("only points labelled obstacle are clustered; non-finite ones are counted") {
  std::vector<Xyz> pts;
  add_post(pts, 2.0F, 0.0F);
  add_post(pts, 2.0F, 0.1F);
  pts.push_back({std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F});
  const PointCloud c = cloud_of(pts);
  auto labels = all_obstacle(c.size());
  for (std::size_t i = 20; i < 40; ++i) labels[i] = GroundLabel::ground;
  EuclideanClusterer clusterer(config_with(ClusterSearch::kd_tree));
  const auto r = clusterer.cluster(c, labels);
  REQUIRE(r.has_value());
  CHECK(r->selected == 21);
  CHECK(r->invalid == 1);
  CHECK(r->clusters == 1);
  CHECK(r->clustered_points == 20);
  CHECK(clusterer.cluster_of_point()[25] == -1);
  CHECK(clusterer.cluster_of_point()[40] == -1);
}

TEST_CASE("index selection, errors and capacity") {
  std::vector<Xyz> pts;
  add_post(pts, 2.0F, 0.0F);
  add_post(pts, 3.0F, 0.0F);
  const PointCloud c = cloud_of(pts);
  EuclideanClusterer clusterer(config_with(ClusterSearch::cell_grid));
  std::vector<std::uint32_t> second(20);
  std::iota(second.begin(), second.end(), 20U);
  const auto r = clusterer.cluster_indices(c, second);
  REQUIRE(r.has_value());
  CHECK(r->clusters == 1);
  CHECK(clusterer.cluster_of_point()[0] == -1);
  CHECK(clusterer.cluster_of_point()[20] == 0);

  const std::vector<std::uint32_t> unsorted = {3, 2};
  CHECK(clusterer.cluster_indices(c, unsorted).error() == Error::invalid_argument);
  const std::vector<std::uint32_t> outside = {40};
  CHECK(clusterer.cluster_indices(c, outside).error() == Error::invalid_argument);
  const std::vector<GroundLabel> short_labels(3, GroundLabel::obstacle);
  CHECK(clusterer.cluster(c, short_labels).error() == Error::invalid_argument);

  ClusterConfig small = config_with(ClusterSearch::kd_tree);
  small.max_points = 10;
  EuclideanClusterer tiny(small);
  CHECK(tiny.cluster(c, all_obstacle(c.size())).error() == Error::capacity_exceeded);
  CHECK(tiny.counters().rejected.value() == 1);

  ClusterConfig bad = config_with(ClusterSearch::cell_grid);
  bad.min_points = 10;
  bad.max_cluster_points = 9;
  EuclideanClusterer empty_range(bad);
  CHECK(empty_range.cluster(c, all_obstacle(c.size())).error() == Error::invalid_argument);
  bad = config_with(ClusterSearch::kd_tree);
  bad.radius_m = 0.0F;
  EuclideanClusterer zero_radius(bad);
  CHECK(zero_radius.cluster(c, all_obstacle(c.size())).error() == Error::invalid_argument);
}

TEST_CASE("a sweep's clusters are the brute-force components, the same for both searches, deterministic") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  obstacles::GroundEstimator ground(obstacles::GroundConfig{});
  REQUIRE(ground.estimate(sweep.cloud).has_value());
  const auto labels = ground.labels();
  const auto truth = brute_components(sweep.cloud, labels, 0.2F);

  std::vector<std::int32_t> first_ids;
  for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
    INFO("search " << static_cast<int>(s));
    ClusterConfig cfg;
    cfg.search = s;
    cfg.min_points = 1;
    cfg.max_clusters = 100000;
    EuclideanClusterer clusterer(cfg);
    const auto r = clusterer.cluster(sweep.cloud, labels);
    REQUIRE(r.has_value());
    CHECK(r->clusters >= 5);  // at least the scene's five objects
    CHECK(r->clustered_points == r->selected);
    // The same partition: one cluster id per brute-force component and back.
    std::map<std::int64_t, std::int32_t> to_id;
    std::map<std::int32_t, std::int64_t> to_component;
    bool same = true;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const std::int32_t id = clusterer.cluster_of_point()[i];
      if (truth[i] < 0) {
        same = same && id == -1;
        continue;
      }
      const auto [a, new_a] = to_id.emplace(truth[i], id);
      const auto [b, new_b] = to_component.emplace(id, truth[i]);
      same = same && a->second == id && b->second == truth[i];
    }
    CHECK(same);
    CHECK(to_id.size() == r->clusters);
    // Ids in the order of each cluster's first point.
    std::int32_t next = 0;
    bool ordered = true;
    for (const std::int32_t id : clusterer.cluster_of_point()) {
      if (id < 0) continue;
      if (id == next) ++next;
      ordered = ordered && id < next;
    }
    CHECK(ordered);
    // Members ascending within each cluster, and each cluster's members carry its id.
    bool sorted = true, own = true;
    for (std::size_t id = 0; id < clusterer.clusters().size(); ++id) {
      const auto m = clusterer.members(clusterer.clusters()[id]);
      sorted = sorted && std::is_sorted(m.begin(), m.end());
      for (const std::uint32_t i : m)
        own = own && clusterer.cluster_of_point()[i] == static_cast<std::int32_t>(id);
    }
    CHECK(sorted);
    CHECK(own);
    // Deterministic: a second run gives the same ids and members.
    const std::vector<std::int32_t> ids(clusterer.cluster_of_point().begin(),
                                        clusterer.cluster_of_point().end());
    const std::vector<std::uint32_t> members(clusterer.members().begin(), clusterer.members().end());
    REQUIRE(clusterer.cluster(sweep.cloud, labels).has_value());
    CHECK(std::equal(ids.begin(), ids.end(), clusterer.cluster_of_point().begin(),
                     clusterer.cluster_of_point().end()));
    CHECK(std::equal(members.begin(), members.end(), clusterer.members().begin(), clusterer.members().end()));
    if (first_ids.empty()) {
      first_ids = ids;
    } else {
      CHECK(first_ids == ids);  // both searches give the same ids
    }
  }
}

TEST_CASE("clustering a sweep calls no operator new after construction") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  obstacles::GroundEstimator ground(obstacles::GroundConfig{});
  REQUIRE(ground.estimate(sweep.cloud).has_value());
  for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
    INFO("search " << static_cast<int>(s));
    ClusterConfig cfg;
    cfg.search = s;
    EuclideanClusterer clusterer(cfg);
    footing::test::AllocationCounter counter;
    const auto r = clusterer.cluster(sweep.cloud, ground.labels());
    REQUIRE(r.has_value());
    REQUIRE(clusterer.cluster(sweep.cloud, ground.labels()).has_value());
    CHECK(counter.allocations() == 0);
    // nanoflann's node pool is its own malloc, which the counter cannot see: reported.
    if (s == ClusterSearch::kd_tree) {
      CHECK(r->tree_heap_bytes > 0);
    } else {
      CHECK(r->tree_heap_bytes == 0);
    }
  }
}

TEST_CASE("random points: both methods give the brute-force components at several radii") {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  for (int trial = 0; trial < 6; ++trial) {
    const float radius = trial % 2 == 0 ? 0.15F : 0.25F;
    std::vector<Xyz> pts;
    // Near the percolation threshold, so components of every size: 1000 points in 4 x 4 x 1 m
    // (about 0.9 and 4 neighbours per point at the two radii), offset so that cells
    // straddle zero (negative cell coordinates).
    for (int k = 0; k < 1000; ++k) pts.push_back({u(rng) * 4.0F - 2.0F, u(rng) * 4.0F - 0.5F, u(rng) - 0.5F});
    const PointCloud c = cloud_of(pts);
    const auto labels = all_obstacle(c.size());
    const auto truth = brute_components(c, labels, radius);
    for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
      INFO("trial " << trial << " search " << static_cast<int>(s));
      ClusterConfig cfg = config_with(s);
      cfg.radius_m = radius;
      cfg.min_points = 1;
      cfg.max_clusters = 100000;
      EuclideanClusterer clusterer(cfg);
      const auto r = clusterer.cluster(c, labels);
      REQUIRE(r.has_value());
      // Same partition: points share a cluster id exactly when they share a component.
      std::map<std::int64_t, std::int32_t> to_id;
      std::map<std::int32_t, std::int64_t> to_component;
      bool same = true;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const std::int32_t id = clusterer.cluster_of_point()[i];
        const auto [a, new_a] = to_id.emplace(truth[i], id);
        const auto [b, new_b] = to_component.emplace(id, truth[i]);
        same = same && id >= 0 && a->second == id && b->second == truth[i];
      }
      CHECK(same);
      CHECK(r->clusters == to_id.size());
      CHECK(r->clusters > 1);
      CHECK(r->clusters < c.size());
    }
  }
}

TEST_CASE("two dense sheets 0.21 m apart are two clusters, 0.19 m apart one") {
  for (const float gap : {0.21F, 0.19F}) {
    std::vector<Xyz> pts;
    // A wall face and a bush face behind it, 1 cm x 4 cm spacing like the laser at 2.5 m.
    for (int a = 0; a < 60; ++a)
      for (int b = 0; b < 15; ++b)
        for (const float x : {2.5F, 2.5F + gap})
          pts.push_back({x, -0.3F + 0.01F * static_cast<float>(a), 0.04F * static_cast<float>(b)});
    const PointCloud c = cloud_of(pts);
    for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
      INFO("gap " << gap << " search " << static_cast<int>(s));
      EuclideanClusterer clusterer(config_with(s));
      const auto r = clusterer.cluster(c, all_obstacle(c.size()));
      REQUIRE(r.has_value());
      CHECK(r->clusters == (gap > 0.2F ? 2U : 1U));
      CHECK(r->clustered_points == c.size());
    }
  }
}

TEST_CASE("points beyond the cells' range are refused alike by both methods") {
  std::vector<Xyz> pts;
  add_post(pts, 2.0F, 0.0F);
  pts.push_back({2.0e5F, 0.0F, 0.0F});   // beyond 100 km
  pts.push_back({0.0F, 7000.0F, 0.0F});  // beyond 2^20 cells at radius 0.01 m (6 km), not at 0.2 m
  const PointCloud c = cloud_of(pts);
  for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
    INFO("search " << static_cast<int>(s));
    ClusterConfig cfg = config_with(s);
    cfg.min_points = 1;
    EuclideanClusterer wide(cfg);
    auto r = wide.cluster(c, all_obstacle(c.size()));
    REQUIRE(r.has_value());
    CHECK(r->invalid == 1);
    CHECK(r->clusters == 2);
    cfg.radius_m = 0.01F;
    EuclideanClusterer fine(cfg);
    r = fine.cluster(c, all_obstacle(c.size()));
    REQUIRE(r.has_value());
    CHECK(r->invalid == 2);
    CHECK(r->clusters == 20);  // 5 cm apart: every post point alone at 1 cm
  }
}

TEST_CASE("nothing selected: no clusters, every id -1, for both methods and repeated") {
  std::vector<Xyz> pts;
  add_post(pts, 2.0F, 0.0F);
  const PointCloud c = cloud_of(pts);
  const std::vector<GroundLabel> ground(c.size(), GroundLabel::ground);
  for (const ClusterSearch s : {ClusterSearch::kd_tree, ClusterSearch::cell_grid}) {
    INFO("search " << static_cast<int>(s));
    EuclideanClusterer clusterer(config_with(s));
    REQUIRE(clusterer.cluster(c, all_obstacle(c.size()))->clusters == 1);
    const auto r = clusterer.cluster(c, ground);
    REQUIRE(r.has_value());
    CHECK(r->selected == 0);
    CHECK(r->clusters == 0);
    CHECK(clusterer.members().empty());
    for (const std::int32_t id : clusterer.cluster_of_point()) CHECK(id == -1);
    const PointCloud empty = cloud_of({});
    REQUIRE(clusterer.cluster(empty, std::span<const GroundLabel>{}).has_value());
    CHECK(clusterer.cluster_of_point().empty());
    // And back to work after the empty ones.
    CHECK(clusterer.cluster(c, all_obstacle(c.size()))->clusters == 1);
  }
}
