// footing-incidence-experiment: trains a range-only and a (range bin, incidence bin)
// intensity model on one set of readings and scores both on another (issue #3,
// docs/intensity-model.md, "Incidence angle").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "footing/tool/run_tool.hpp"
#include "incidence_harness.hpp"
#include "readings.hpp"

using namespace footing;
using namespace footing::intensity;
using namespace footing::intensity::tools;
using namespace footing::intensity::bench;

namespace {

constexpr const char* kDescription =
    "Trains the paper's range-only intensity model and a model keyed on (range bin, incidence bin) -- one "
    "range-only model per incidence bin, chosen by each point's incidence -- on the training readings, and "
    "prints both models' accuracy on the test readings: per point (probability) and per segment (likelihood, "
    "the library's rule). docs/intensity-model.md, \"Incidence angle\", has the measurement and the "
    "commands.\nBoth files need range_m, intensity, material and incidence_rad columns (footing-collect "
    "writes "
    "them; bench/intensity/scan_to_readings.py converts footing-world-scan output).";

struct Options {
  std::string train, test;
  std::optional<std::string> segment_column, edges_deg;
  TrainingOptions training;
  ClassifierOptions classifier;
  std::size_t segment_size = 20, k = 4;
  double noise_deg = 0.0;
  std::uint64_t seed = 1;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--train", o.train, "comma-separated training CSVs")
      ->type_name("A.csv[,B.csv...]")
      ->required();
  app.add_option("--test", o.test, "comma-separated test CSVs (materials must occur in training)")
      ->type_name("C.csv[,D.csv...]")
      ->required();
  app.add_option("--segment-column", o.segment_column,
                 "rows with the same value form a segment (per test file); without it, each run of N "
                 "consecutive rows of one material is one")
      ->type_name("NAME");
  app.add_option("--segment-size", o.segment_size, "N for the above")
      ->type_name("N")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--incidence-bins", o.k, "K incidence bins at the training incidence's quantiles")
      ->type_name("K")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--incidence-edges-deg", o.edges_deg,
                 "explicit interior bin edges in degrees, e.g. 60,75,82 (overrides K)")
      ->type_name("L");
  app.add_option(
         "--incidence-noise-deg", o.noise_deg,
         "add N(0, S) degrees to the test incidence, as an estimate from the cloud's normals would be off "
         "(0: the true angle)")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of that noise")->type_name("N")->capture_default_str();
  app.add_option("--bin-m", o.training.bin_m, "training option, as footing-train")
      ->type_name("W")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--min-per-bin", o.training.min_per_bin, "training option, as footing-train")
      ->type_name("N")
      ->check(CLI::Range(std::uint32_t{2}, std::numeric_limits<std::uint32_t>::max()))
      ->capture_default_str();
  app.add_option("--max-borrow-bins", o.training.max_borrow_bins, "training option, as footing-train")
      ->type_name("K")
      ->capture_default_str();
  app.add_option("--max-fit-samples", o.training.max_fit_samples, "training option, as footing-train")
      ->type_name("S")
      ->check(CLI::Range(std::uint32_t{16}, std::numeric_limits<std::uint32_t>::max()))
      ->capture_default_str();
  app.add_option("--min-margin", o.classifier.min_likelihood_margin_nats,
                 "likelihood threshold for the coverage column")
      ->type_name("NATS")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = std::min(s.find(',', a), s.size());
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

// All files' rows in one set of columns; materials mapped by name onto `names` (the
// training set's names; a test file may not add any).
struct Columns {
  std::vector<float> range_m, intensity, incidence_rad;
  std::vector<std::uint16_t> material;
  std::vector<std::uint32_t> segment;
};

bool load(const std::vector<std::string>& files, const ColumnSpec& spec, bool add_materials,
          std::size_t segment_size, std::vector<std::string>& names, Columns& c) {
  std::uint32_t next_segment = 0;
  for (const auto& path : files) {
    auto t = load_readings(path, spec);
    if (!t) {
      std::fprintf(stderr, "footing-incidence-experiment: %s\n", t.error().c_str());
      return false;
    }
    if (!t->has_incidence) {
      std::fprintf(stderr, "footing-incidence-experiment: %s: no '%s' column\n", path.c_str(),
                   spec.incidence.c_str());
      return false;
    }
    std::vector<std::uint16_t> map(t->material_names.size());
    for (std::size_t i = 0; i < t->material_names.size(); ++i) {
      std::size_t k = 0;
      while (k < names.size() && names[k] != t->material_names[i]) ++k;
      if (k == names.size()) {
        if (!add_materials) {
          std::fprintf(stderr, "footing-incidence-experiment: %s: material '%s' is not in the training set\n",
                       path.c_str(), t->material_names[i].c_str());
          return false;
        }
        names.push_back(t->material_names[i]);
      }
      map[i] = static_cast<std::uint16_t>(k);
    }
    const std::uint32_t base = next_segment;
    std::uint32_t run = 0;
    for (std::size_t i = 0; i < t->rows(); ++i) {
      c.range_m.push_back(t->range_m[i]);
      c.intensity.push_back(t->intensity[i]);
      c.incidence_rad.push_back(t->incidence_rad[i]);
      c.material.push_back(map[t->material[i]]);
      if (t->has_segment) {
        c.segment.push_back(base + t->segment[i]);
        next_segment = std::max(next_segment, base + t->segment[i] + 1);
      } else {
        // A new segment at a material change or after segment_size rows.
        if (i == 0 || t->material[i] != t->material[i - 1] || run == segment_size) {
          if (i > 0) ++next_segment;
          run = 0;
        }
        c.segment.push_back(next_segment);
        ++run;
      }
    }
    if (!t->has_segment) ++next_segment;
    std::printf("  %s: %zu readings\n", path.c_str(), t->rows());
  }
  return true;
}

void print_score(const char* name, const Score& s, const std::vector<std::string>& names) {
  std::printf(
      "%-18s points %7zu probability %.4f (balanced %.4f)  segments %6zu likelihood %.4f (balanced %.4f)  "
      "coverage %.4f labelled-accuracy %.4f  backed-off %.4f\n",
      name, s.points, s.point_accuracy(), s.balanced_point_accuracy(), s.segments, s.segment_accuracy(),
      s.balanced_segment_accuracy(), s.coverage(), s.labelled_accuracy(),
      Score::ratio(s.points_fallback, s.points));
  for (std::size_t m = 0; m < names.size(); ++m) {
    std::printf("    %-10s points %8zu  probability %.4f  segments %6zu  likelihood %.4f\n", names[m].c_str(),
                s.mat_points[m], Score::ratio(s.mat_points_correct[m], s.mat_points[m]), s.mat_segments[m],
                Score::ratio(s.mat_segments_correct[m], s.mat_segments[m]));
  }
}

int experiment(const Options& o) {
  const TrainingOptions& opt = o.training;
  const ClassifierOptions& copt = o.classifier;
  const std::size_t segment_size = o.segment_size, k = o.k;
  const double noise_deg = o.noise_deg;
  const std::uint64_t seed = o.seed;

  ColumnSpec spec;
  std::vector<std::string> names;
  Columns train_c, test_c;
  std::printf("training readings:\n");
  if (!load(split(o.train), spec, true, segment_size, names, train_c)) return 1;
  spec.require_material = true;
  if (o.segment_column) spec.segment = *o.segment_column;
  std::printf("test readings:\n");
  if (!load(split(o.test), spec, false, segment_size, names, test_c)) return 1;
  if (names.size() > kMaxMaterials) {
    std::fprintf(stderr, "footing-incidence-experiment: %zu materials, at most %zu\n", names.size(),
                 kMaxMaterials);
    return 1;
  }

  IncidenceEdges edges;
  if (o.edges_deg) {
    for (const auto& e : split(*o.edges_deg)) {
      double deg = 0.0;
      const auto r = std::from_chars(e.data(), e.data() + e.size(), deg);
      if (r.ec != std::errc{} || r.ptr != e.data() + e.size()) {
        throw tool::UsageError("--incidence-edges-deg: not a number: '" + e + "'");
      }
      edges.push_back(deg * std::numbers::pi / 180.0);
    }
  } else {
    edges = quantile_edges(train_c.incidence_rad, k);
  }
  if (noise_deg > 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, noise_deg * std::numbers::pi / 180.0);
    for (float& a : test_c.incidence_rad) {
      a = static_cast<float>(std::clamp(static_cast<double>(a) + noise(rng), 0.0, std::numbers::pi / 2.0));
    }
  }

