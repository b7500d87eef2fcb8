#include "footing/mapping/potts_crf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace footing::mapping {

namespace {

// xorshift64*: a small generator with a fixed sequence for a given seed, so the Gibbs
// reference gives the same labels on every run and platform.
struct Rng {
  std::uint64_t s;
  float uniform() noexcept {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    const std::uint64_t r = s * 0x2545F4914F6CDD1DULL;
    return static_cast<float>(r >> 40) * (1.0F / 16777216.0F);  // 24 bits in [0, 1)
  }
};

// Counts the labels of the 8 neighbours of *l (r: the padded row length) into c[0..3];
// c[4..7] collect kCrfNoLabel (0xFF & 7) and are ignored. Branch-free: this is the
// inner loop of every solver.
inline void count8(const std::uint8_t* l, std::ptrdiff_t r, int* c) noexcept {
  for (int k = 0; k < 8; ++k) c[k] = 0;
  ++c[l[-r - 1] & 7];
  ++c[l[-r] & 7];
  ++c[l[-r + 1] & 7];
  ++c[l[-1] & 7];
  ++c[l[1] & 7];
  ++c[l[r - 1] & 7];
  ++c[l[r] & 7];
  ++c[l[r + 1] & 7];
}

}  // namespace

PottsCrf::PottsCrf(int width, int height) : w_(std::max(width, 1)), h_(std::max(height, 1)), pw_(w_ + 2) {
  const auto cells = static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_);
  const auto padded = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(h_ + 2);
  unary_.assign(cells * kCrfLabels, 0.0F);
  label_.assign(padded, kCrfNoLabel);
  q_.assign(padded * kCrfLabels, 0.0F);
  dirty_.assign(padded, 0);
  const std::ptrdiff_t r = pw_;
  offsets_ = {-r - 1, -r, -r + 1, -1, 1, r - 1, r, r + 1};
}

std::size_t PottsCrf::memory_bytes() const noexcept {
  return unary_.capacity() * sizeof(float) + label_.capacity() + dirty_.capacity() +
         q_.capacity() * sizeof(float) + sizeof(*this);
}

void PottsCrf::set_active(int i, bool on) noexcept {
  std::uint8_t& l = label_[pad(i)];
  if (!on) {
    l = kCrfNoLabel;
  } else if (l == kCrfNoLabel) {
    l = 0;
  }
}

void PottsCrf::set_label(int i, std::uint8_t k) noexcept {
  std::uint8_t& l = label_[pad(i)];
  if (l != kCrfNoLabel && k < kCrfLabels) l = k;
}

int PottsCrf::count_neighbours(std::size_t p, int* m) const noexcept {
  int c[8];
  count8(&label_[p], pw_, c);
  for (int k = 0; k < kCrfLabels; ++k) m[k] = c[k];
  return c[0] + c[1] + c[2] + c[3];
}

void PottsCrf::init_from_unary() noexcept {
  for (int i = 0; i < w_ * h_; ++i) {
    std::uint8_t& l = label_[pad(i)];
    if (l == kCrfNoLabel) continue;
    const float* u = unary(i);
    std::uint8_t best = 0;
    for (std::uint8_t k = 1; k < kCrfLabels; ++k)
      if (u[k] < u[best]) best = k;  // ties keep the lower label: deterministic
    l = best;
  }
}

int PottsCrf::solve(const CrfParams& params) noexcept {
  switch (params.solver) {
    case CrfSolver::icm: return solve_icm(params);
    case CrfSolver::mean_field: return solve_mean_field(params);
    case CrfSolver::gibbs: return solve_gibbs(params);
  }
  return 0;
}

