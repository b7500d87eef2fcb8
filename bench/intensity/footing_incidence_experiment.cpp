// footing-incidence-experiment: trains a range-only and a (range bin, incidence bin)
// intensity model on one set of readings and scores both on another (issue #3,
// docs/intensity-model.md, "Incidence angle").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "args.hpp"
#include "incidence_harness.hpp"
#include "readings.hpp"

using namespace footing;
using namespace footing::intensity;
using namespace footing::intensity::tools;
using namespace footing::intensity::bench;

namespace {

constexpr const char* kUsage =
    R"(usage: footing-incidence-experiment --train A.csv[,B.csv...] --test C.csv[,D.csv...] [options]

Trains the paper's range-only intensity model and a model keyed on (range bin, incidence
bin) -- one range-only model per incidence bin, chosen by each point's incidence -- on the
training readings, and prints both models' accuracy on the test readings: per point
(probability) and per segment (likelihood, the library's rule). docs/intensity-model.md,
"Incidence angle", has the measurement and the commands.

Both files need range_m, intensity, material and incidence_rad columns (footing-collect
writes them; bench/intensity/scan_to_readings.py converts footing-world-scan output).

  --train LIST             comma-separated training CSVs
  --test LIST              comma-separated test CSVs (materials must occur in training)
  --segment-column NAME    rows with the same value form a segment (per test file);
                           without it, each run of N consecutive rows of one material is one
  --segment-size N         N for the above (default 20)
  --incidence-bins K       K incidence bins at the training incidence's quantiles (default 4)
  --incidence-edges-deg L  explicit interior bin edges in degrees, e.g. 60,75,82 (overrides K)
  --incidence-noise-deg S  add N(0, S) degrees to the test incidence, as an estimate from
                           the cloud's normals would be off (default 0: the true angle)
  --seed N                 seed of that noise (default 1)
  --bin-m W, --min-per-bin N, --max-borrow-bins K, --max-fit-samples S
                           training options, as footing-train (defaults 0.01, 500, 5, 2048)
  --min-margin NATS        likelihood threshold for the coverage column (default 2)
  --help                   this text
)";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "footing-incidence-experiment: %s\n%s", msg.c_str(), kUsage);
  return 2;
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

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv,
                               {"train", "test", "segment-column", "segment-size", "incidence-bins",
                                "incidence-edges-deg", "incidence-noise-deg", "seed", "bin-m", "min-per-bin",
                                "max-borrow-bins", "max-fit-samples", "min-margin"});
  if (args.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!args.error.empty()) return usage_error(args.error);
  if (!args.get("train") || !args.get("test")) return usage_error("--train and --test are required");

  TrainingOptions opt;
  ClassifierOptions copt;
  std::size_t segment_size = 20, k = 4;
  double noise_deg = 0.0;
  std::uint64_t seed = 1;
  const auto number = [&](const char* name, auto& out, auto ok) {
    const auto v = args.get(name);
    if (!v) return true;
    if (parse_number(*v, out) && ok(out)) return true;
    std::fprintf(stderr, "footing-incidence-experiment: bad value for --%s: '%s'\n", name, v->c_str());
    return false;
  };
  const auto any = [](auto) { return true; };
  if (!number("bin-m", opt.bin_m, [](double v) { return v > 0.0; }) ||
      !number("min-per-bin", opt.min_per_bin, [](std::uint32_t v) { return v >= 2; }) ||
      !number("max-borrow-bins", opt.max_borrow_bins, any) ||
      !number("max-fit-samples", opt.max_fit_samples, [](std::uint32_t v) { return v >= 16; }) ||
      !number("segment-size", segment_size, [](std::size_t v) { return v >= 1; }) ||
      !number("incidence-bins", k, [](std::size_t v) { return v >= 1 && v <= 64; }) ||
      !number("incidence-noise-deg", noise_deg, [](double v) { return v >= 0.0; }) ||
      !number("seed", seed, any) ||
      !number("min-margin", copt.min_likelihood_margin_nats, [](double v) { return v >= 0.0; })) {
    return usage_error("bad option value");
  }

  ColumnSpec spec;
  std::vector<std::string> names;
  Columns train_c, test_c;
  std::printf("training readings:\n");
  if (!load(split(*args.get("train")), spec, true, segment_size, names, train_c)) return 1;
  spec.require_material = true;
  if (const auto v = args.get("segment-column")) spec.segment = *v;
  std::printf("test readings:\n");
  if (!load(split(*args.get("test")), spec, false, segment_size, names, test_c)) return 1;
  if (names.size() > kMaxMaterials) {
    std::fprintf(stderr, "footing-incidence-experiment: %zu materials, at most %zu\n", names.size(),
                 kMaxMaterials);
    return 1;
  }

  IncidenceEdges edges;
  if (const auto v = args.get("incidence-edges-deg")) {
    for (const auto& e : split(*v)) {
      double deg = 0.0;
      if (!parse_number(e, deg)) return usage_error("--incidence-edges-deg: not a number: '" + e + "'");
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
