// LIBSVM training and held-out scoring (svm_training.hpp).
#include "svm_training.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <numeric>
#include <random>

#include <libsvm/svm.h>

namespace footing::obstacles::tools {
namespace {

void quiet(const char*) {}

// The scaled problem of the drawn rows, LIBSVM's dense-as-sparse layout: every feature is
// stored, zeros included (index 1..d, then index -1), so a support vector's values are all
// there when the model is copied out.
struct Problem {
  std::vector<double> y;
  std::vector<svm_node> nodes;
  std::vector<svm_node*> x;
  svm_problem prob{};
};

svm_parameter parameters(const TrainingOptions& o, double cost, double gamma) {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = o.kernel == KernelKind::rbf ? RBF : LINEAR;
  p.degree = 3;
  p.gamma = o.kernel == KernelKind::rbf ? gamma : 0.0;
  p.coef0 = 0.0;
  p.cache_size = o.cache_mb;
  p.eps = o.eps;
  p.C = cost;
  p.nr_weight = 0;
  p.weight_label = nullptr;
  p.weight = nullptr;
  p.nu = 0.5;
  p.p = 0.1;
  p.shrinking = 1;
  p.probability = 0;
  return p;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

Detailed<ObstacleModel> train_obstacle_model(const FeatureTable& table, std::span<const std::size_t> rows,
                                             const TrainingOptions& o, TrainingReport& report) {
  const std::size_t d = o.features.size();
  const std::size_t k = o.classes.size();
  if (d == 0) return fail(Error::invalid_argument, "no feature to train on");
  if (k < 2 || k > kMaxObstacleClasses) return fail(Error::invalid_argument, "2 or 3 classes are trained, not " + std::to_string(k));
  for (const ObstacleKind c : o.classes) {
    if (c == ObstacleKind::unknown) return fail(Error::invalid_argument, "unknown is not a class to train");
  }
  if (o.costs.empty() || (o.kernel == KernelKind::rbf && o.gammas.empty())) {
    return fail(Error::invalid_argument, "no C or gamma to try");
  }
  for (const double c : o.costs) {
    if (!(std::isfinite(c) && c > 0.0)) return fail(Error::invalid_argument, "C " + std::to_string(c) + " must be > 0");
  }
  for (const double g : o.gammas) {
    if (!(std::isfinite(g) && g >= 0.0)) return fail(Error::invalid_argument, "gamma " + std::to_string(g) + " must be >= 0");
  }

  // Rows per class, then a seeded draw of at most per_class of each.
  std::vector<std::vector<std::size_t>> by_class(k);
  report = TrainingReport{};
  const auto consider = [&](std::size_t r) {
    const ObstacleKind kind = table.rows[r].kind;
    for (std::size_t c = 0; c < k; ++c) {
      if (o.classes[c] == kind) {
        by_class[c].push_back(r);
        return;
      }
    }
    ++report.other_kind;
  };
  if (rows.empty()) {
    for (std::size_t r = 0; r < table.rows.size(); ++r) consider(r);
  } else {
    for (const std::size_t r : rows) consider(r);
  }
  std::mt19937_64 rng(o.seed);
  std::vector<std::size_t> drawn;
  for (std::size_t c = 0; c < k; ++c) {
    auto& v = by_class[c];
    report.available.push_back(v.size());
    if (v.empty()) return fail(Error::invalid_argument, "no training row of class " + std::string(to_string(o.classes[c])));
    // Partial Fisher-Yates with the seeded engine: the first n of w are the draw.
    const auto draw = [&rng](std::vector<std::size_t>& w, std::size_t n) {
      if (n == 0 || w.size() <= n) return;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = i + static_cast<std::size_t>(rng() % (w.size() - i));
        std::swap(w[i], w[j]);
      }
      w.resize(n);
    };
    if (o.balance_scenarios && o.per_class > 0) {
      std::vector<std::vector<std::size_t>> by_scenario(table.scenarios.size());
      for (const std::size_t r : v) by_scenario[table.rows[r].scenario].push_back(r);
      std::size_t with_rows = 0;
      for (const auto& w : by_scenario) with_rows += w.empty() ? 0U : 1U;
      v.clear();
      for (auto& w : by_scenario) {
        draw(w, (o.per_class + with_rows - 1) / with_rows);
        v.insert(v.end(), w.begin(), w.end());
      }
    } else {
      draw(v, o.per_class);
    }
    std::sort(v.begin(), v.end());
    report.used.push_back(v.size());
    drawn.insert(drawn.end(), v.begin(), v.end());  // class by class: LIBSVM's label order
  }

  // Scaling: mean and standard deviation of the drawn rows, NaN left out; a constant
  // feature gets scale 1.
  ObstacleModel m;
  m.kernel = o.kernel;
  m.features = o.features;
  m.classes = o.classes;
  m.seed = o.seed;
  m.note = o.note;
  m.training_rows = static_cast<std::uint32_t>(drawn.size());
  report.missing.assign(d, 0);
  for (std::size_t j = 0; j < d; ++j) {
    double sum = 0.0, sum2 = 0.0;
    std::size_t n = 0;
    for (const std::size_t r : drawn) {
      const double v = table.value(r, o.features[j]);
      if (std::isnan(v)) {
        ++report.missing[j];
        continue;
      }
      sum += v;
      sum2 += v * v;
      ++n;
    }
    const double mean = n ? sum / static_cast<double>(n) : 0.0;
    const double var = n ? std::max(0.0, sum2 / static_cast<double>(n) - mean * mean) : 0.0;
    const double sd = std::sqrt(var);
    m.offset.push_back(mean);
    m.scale.push_back(sd > 1e-12 * std::max(1.0, std::fabs(mean)) ? sd : 1.0);
  }

  Problem p;
  const std::size_t n = drawn.size();
  p.y.resize(n);
  p.nodes.resize(n * (d + 1));
  p.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = drawn[i];
    p.y[i] = static_cast<double>(static_cast<int>(table.rows[r].kind));
    svm_node* row = &p.nodes[i * (d + 1)];
    for (std::size_t j = 0; j < d; ++j) {
      const double v = table.value(r, o.features[j]);
      row[j].index = static_cast<int>(j + 1);
      row[j].value = std::isnan(v) ? 0.0 : (v - m.offset[j]) / m.scale[j];
    }
    row[d].index = -1;
    row[d].value = 0.0;
    p.x[i] = row;
  }
  p.prob.l = static_cast<int>(n);
  p.prob.y = p.y.data();
  p.prob.x = p.x.data();
  svm_set_print_string_function(o.verbose ? nullptr : &quiet);