int PottsCrf::solve_icm(const CrfParams& params) noexcept {
  // Local energy of label k: alpha U(k) + beta (n - 2 m_k); the n term is the same for
  // every k, so minimise alpha U(k) - 2 beta m_k. A cell whose neighbours did not change
  // since its last visit is still at its optimum (ties keep the current label), so each
  // sweep visits only cells marked dirty by a neighbour's change: the result is plain
  // raster-order ICM, the cost after the first sweep is that of the cells still moving.
  const float a = params.alpha, b2 = 2.0F * params.beta;
  for (std::size_t p = 0; p < label_.size(); ++p) dirty_[p] = label_[p] != kCrfNoLabel ? 1 : 0;
  int sweeps = 0;
  int m[8];
  for (; sweeps < params.icm_sweeps; ++sweeps) {
    bool changed = false;
    for (int y = 0; y < h_; ++y) {
      const auto row = static_cast<std::size_t>((y + 1) * pw_ + 1);
      for (int x = 0; x < w_; ++x) {
        const std::size_t p = row + static_cast<std::size_t>(x);
        if (dirty_[p] == 0) continue;
        dirty_[p] = 0;
        std::uint8_t& l = label_[p];
        count8(&label_[p], pw_, m);
        const float* u = unary(y * w_ + x);
        std::uint8_t best = l;
        float best_e = a * u[l] - b2 * static_cast<float>(m[l]);
        for (std::uint8_t k = 0; k < kCrfLabels; ++k) {
          const float e = a * u[k] - b2 * static_cast<float>(m[k]);
          if (e < best_e) {  // strictly lower: the current label wins ties, so ICM stops
            best_e = e;
            best = k;
          }
        }
        if (best == l) continue;
        l = best;
        changed = true;
        for (const std::ptrdiff_t o : offsets_) {
          const auto q = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + o);
          if (label_[q] != kCrfNoLabel) dirty_[q] = 1;
        }
      }
    }
    if (!changed) {
      ++sweeps;
      break;
    }
  }
  return sweeps;
}

int PottsCrf::solve_mean_field(const CrfParams& params) noexcept {
  // q_i(k) ~ exp(-alpha U_i(k) + 2 beta sum_j q_j(k)); inactive cells keep q = 0, so they
  // add nothing. Initialised from the current labels (one-hot), updated in raster order.
  for (int i = 0; i < w_ * h_; ++i) {
    const std::size_t p = pad(i);
    float* q = &q_[p * kCrfLabels];
    for (int k = 0; k < kCrfLabels; ++k) q[k] = 0.0F;
    if (label_[p] != kCrfNoLabel) q[label_[p]] = 1.0F;
  }
  for (int it = 0; it < params.mean_field_iterations; ++it) {
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        const auto p = static_cast<std::size_t>((y + 1) * pw_ + x + 1);
        if (label_[p] == kCrfNoLabel) continue;
        float s[kCrfLabels] = {0.0F, 0.0F, 0.0F, 0.0F};
        for (const std::ptrdiff_t o : offsets_) {
          const float* qn = &q_[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + o) * kCrfLabels];
          for (int k = 0; k < kCrfLabels; ++k) s[k] += qn[k];
        }
        const float* u = unary(y * w_ + x);
        float a[kCrfLabels];
        float amax = -std::numeric_limits<float>::infinity();
        for (int k = 0; k < kCrfLabels; ++k) {
          a[k] = -params.alpha * u[k] + 2.0F * params.beta * s[k];
          amax = std::max(amax, a[k]);
        }
        float sum = 0.0F;
        for (int k = 0; k < kCrfLabels; ++k) {
          a[k] = std::exp(a[k] - amax);
          sum += a[k];
        }
        float* q = &q_[p * kCrfLabels];
        for (int k = 0; k < kCrfLabels; ++k) q[k] = a[k] / sum;
      }
    }
  }
  for (int i = 0; i < w_ * h_; ++i) {
    const std::size_t p = pad(i);
    if (label_[p] == kCrfNoLabel) continue;
    const float* q = &q_[p * kCrfLabels];
    std::uint8_t best = 0;
    for (std::uint8_t k = 1; k < kCrfLabels; ++k)
      if (q[k] > q[best]) best = k;
    label_[p] = best;
  }
  // The marginals' argmax need not be a local minimum of E: polish with ICM.
  return params.mean_field_iterations + solve_icm(params);
}

