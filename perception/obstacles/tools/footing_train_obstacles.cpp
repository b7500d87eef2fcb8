// footing-train-obstacles: bench obstacle feature files -> soft/hard obstacle model file
// (LIBSVM, paper 001), with cross-validated and held-out figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "feature_table.hpp"
#include "footing/obstacles/obstacle_classifier.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/tool/run_tool.hpp"
#include "svm_training.hpp"

using namespace footing;
using namespace footing::obstacles;
using namespace footing::obstacles::tools;

namespace {

constexpr const char* kDescription =
    "Trains the soft/hard obstacle classifier (an SVM through LIBSVM, paper 001; docs/obstacles.md) on the "
    "feature files footing-bench --obstacle-features writes, prints the cross-validated accuracy and, with "
    "--test, the accuracy and per-class recall and precision on held-out files, per scenario, and writes "
    "the model file footing-bench --obstacle-model reads (docs/file-formats.md, \"Obstacle model file\").";

struct Options {
  std::vector<std::string> features, test;
  std::string out;
  std::string used = "f10,f15,f18";
  std::string classes = "soft,hard";
  std::string kernel = "rbf";
  std::vector<double> costs{10.0};
  std::vector<double> gammas{0.0};
  std::size_t per_class = 4000;
  std::uint32_t seed = 1;
  int folds = 5;
  std::vector<std::string> train_scenarios, test_scenarios;
  bool balance = false;
  bool verbose = false;
  std::size_t select = 0;
  std::size_t exhaustive = 3;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--features", o.features, "training feature files (footing-bench --obstacle-features)")
      ->type_name("FILE.csv...")
      ->required();
  app.add_option("--out", o.out, "the model file to write")->type_name("MODEL.fobs")->required();
  app.add_option("--features-used", o.used, "the features, paper numbers (default: 001's best triple)")
      ->type_name("f10,f15,f18")
      ->capture_default_str();
  app.add_option("--classes", o.classes, "the classes to tell apart")
      ->type_name("soft,hard|ground,soft,hard")
      ->check(tool::one_of({"soft,hard", "ground,soft,hard"}))
      ->capture_default_str();
  app.add_option("--kernel", o.kernel, "LIBSVM's kernel: rbf (the paper's) or linear")
      ->type_name("rbf|linear")
      ->check(tool::one_of({"rbf", "linear"}))
      ->capture_default_str();
  app.add_option("--cost", o.costs, "C values to try (cross-validated; the best is kept)")
      ->type_name("C...")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--gamma", o.gammas, "rbf gamma values to try, 1/unit^2 of the standardised features (0: 1/features)")
      ->type_name("G...")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--per-class", o.per_class, "training rows drawn per class at random (0: all)")
      ->type_name("N")
      ->capture_default_str();
  app.add_flag("--balance-scenarios", o.balance,
               "split each class's --per-class draw evenly over the scenarios that have rows of it");
  app.add_option("--seed", o.seed, "seed of the draw and of LIBSVM's cross-validation folds")
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--folds", o.folds, "cross-validation folds (< 2: none)")->type_name("K")->capture_default_str();
  app.add_option("--train-scenarios", o.train_scenarios, "train on these scenarios' rows only (default: all)")
      ->type_name("NAME,...")
      ->delimiter(',');
  app.add_option("--test", o.test, "held-out feature files to score the model on (never the training rows)")
      ->type_name("FILE.csv...");
  app.add_option("--test-scenarios", o.test_scenarios, "score these scenarios' rows of the --test files only")
      ->type_name("NAME,...")
      ->delimiter(',');
  app.add_flag("--verbose", o.verbose, "LIBSVM's own progress output");
  app.add_option("--select", o.select,
                 "paper 001's feature selection over the --features-used candidates, scored by the held-out "
                 "soft+hard accuracy on --test (required): every single feature, pair and triple "
                 "(--select-exhaustive), then greedy growth from the best up to N features; prints the best of each size (the model written is "
                 "the final vector's). Uses --cost/--gamma's first values and no cross-validation")
      ->type_name("N");
  app.add_option("--select-exhaustive", o.exhaustive,
                 "--select tries every vector of up to K features (1..3; 3: 1,771 triples of 23), then grows greedily")
      ->type_name("K")
      ->check(CLI::Range(std::size_t{1}, std::size_t{3}))
      ->capture_default_str();
}

bool listed(const std::vector<std::string>& names, const std::string& s) {
  if (names.empty()) return true;
  for (const auto& n : names) {
    if (n == s) return true;
  }
  return false;
}

std::string pct(double v) {
  if (v < 0.0) return "   -  ";
  char b[32];
  std::snprintf(b, sizeof b, "%6.2f", 100.0 * v);
  return b;
}

void print_scores(const char* label, const Confusion& c) {
  const ObstacleKind soft_hard[] = {ObstacleKind::soft, ObstacleKind::hard};
  std::printf("  %-14s soft+hard %6zu rows  accuracy %s %%  soft recall %s precision %s  hard recall %s precision %s",
              label, c.total(ObstacleKind::soft) + c.total(ObstacleKind::hard), pct(c.accuracy(soft_hard)).c_str(),
              pct(c.recall(ObstacleKind::soft)).c_str(), pct(c.precision(ObstacleKind::soft, soft_hard)).c_str(),
              pct(c.recall(ObstacleKind::hard)).c_str(), pct(c.precision(ObstacleKind::hard, soft_hard)).c_str());
  const auto& g = c.n[0];
  std::printf("  | true ground %zu -> ground %zu soft %zu hard %zu\n", c.total(ObstacleKind::ground), g[0], g[1], g[2]);
}

// Held-out soft+hard accuracy of a model trained on `features`; -1 when training fails.
double held_out(const FeatureTable& table, const std::vector<std::size_t>& rows, TrainingOptions t,
                const std::vector<Feature>& features, const FeatureTable& test, const std::vector<std::size_t>& test_rows) {
  t.features = features;
  t.folds = 0;
  t.costs.resize(1);
  t.gammas.resize(1);
  TrainingReport report;
  auto model = train_obstacle_model(table, rows, t, report);
  if (!model) return -1.0;
  auto c = ObstacleClassifier::create(*model);
  if (!c) return -1.0;
  const Confusion conf = score_rows(*c, test, test_rows);
  const ObstacleKind soft_hard[] = {ObstacleKind::soft, ObstacleKind::hard};
  return conf.accuracy(soft_hard);
}

// Paper 001's selection (its Table II): all singles, pairs and triples of the candidates
// (up to `exhaustive` features), then greedy growth from the best. Returns the final vector.
std::vector<Feature> select_features(const FeatureTable& table, const std::vector<std::size_t>& rows,
                                     const TrainingOptions& t, const FeatureTable& test,
                                     const std::vector<std::size_t>& test_rows, std::size_t up_to,
                                     std::size_t exhaustive) {
  const std::vector<Feature>& pool = t.features;
  const std::size_t n = pool.size();
  struct Scored {
    double accuracy;
    std::vector<Feature> f;
  };
  std::vector<Feature> best_vector;
  const auto report = [](const char* what, std::vector<Scored>& all) {
    std::sort(all.begin(), all.end(), [](const Scored& a, const Scored& b) { return a.accuracy > b.accuracy; });
    std::printf("%s (%zu tried), best 5 by held-out soft+hard accuracy:\n", what, all.size());
    for (std::size_t i = 0; i < std::min<std::size_t>(5, all.size()); ++i) {
      std::printf("  %-40s %s %%\n", feature_list(all[i].f).c_str(), pct(all[i].accuracy).c_str());
    }
    std::fflush(stdout);
  };
  for (std::size_t size = 1; size <= std::min(exhaustive, std::min(n, up_to)); ++size) {
    std::vector<Scored> all;
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = size >= 2 ? a + 1 : n; b < (size >= 2 ? n : n + 1); ++b) {
        for (std::size_t c = size >= 3 ? b + 1 : n; c < (size >= 3 ? n : n + 1); ++c) {
          std::vector<Feature> f{pool[a]};
          if (size >= 2) f.push_back(pool[b]);
          if (size >= 3) f.push_back(pool[c]);
          all.push_back({held_out(table, rows, t, f, test, test_rows), f});
        }
      }
    }
    report(size == 1 ? "single features" : size == 2 ? "pairs" : "triples", all);
    best_vector = all.front().f;
  }
  while (best_vector.size() < std::min(n, up_to)) {
    std::vector<Scored> all;
    for (const Feature f : pool) {
      if (std::find(best_vector.begin(), best_vector.end(), f) != best_vector.end()) continue;
      auto v = best_vector;
      v.push_back(f);
      all.push_back({held_out(table, rows, t, v, test, test_rows), v});
    }
    const std::string what = "greedy, " + std::to_string(best_vector.size() + 1) + " features";
    report(what.c_str(), all);
    best_vector = all.front().f;
  }
  return best_vector;
}

