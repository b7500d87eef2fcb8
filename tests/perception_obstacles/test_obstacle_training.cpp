// Training the obstacle classifier with LIBSVM (perception/obstacles/tools: svm_training,
// feature_table) and the in-memory decision against LIBSVM's own.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <libsvm/svm.h>

#include "feature_table.hpp"
#include "footing/obstacles/obstacle_classifier.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "svm_training.hpp"

using namespace footing;
using namespace footing::obstacles;
using namespace footing::obstacles::tools;

namespace {

// Separable synthetic rows: soft points have a small largest eigenvalue (f10) and a narrow
// connected width (f15), hard ones a large f10 and a wide f15, with Gaussian scatter; f18
// is noise common to both. A few NaN in f18 (missing values) on both sides.
FeatureTable synthetic(std::uint32_t seed, std::size_t per_class) {
  FeatureTable t;
  t.scenarios = {"synthetic"};
  std::mt19937 rng(seed);
  std::normal_distribution<float> n01(0.0F, 1.0F);
  for (std::size_t i = 0; i < 2 * per_class; ++i) {
    FeatureRow r;
    const bool hard = i % 2 == 1;
    r.kind = hard ? ObstacleKind::hard : ObstacleKind::soft;
    r.f.fill(0.0F);
    r.f[feature_index(Feature::eigen_max)] = (hard ? 0.020F : 0.005F) + 0.002F * n01(rng);
    r.f[feature_index(Feature::connected_width)] = (hard ? 0.6F : 0.15F) + 0.08F * n01(rng);
    r.f[feature_index(Feature::projected_height)] = i % 17 == 0 ? std::nanf("") : 0.3F + 0.1F * n01(rng);
    t.rows.push_back(r);
  }
  return t;
}

TrainingOptions options(KernelKind kernel) {
  TrainingOptions o;
  o.features = {Feature::eigen_max, Feature::connected_width, Feature::projected_height};
  o.kernel = kernel;
  o.costs = {1.0, 10.0};
  o.gammas = {0.0, 1.0};
  o.per_class = 300;
  o.seed = 3;
  o.folds = 3;
  return o;
}

// The ObstacleModel rebuilt as LIBSVM's svm_model (the struct svm.h declares), to compare
// decision values with svm_predict_values.
struct LibsvmCopy {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> sv;
  std::vector<std::vector<double>> coef;
  std::vector<double*> coef_rows;
  std::vector<double> rho;
  std::vector<int> label, n_sv;
  svm_model model{};

  explicit LibsvmCopy(const ObstacleModel& m) {
    const std::size_t d = m.dimensions(), l = m.sv_count(), k = m.classes.size();
    nodes.resize(l * (d + 1));
    for (std::size_t i = 0; i < l; ++i) {
      for (std::size_t j = 0; j < d; ++j) nodes[i * (d + 1) + j] = {static_cast<int>(j + 1), m.support_vectors[i * d + j]};
      nodes[i * (d + 1) + d] = {-1, 0.0};
      sv.push_back(&nodes[i * (d + 1)]);
    }
    for (std::size_t r = 0; r + 1 < k; ++r) coef.emplace_back(m.coefficients.begin() + static_cast<std::ptrdiff_t>(r * l),
                                                              m.coefficients.begin() + static_cast<std::ptrdiff_t>((r + 1) * l));
    for (auto& c : coef) coef_rows.push_back(c.data());
    rho = m.rho;
    for (std::size_t c = 0; c < k; ++c) {
      label.push_back(static_cast<int>(m.classes[c]));
      n_sv.push_back(static_cast<int>(m.sv_per_class[c]));
    }
    model.param.svm_type = C_SVC;
    model.param.kernel_type = m.kernel == KernelKind::rbf ? RBF : LINEAR;
    model.param.gamma = m.gamma;
    model.nr_class = static_cast<int>(k);
    model.l = static_cast<int>(l);
    model.SV = sv.data();
    model.sv_coef = coef_rows.data();
    model.rho = rho.data();
    model.label = label.data();
    model.nSV = n_sv.data();
  }

  double decision(const ObstacleModel& m, const FeatureRow& row) {
    std::vector<svm_node> x;
    for (std::size_t j = 0; j < m.dimensions(); ++j) {
      const double v = row.f[feature_index(m.features[j])];
      x.push_back({static_cast<int>(j + 1), std::isnan(v) ? 0.0 : (v - m.offset[j]) / m.scale[j]});
    }
    x.push_back({-1, 0.0});
    double dec = 0.0;
    svm_predict_values(&model, x.data(), &dec);
    return dec;
  }
};

}  // namespace