  // Grid of (C, gamma) by cross-validated accuracy.
  const std::vector<double> gammas = o.kernel == KernelKind::rbf ? o.gammas : std::vector<double>{0.0};
  std::vector<double> target(n);
  for (const double cost : o.costs) {
    for (const double g : gammas) {
      GridPoint gp;
      gp.cost = cost;
      gp.gamma = o.kernel == KernelKind::rbf ? (g > 0.0 ? g : 1.0 / static_cast<double>(d)) : 0.0;
      const svm_parameter param = parameters(o, gp.cost, gp.gamma);
      if (const char* err = svm_check_parameter(&p.prob, &param)) return fail(Error::invalid_argument, std::string("LIBSVM: ") + err);
      if (o.folds >= 2) {
        std::srand(o.seed);  // svm_cross_validation's fold draw
        svm_cross_validation(&p.prob, &param, o.folds, target.data());
        std::size_t right = 0;
        std::vector<std::size_t> right_c(k, 0), n_c(k, 0);
        for (std::size_t i = 0; i < n; ++i) {
          const bool hit = target[i] == p.y[i];
          right += hit ? 1U : 0U;
          for (std::size_t c = 0; c < k; ++c) {
            if (p.y[i] == static_cast<double>(static_cast<int>(o.classes[c]))) {
              ++n_c[c];
              right_c[c] += hit ? 1U : 0U;
            }
          }
        }
        gp.cv_accuracy = static_cast<double>(right) / static_cast<double>(n);
        for (std::size_t c = 0; c < k; ++c) gp.cv_recall.push_back(static_cast<double>(right_c[c]) / static_cast<double>(n_c[c]));
      }
      report.grid.push_back(gp);
    }
  }
  for (std::size_t i = 1; i < report.grid.size(); ++i) {
    if (report.grid[i].cv_accuracy > report.grid[report.chosen].cv_accuracy) report.chosen = i;
  }
  const GridPoint& best = report.grid[report.chosen];
  m.cost = best.cost;
  m.gamma = best.gamma;
  m.cv_accuracy = best.cv_accuracy >= 0.0 ? best.cv_accuracy : std::nan("");

