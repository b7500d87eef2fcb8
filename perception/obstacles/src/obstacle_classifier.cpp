// LIBSVM's one-against-one decision in memory (obstacle_classifier.hpp). The loops follow
// svm_predict_values() (LIBSVM 3.24, svm.cpp): pair (i, j) takes class i's support vectors
// with coefficient row j - 1 and class j's with row i.
#include "footing/obstacles/obstacle_classifier.hpp"

#include <cmath>
#include <limits>

namespace footing::obstacles {

Result<ObstacleClassifier> ObstacleClassifier::create(const ObstacleModel& m) {
  if (!check_obstacle_model(m)) return fail(Error::invalid_argument);
  ObstacleClassifier c;
  const std::size_t d = m.dimensions();
  const std::size_t k = m.classes.size();
  const std::size_t l = m.sv_count();
  c.kernel_ = m.kernel;
  c.gamma_ = static_cast<float>(m.gamma);
  c.features_ = m.features;
  for (std::size_t j = 0; j < d; ++j) {
    c.offset_.push_back(static_cast<float>(m.offset[j]));
    c.inv_scale_.push_back(static_cast<float>(1.0 / m.scale[j]));
  }
  c.classes_ = m.classes;
  std::size_t s = 0;
  for (std::size_t i = 0; i < k; ++i) {
    c.start_.push_back(s);
    c.count_.push_back(m.sv_per_class[i]);
    s += m.sv_per_class[i];
  }
  c.sv_count_ = l;
  const auto sv = [&](std::size_t i, std::size_t j) { return m.support_vectors[i * d + j]; };
  const auto coef = [&](std::size_t row, std::size_t i) { return m.coefficients[row * l + i]; };
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) c.rho_.push_back(static_cast<float>(m.rho[c.rho_.size()]));
  }
  if (m.kernel == KernelKind::rbf) {
    c.sv_.resize(static_cast<Eigen::Index>(l), static_cast<Eigen::Index>(d));
    for (std::size_t i = 0; i < l; ++i) {
      for (std::size_t j = 0; j < d; ++j) {
        c.sv_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = static_cast<float>(sv(i, j));
      }
    }
    c.sv_norm2_ = c.sv_.rowwise().squaredNorm().array();
    c.coef_.assign(k - 1, Eigen::ArrayXf(static_cast<Eigen::Index>(l)));
    for (std::size_t r = 0; r + 1 < k; ++r) {
      for (std::size_t i = 0; i < l; ++i) c.coef_[r][static_cast<Eigen::Index>(i)] = static_cast<float>(coef(r, i));
    }
    c.dot_.resize(static_cast<Eigen::Index>(l));
    c.kernel_values_.resize(static_cast<Eigen::Index>(l));
  } else {
    // w_ij = sum over class i's SVs of coef[j-1] sv + over class j's of coef[i] sv, in double.
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j) {
        Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d));
        for (std::size_t t = c.start_[i]; t < c.start_[i] + c.count_[i]; ++t) {
          for (std::size_t f = 0; f < d; ++f) w[static_cast<Eigen::Index>(f)] += coef(j - 1, t) * sv(t, f);
        }
        for (std::size_t t = c.start_[j]; t < c.start_[j] + c.count_[j]; ++t) {
          for (std::size_t f = 0; f < d; ++f) w[static_cast<Eigen::Index>(f)] += coef(i, t) * sv(t, f);
        }
        c.weights_.push_back(w.cast<float>());
      }
    }
  }
  c.x_.resize(static_cast<Eigen::Index>(d));
  c.decision_.resize(c.rho_.size());
  c.votes_.resize(k);
  c.raw_.resize(d);
  return c;
}

ObstacleDecision ObstacleClassifier::classify(std::span<const float> x, std::size_t* missing) noexcept {
  const std::size_t d = features_.size();
  const std::size_t k = classes_.size();
  if (x.size() < d) return {};
  for (std::size_t j = 0; j < d; ++j) {
    const float v = x[j];
    if (std::isnan(v)) {
      x_[static_cast<Eigen::Index>(j)] = 0.0F;
      if (missing != nullptr) ++*missing;
    } else {
      x_[static_cast<Eigen::Index>(j)] = (v - offset_[j]) * inv_scale_[j];
    }
  }
  if (kernel_ == KernelKind::rbf) {
    dot_.noalias() = sv_ * x_;
    const float x2 = x_.squaredNorm();
    // max(0, .): rounding may leave a tiny negative distance next to a support vector.
    kernel_values_ = ((sv_norm2_ - 2.0F * dot_.array() + x2).max(0.0F) * -gamma_).exp();
  }
  std::size_t p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j, ++p) {
      float sum = 0.0F;
      if (kernel_ == KernelKind::rbf) {
        const auto si = static_cast<Eigen::Index>(start_[i]), ci = static_cast<Eigen::Index>(count_[i]);
        const auto sj = static_cast<Eigen::Index>(start_[j]), cj = static_cast<Eigen::Index>(count_[j]);
        sum = (coef_[j - 1].segment(si, ci) * kernel_values_.segment(si, ci)).sum() +
              (coef_[i].segment(sj, cj) * kernel_values_.segment(sj, cj)).sum();
      } else {
        sum = weights_[p].dot(x_);
      }
      decision_[p] = sum - rho_[p];
    }
  }
  for (std::uint32_t& v : votes_) v = 0;
  p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j, ++p) ++votes_[decision_[p] > 0.0F ? i : j];
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < k; ++i) {
    if (votes_[i] > votes_[best]) best = i;
  }
  float margin = std::numeric_limits<float>::infinity();
  p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j, ++p) {
      if (i == best || j == best) margin = std::fmin(margin, std::fabs(decision_[p]));
    }
  }
  return {classes_[best], margin};
}

Result<ClassificationSummary> ObstacleClassifier::classify_sweep(const PointFeatures& features,
                                                                 std::span<const GroundLabel> ground,
                                                                 std::span<ObstacleKind> kind,
                                                                 std::span<float> margin) noexcept {
  if (kind.size() < ground.size() || margin.size() < ground.size()) return fail(Error::invalid_argument);
  const std::size_t d = features_.size();
  ClassificationSummary s;
  for (std::size_t i = 0; i < ground.size(); ++i) {
    if (ground[i] != GroundLabel::obstacle) {
      kind[i] = ground[i] == GroundLabel::ground ? ObstacleKind::ground : ObstacleKind::unknown;
      margin[i] = 0.0F;
      continue;
    }
    features.vector_of(i, features_, std::span<float>(raw_.data(), d));
    const ObstacleDecision r = classify(raw_, &s.missing_values);
    kind[i] = r.kind;
    margin[i] = r.margin;
    ++s.classified;
    s.soft += r.kind == ObstacleKind::soft ? 1U : 0U;
    s.hard += r.kind == ObstacleKind::hard ? 1U : 0U;
    s.ground += r.kind == ObstacleKind::ground ? 1U : 0U;
  }
  return s;
}

}  // namespace footing::obstacles