  const TrainingInput in{train_c.range_m, train_c.intensity, train_c.material, names};
  const TestSet test{test_c.range_m, test_c.intensity, test_c.incidence_rad, test_c.material, test_c.segment};
  auto range_only = KeyedModel::train(in, train_c.incidence_rad, {}, opt, copt);
  auto keyed = KeyedModel::train(in, train_c.incidence_rad, edges, opt, copt);
  if (!range_only || !keyed) {
    std::fprintf(stderr, "footing-incidence-experiment: training failed (bad incidence edges or readings)\n");
    return 1;
  }
  std::printf("incidence bins (deg):");
  for (std::size_t b = 0; b < keyed->bins(); ++b) {
    const double lo = b == 0 ? 0.0 : edges[b - 1] * 180.0 / std::numbers::pi;
    const double hi = b == edges.size() ? 90.0 : edges[b] * 180.0 / std::numbers::pi;
    std::printf(" [%.1f,%.1f) %zu readings;", lo, hi, keyed->training_counts()[b]);
  }
  std::printf("\ntest incidence noise %.1f deg; min margin %.1f nats\n", noise_deg,
              copt.min_likelihood_margin_nats);
  std::vector<std::pair<std::int8_t, float>> la, lb;
  const Score a = evaluate(*range_only, test, &la);
  const Score b = evaluate(*keyed, test, &lb);
  print_score("range-only", a, names);
  print_score("range x incidence", b, names);
  // Paired: segments only one of the two gets right (neighbouring scans see the same
  // patch, so these are not independent trials).
  std::vector<int> truth(la.size(), -1);
  for (std::size_t i = 0; i < test_c.segment.size(); ++i) {
    if (truth[test_c.segment[i]] < 0) truth[test_c.segment[i]] = test_c.material[i];
  }
  std::size_t only_keyed = 0, only_range = 0;
  for (std::size_t g = 0; g < la.size(); ++g) {
    const bool ra = la[g].first == truth[g] && truth[g] >= 0;
    const bool rb = lb[g].first == truth[g] && truth[g] >= 0;
    only_keyed += (rb && !ra) ? 1 : 0;
    only_range += (ra && !rb) ? 1 : 0;
  }
  std::printf(
      "difference (keyed - range-only): probability %+.4f (balanced %+.4f), likelihood %+.4f (balanced "
      "%+.4f); "
      "segments right only with keyed %zu, only with range-only %zu\n",
      b.point_accuracy() - a.point_accuracy(), b.balanced_point_accuracy() - a.balanced_point_accuracy(),
      b.segment_accuracy() - a.segment_accuracy(),
      b.balanced_segment_accuracy() - a.balanced_segment_accuracy(), only_keyed, only_range);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, "footing-incidence-experiment", kDescription,
      [&](CLI::App& app) { define_options(app, o); }, [&] { return experiment(o); });
}