TEST_CASE("a classifier trained on separable synthetic features classifies held-out ones") {
  for (const KernelKind kernel : {KernelKind::rbf, KernelKind::linear}) {
    const FeatureTable train = synthetic(11, 400);
    TrainingReport report;
    const auto model = train_obstacle_model(train, {}, options(kernel), report);
    REQUIRE(model);
    CHECK(report.used == std::vector<std::size_t>{300, 300});
    CHECK(report.available == std::vector<std::size_t>{400, 400});
    CHECK(report.missing[2] > 0);
    CHECK(report.grid.size() == (kernel == KernelKind::rbf ? 4U : 2U));
    CHECK(report.grid[report.chosen].cv_accuracy > 0.97);
    CHECK(model->cv_accuracy == report.grid[report.chosen].cv_accuracy);
    // The scaling is the training rows' mean and standard deviation.
    CHECK(model->offset[0] == Approx(0.0125).epsilon(0.05));
    CHECK(model->scale[1] == Approx(0.24).epsilon(0.15));

    // Through the file format, then on rows drawn with another seed.
    const auto decoded = decode_obstacle_model(encode_obstacle_model(*model));
    REQUIRE(decoded);
    auto classifier = ObstacleClassifier::create(*decoded);
    REQUIRE(classifier);
    const FeatureTable test = synthetic(99, 500);
    const Confusion c = score_rows(*classifier, test, {});
    CHECK(c.recall(ObstacleKind::soft) > 0.98);
    CHECK(c.recall(ObstacleKind::hard) > 0.98);
    const ObstacleKind soft_hard[] = {ObstacleKind::soft, ObstacleKind::hard};
    CHECK(c.precision(ObstacleKind::hard, soft_hard) > 0.98);
    CHECK(c.accuracy(soft_hard) > 0.98);

    // The in-memory decision is LIBSVM's: same decision value (float vs double).
    LibsvmCopy libsvm(*decoded);
    std::vector<float> x(decoded->dimensions());
    std::size_t agree = 0;
    for (std::size_t r = 0; r < 200; ++r) {
      const FeatureRow& row = test.rows[r];
      for (std::size_t j = 0; j < x.size(); ++j) x[j] = row.f[feature_index(decoded->features[j])];
      const double ref = libsvm.decision(*decoded, row);
      const ObstacleDecision d = classifier->classify(x);
      CHECK(std::fabs(static_cast<double>(d.margin) - std::fabs(ref)) < 1e-3 * std::max(1.0, std::fabs(ref)));
      const ObstacleKind ref_kind = ref > 0.0 ? decoded->classes[0] : decoded->classes[1];
      agree += d.kind == ref_kind ? 1U : 0U;
    }
    CHECK(agree == 200);
  }
}

TEST_CASE("training refuses what it cannot train") {
  const FeatureTable t = synthetic(1, 20);
  TrainingReport report;
  TrainingOptions o = options(KernelKind::rbf);
  o.classes = {ObstacleKind::ground, ObstacleKind::soft, ObstacleKind::hard};  // no ground row
  const auto r = train_obstacle_model(t, {}, o, report);
  REQUIRE_FALSE(r);
  CHECK(r.error().message.find("ground") != std::string::npos);
  o = options(KernelKind::rbf);
  o.features.clear();
  CHECK_FALSE(train_obstacle_model(t, {}, o, report));
  o = options(KernelKind::rbf);
  o.costs = {-1.0};
  CHECK_FALSE(train_obstacle_model(t, {}, o, report));
}

TEST_CASE("the bench's feature file is read by column name, errors name the line and field") {
  std::string text = "# footing obstacle features, version 1\nscenario,sweep,point,kind,object,height_m";
  for (int f = 1; f <= 23; ++f) text += ",f" + std::to_string(f);
  text += "\n";
  std::string row = "park_edge,3,17,hard,2,0.3100";
  for (int f = 1; f <= 23; ++f) row += f == 19 ? ",nan" : "," + std::to_string(f) + ".5";
  FeatureTable t;
  REQUIRE(parse_feature_table(text + row + "\n\n" + row + "\n", t));
  REQUIRE(t.rows.size() == 2);
  CHECK(t.blank_lines == 1);
  CHECK(t.scenarios == std::vector<std::string>{"park_edge"});
  CHECK(t.rows[0].kind == ObstacleKind::hard);
  CHECK(t.rows[0].sweep == 3);
  CHECK(t.rows[0].point == 17);
  CHECK(t.rows[0].object == 2);
  CHECK(t.value(0, Feature::eigen_max) == 10.5F);
  CHECK(std::isnan(t.value(0, Feature::incidence)));

  FeatureTable bad;
  std::string broken = row;
  broken.replace(broken.find("12.5"), 4, "abc");
  const auto e = parse_feature_table(text + broken + "\n", bad);
  REQUIRE_FALSE(e);
  CHECK(e.error().message.find("3: field 'f12'") == 0);
  const auto v = parse_feature_table("# footing obstacle features, version 2\n", bad);
  REQUIRE_FALSE(v);
  CHECK(v.error().code == Error::version_mismatch);
  std::string kind = row;
  kind.replace(kind.find("hard"), 4, "rock");
  CHECK(parse_feature_table(text + kind + "\n", bad).error().message.find("kind") != std::string::npos);

  CHECK(parse_feature_list("f10,f15,18") == std::vector<Feature>{Feature::eigen_max, Feature::connected_width, Feature::projected_height});
  CHECK_FALSE(parse_feature_list("f10,f24"));
  CHECK_FALSE(parse_feature_list("f10,f10"));
}

TEST_CASE("--balance-scenarios splits each class's draw over the scenarios") {
  FeatureTable t = synthetic(5, 200);  // scenario 0: 200 soft, 200 hard
  FeatureTable small = synthetic(6, 20);
  t.scenarios.push_back("small");
  for (FeatureRow r : small.rows) {
    r.scenario = 1;  // 20 soft, 20 hard
    t.rows.push_back(r);
  }
  TrainingOptions o = options(KernelKind::linear);
  o.costs = {1.0};
  o.folds = 0;
  o.per_class = 100;
  TrainingReport report;
  REQUIRE(train_obstacle_model(t, {}, o, report));
  CHECK(report.used == std::vector<std::size_t>{100, 100});  // a draw over both: mostly scenario 0
  o.balance_scenarios = true;
  REQUIRE(train_obstacle_model(t, {}, o, report));
  // 50 each, the small scenario has 20: 70 per class.
  CHECK(report.used == std::vector<std::size_t>{70, 70});
  CHECK(report.available == std::vector<std::size_t>{220, 220});
}