int PottsCrf::solve_gibbs(const CrfParams& params) noexcept {
  Rng rng{params.gibbs_seed | 1U};
  const int sweeps = std::max(params.gibbs_sweeps, 1);
  const float ratio =
      sweeps > 1 ? std::pow(params.gibbs_t1 / params.gibbs_t0, 1.0F / static_cast<float>(sweeps - 1)) : 1.0F;
  float t = params.gibbs_t0;
  int m[kCrfLabels];
  for (int s = 0; s < sweeps; ++s, t *= ratio) {
    const float inv_t = 1.0F / t;
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        const auto p = static_cast<std::size_t>((y + 1) * pw_ + x + 1);
        std::uint8_t& l = label_[p];
        if (l == kCrfNoLabel) continue;
        count_neighbours(p, m);
        const float* u = unary(y * w_ + x);
        float e[kCrfLabels];
        float emin = std::numeric_limits<float>::infinity();
        for (int k = 0; k < kCrfLabels; ++k) {
          e[k] = params.alpha * u[k] - 2.0F * params.beta * static_cast<float>(m[k]);
          emin = std::min(emin, e[k]);
        }
        float sum = 0.0F;
        for (int k = 0; k < kCrfLabels; ++k) {
          e[k] = std::exp(-(e[k] - emin) * inv_t);
          sum += e[k];
        }
        float r = rng.uniform() * sum;
        std::uint8_t pick = kCrfLabels - 1;
        for (std::uint8_t k = 0; k < kCrfLabels; ++k) {
          if (r < e[k]) {
            pick = k;
            break;
          }
          r -= e[k];
        }
        l = pick;
      }
    }
  }
  return sweeps;
}

double PottsCrf::energy(const CrfParams& params) const noexcept {
  double e = 0.0;
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      const auto p = static_cast<std::size_t>((y + 1) * pw_ + x + 1);
      const std::uint8_t l = label_[p];
      if (l == kCrfNoLabel) continue;
      e += static_cast<double>(params.alpha) * static_cast<double>(unary(y * w_ + x)[l]);
      // Each pair once: the four "forward" neighbours (right, down-left, down, down-right).
      for (const std::ptrdiff_t o :
           {std::ptrdiff_t{1}, std::ptrdiff_t{pw_ - 1}, std::ptrdiff_t{pw_}, std::ptrdiff_t{pw_ + 1}}) {
        const std::uint8_t ln = label_[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + o)];
        if (ln == kCrfNoLabel) continue;
        e += static_cast<double>(params.beta) * (ln == l ? -1.0 : 1.0);
      }
    }
  }
  return e;
}

void PottsCrf::conditional(int i, const CrfParams& params, float* out) const noexcept {
  const std::size_t p = pad(i);
  if (label_[p] == kCrfNoLabel) {
    for (int k = 0; k < kCrfLabels; ++k) out[k] = 0.0F;
    return;
  }
  int m[8];
  count8(&label_[p], pw_, m);
  const float* u = unary(i);
  float a[kCrfLabels];
  float amax = -std::numeric_limits<float>::infinity();
  for (int k = 0; k < kCrfLabels; ++k) {
    a[k] = -params.alpha * u[k] + 2.0F * params.beta * static_cast<float>(m[k]);
    amax = std::max(amax, a[k]);
  }
  float sum = 0.0F;
  for (int k = 0; k < kCrfLabels; ++k) {
    a[k] = std::exp(a[k] - amax);
    sum += a[k];
  }
  for (int k = 0; k < kCrfLabels; ++k) out[k] = a[k] / sum;
}

}  // namespace footing::mapping
