// A conditional random field over a grid of cells with Potts neighbours: paper 000's
// energy (its Eqs. 7-9) for labelling terrain cells,
//
//   E(y) = sum_i alpha * U_i(y_i) + sum_{i~j} beta * s(y_i, y_j),   s = -1 if equal, +1 if not,
//
// over 8-connected neighbours i~j (each pair once: that is the energy whose conditional
// at one cell is the paper's E_ij, the one its Gibbs sampler draws from). U_i is the
// feature term, a negative log-likelihood per label (000's Gaussian feature energy, or
// -log p from the map's class evidence). Inactive cells (no evidence) are not nodes: they
// take no label and cut their edges, so "unknown" is never a label the field votes for.
// Paper 000 prints s = +1 for equal labels; with a positive beta and minimisation that
// would reward disagreement, so the sign here follows its source model (Deng and Clausi).
//
// Solvers: ICM (iterated conditional modes, raster order), mean field (sequential) followed
// by ICM, and the paper's Gibbs sampler in a simulated-annealing scheme as a reference for
// the benchmark only (far slower). After a solve, conditional() gives a cell's
// p(y_i = k | neighbours' labels) (paper 003's recomputation after the spatial step). Memory is fixed at
// construction; solvers allocate nothing and are deterministic (the Gibbs sampler uses its own seeded
// generator). Not thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace footing::mapping {

inline constexpr int kCrfLabels = 4;  // grass, sand, concrete, metal (TerrainClass - 1)
inline constexpr std::uint8_t kCrfNoLabel = 0xFF;

enum class CrfSolver : std::uint8_t { icm, mean_field, gibbs };

struct CrfParams {
  float alpha = 0.4F;  // weight of the feature term (paper 000, section VI)
  float beta = 0.8F;   // weight of each neighbour pair (paper 000, section VI)
  CrfSolver solver = CrfSolver::icm;
  int icm_sweeps = 6;             // at most; stops early when no label changes
  int mean_field_iterations = 4;  // then icm_sweeps of ICM polish
  // Gibbs reference: sweeps at temperatures from t0 down to t1 (geometric).
  int gibbs_sweeps = 100;
  float gibbs_t0 = 4.0F;
  float gibbs_t1 = 0.05F;
  std::uint64_t gibbs_seed = 0x9E3779B97F4A7C15ULL;
};

class PottsCrf {
 public:
  // Allocates for width x height cells. Not real-time.
  PottsCrf(int width, int height);

  [[nodiscard]] int width() const noexcept { return w_; }
  [[nodiscard]] int height() const noexcept { return h_; }

  // Inputs, row-major (index y * width + x). unary(i) holds kCrfLabels costs.
  [[nodiscard]] float* unary(int i) noexcept { return &unary_[static_cast<std::size_t>(i) * kCrfLabels]; }
  [[nodiscard]] const float* unary(int i) const noexcept {
    return &unary_[static_cast<std::size_t>(i) * kCrfLabels];
  }
  // Marks a cell as a node (true) or not; inactive cells keep kCrfNoLabel.
  void set_active(int i, bool active) noexcept;
  [[nodiscard]] bool active(int i) const noexcept { return label_[pad(i)] != kCrfNoLabel; }

  // Labels: kCrfNoLabel for inactive cells.
  [[nodiscard]] std::uint8_t label(int i) const noexcept { return label_[pad(i)]; }
  void set_label(int i, std::uint8_t k) noexcept;

  // Every active cell takes its cheapest unary label (the cell-wise classification).
  void init_from_unary() noexcept;
  // Runs params.solver from the current labels. Returns the sweeps/iterations done.
  int solve(const CrfParams& params) noexcept;
  int solve_icm(const CrfParams& params) noexcept;
  int solve_mean_field(const CrfParams& params) noexcept;
  int solve_gibbs(const CrfParams& params) noexcept;

  // E(y) of the current labels. O(cells).
  [[nodiscard]] double energy(const CrfParams& params) const noexcept;

  // p(y_i = k | the neighbours' current labels) of cell i into out[0..3] (paper 003's
  // recomputation after the spatial step); zeros for an inactive cell. O(1): a map
  // computes it for the cells it reads, not for the whole window.
  void conditional(int i, const CrfParams& params, float* out) const noexcept;

  [[nodiscard]] std::size_t memory_bytes() const noexcept;

 private:
  // Index of cell i in the padded arrays (a one-cell border of inactive cells, so
  // neighbour reads need no bounds checks).
  [[nodiscard]] std::size_t pad(int i) const noexcept {
    const int y = i / w_, x = i - y * w_;
    return static_cast<std::size_t>((y + 1) * pw_ + x + 1);
  }
  // Neighbour label counts m[k] of padded cell p; returns the number of active neighbours.
  int count_neighbours(std::size_t p, int* m) const noexcept;

  int w_, h_, pw_;
  std::vector<float> unary_;
  std::vector<std::uint8_t> label_;  // padded
  std::vector<std::uint8_t> dirty_;  // padded: ICM revisits these
  std::vector<float> q_;             // padded mean-field marginals
  std::array<std::ptrdiff_t, 8> offsets_{};
};

}  // namespace footing::mapping