int train(const Options& o) {
  TrainingOptions t;
  auto used = parse_feature_list(o.used);
  if (!used) throw tool::UsageError("--features-used: " + used.error().message);
  t.features = *used;
  if (o.classes == "ground,soft,hard") t.classes = {ObstacleKind::ground, ObstacleKind::soft, ObstacleKind::hard};
  t.kernel = o.kernel == "linear" ? KernelKind::linear : KernelKind::rbf;
  t.costs = o.costs;
  t.gammas = o.gammas;
  t.per_class = o.per_class;
  t.balance_scenarios = o.balance;
  t.seed = o.seed;
  t.folds = o.folds;
  t.verbose = o.verbose;

  FeatureTable table;
  for (const auto& f : o.features) {
    if (auto l = load_feature_table(f, table); !l) {
      std::fprintf(stderr, "footing-train-obstacles: %s\n", l.error().message.c_str());
      return 1;
    }
    t.note += (t.note.empty() ? "trained on " : " ") + f;
  }
  if (!o.train_scenarios.empty()) {
    t.note += " (scenarios";
    for (const auto& s : o.train_scenarios) t.note += " " + s;
    t.note += ")";
  }
  if (t.note.size() > 4000) t.note.resize(4000);
  std::vector<std::size_t> rows;
  std::size_t other_scenario = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (listed(o.train_scenarios, table.scenarios[table.rows[r].scenario])) {
      rows.push_back(r);
    } else {
      ++other_scenario;
    }
  }
  std::printf("read %zu rows from %zu file(s) (%zu blank lines); %zu rows of other scenarios left out\n",
              table.rows.size(), o.features.size(), table.blank_lines, other_scenario);
  if (rows.empty()) {
    std::fprintf(stderr, "footing-train-obstacles: no training row (check --train-scenarios)\n");
    return 1;
  }
  if (o.select > 0) {
    if (o.test.empty()) throw tool::UsageError("--select needs --test (held-out feature files)");
    FeatureTable test;
    for (const auto& f : o.test) {
      if (auto l = load_feature_table(f, test); !l) {
        std::fprintf(stderr, "footing-train-obstacles: %s\n", l.error().message.c_str());
        return 1;
      }
    }
    std::vector<std::size_t> test_rows;
    for (std::size_t r = 0; r < test.rows.size(); ++r) {
      if (listed(o.test_scenarios, test.scenarios[test.rows[r].scenario])) test_rows.push_back(r);
    }
    t.features = select_features(table, rows, t, test, test_rows, o.select, o.exhaustive);
    std::printf("selected %s\n", feature_list(t.features).c_str());
  }
  TrainingReport report;
  auto model = train_obstacle_model(table, rows, t, report);
  if (!model) {
    std::fprintf(stderr, "footing-train-obstacles: training failed: %s\n", model.error().message.c_str());
    return 1;
  }
  std::printf("features %s, kernel %s, classes %s; rows used per class:", feature_list(t.features).c_str(),
              o.kernel.c_str(), o.classes.c_str());
  for (std::size_t c = 0; c < t.classes.size(); ++c) {
    std::printf(" %s %zu of %zu", std::string(to_string(t.classes[c])).c_str(), report.used[c], report.available[c]);
  }
  std::printf("; rows of other kinds left out %zu\n", report.other_kind);
  std::printf("missing values (NaN, set to the mean) per feature:");
  for (std::size_t j = 0; j < t.features.size(); ++j) {
    std::printf(" f%d %zu", static_cast<int>(t.features[j]), report.missing[j]);
  }
  std::printf("\n");
  for (std::size_t i = 0; i < report.grid.size(); ++i) {
    const GridPoint& g = report.grid[i];
    std::printf("  C %-8g gamma %-8g %d-fold cv accuracy %s %%", g.cost, g.gamma, o.folds, pct(g.cv_accuracy).c_str());
    for (std::size_t c = 0; c < g.cv_recall.size(); ++c) {
      std::printf("  %s recall %s", std::string(to_string(t.classes[c])).c_str(), pct(g.cv_recall[c]).c_str());
    }
    std::printf("%s\n", i == report.chosen ? "   <- kept" : "");
  }
  std::printf("support vectors %zu (", model->sv_count());
  for (std::size_t c = 0; c < model->classes.size(); ++c) {
    std::printf("%s%s %u", c ? ", " : "", std::string(to_string(model->classes[c])).c_str(), model->sv_per_class[c]);
  }
  std::printf("); training %.2f s cpu\n", report.train_s);

  const auto bytes = encode_obstacle_model(*model);
  {
    std::ofstream f(o.out, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) {
      std::fprintf(stderr, "footing-train-obstacles: %s: cannot write\n", o.out.c_str());
      return 1;
    }
  }
  std::printf("wrote %s (%zu bytes)\n", o.out.c_str(), bytes.size());

  if (!o.test.empty()) {
    FeatureTable test;
    for (const auto& f : o.test) {
      if (auto l = load_feature_table(f, test); !l) {
        std::fprintf(stderr, "footing-train-obstacles: %s\n", l.error().message.c_str());
        return 1;
      }
    }
    auto classifier = ObstacleClassifier::create(*model);
    if (!classifier) {
      std::fprintf(stderr, "footing-train-obstacles: the trained model does not load\n");
      return 1;
    }
    std::printf("held out (%zu rows of %zu file(s)):\n", test.rows.size(), o.test.size());
    Confusion all;
    std::size_t missing = 0;
    for (std::uint32_t s = 0; s < test.scenarios.size(); ++s) {
      if (!listed(o.test_scenarios, test.scenarios[s])) continue;
      std::vector<std::size_t> rs;
      for (std::size_t r = 0; r < test.rows.size(); ++r) {
        if (test.rows[r].scenario == s) rs.push_back(r);
      }
      const Confusion c = score_rows(*classifier, test, rs, &missing);
      print_scores(test.scenarios[s].c_str(), c);
      for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 4; ++j) all.n[i][j] += c.n[i][j];
      }
    }
    print_scores("all", all);
    std::printf("  missing values set to the mean: %zu\n", missing);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-train-obstacles", kDescription, [&](CLI::App& app) { define_options(app, o); },
      [&] { return train(o); });
}