  const svm_parameter param = parameters(o, best.cost, best.gamma);
  const double t0 = cpu_seconds();
  std::srand(o.seed);
  svm_model* sm = svm_train(&p.prob, &param);
  report.train_s = cpu_seconds() - t0;
  if (sm == nullptr) return fail(Error::invalid_argument, "LIBSVM: svm_train gave no model");
  // Copy out: classes (LIBSVM's order), nSV, SVs (sparse nodes: absent = 0), coef, rho.
  const auto l = static_cast<std::size_t>(sm->l);
  const auto kk = static_cast<std::size_t>(sm->nr_class);
  Detailed<ObstacleModel> result = m;
  if (kk != k) {
    result = fail(Error::invalid_argument, "LIBSVM found " + std::to_string(kk) + " classes, " + std::to_string(k) + " were given");
  } else {
    ObstacleModel& out = *result;
    out.classes.clear();
    for (std::size_t c = 0; c < k; ++c) {
      out.classes.push_back(static_cast<ObstacleKind>(sm->label[c]));
      out.sv_per_class.push_back(static_cast<std::uint32_t>(sm->nSV[c]));
    }
    out.support_vectors.assign(l * d, 0.0);
    for (std::size_t i = 0; i < l; ++i) {
      for (const svm_node* node = sm->SV[i]; node->index != -1; ++node) {
        const auto j = static_cast<std::size_t>(node->index - 1);
        if (j < d) out.support_vectors[i * d + j] = node->value;
      }
    }
    for (std::size_t r = 0; r + 1 < k; ++r) {
      for (std::size_t i = 0; i < l; ++i) out.coefficients.push_back(sm->sv_coef[r][i]);
    }
    for (std::size_t q = 0; q < k * (k - 1) / 2; ++q) out.rho.push_back(sm->rho[q]);
  }
  svm_free_and_destroy_model(&sm);
  if (result) {
    if (auto c = check_obstacle_model(*result); !c) return std::unexpected(c.error());
  }
  return result;
}

std::size_t Confusion::total(ObstacleKind truth) const noexcept {
  const auto& row = n[static_cast<std::size_t>(truth)];
  return std::accumulate(row.begin(), row.end(), std::size_t{0});
}

double Confusion::recall(ObstacleKind k) const noexcept {
  const std::size_t t = total(k);
  const auto i = static_cast<std::size_t>(k);
  return t ? static_cast<double>(n[i][i]) / static_cast<double>(t) : -1.0;
}

double Confusion::precision(ObstacleKind k, std::span<const ObstacleKind> among) const noexcept {
  const auto i = static_cast<std::size_t>(k);
  std::size_t predicted = 0;
  for (const ObstacleKind t : among) predicted += n[static_cast<std::size_t>(t)][i];
  return predicted ? static_cast<double>(n[i][i]) / static_cast<double>(predicted) : -1.0;
}

double Confusion::accuracy(std::span<const ObstacleKind> kinds) const noexcept {
  std::size_t right = 0, all = 0;
  for (const ObstacleKind k : kinds) {
    const auto i = static_cast<std::size_t>(k);
    right += n[i][i];
    all += total(k);
  }
  return all ? static_cast<double>(right) / static_cast<double>(all) : -1.0;
}

Confusion score_rows(ObstacleClassifier& classifier, const FeatureTable& table, std::span<const std::size_t> rows,
                     std::size_t* missing) {
  Confusion c;
  std::vector<float> x(classifier.dimensions());
  const auto one = [&](std::size_t r) {
    const FeatureRow& row = table.rows[r];
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = row.f[feature_index(classifier.features()[j])];
    const ObstacleDecision d = classifier.classify(x, missing);
    ++c.n[static_cast<std::size_t>(row.kind)][static_cast<std::size_t>(d.kind)];
  };
  if (rows.empty()) {
    for (std::size_t r = 0; r < table.rows.size(); ++r) one(r);
  } else {
    for (const std::size_t r : rows) one(r);
  }
  return c;
}

}  // namespace footing::obstacles::tools
