// footing-train: readings CSV -> intensity model file (+ summary CSV, + Fig. 2 plot).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>

#include "args.hpp"
#include "files.hpp"
#include "footing/intensity/model_check.hpp"
#include "footing/intensity/model_codec.hpp"
#include "footing/intensity/train.hpp"
#include "footing/platform/image_io.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "readings.hpp"

using namespace footing;
using namespace footing::intensity;
using namespace footing::intensity::tools;

namespace {

constexpr const char* kUsage = R"(usage: footing-train --readings FILE.csv --out MODEL [options]

Fits the distance-binned intensity model (docs/intensity-model.md) to labelled readings.

  --readings FILE.csv   header row with at least range_m, intensity, material columns
                        (optional incidence_rad: validated, then ignored -- keying on it
                        did not help, docs/intensity-model.md "Incidence angle"; any
                        other columns are ignored)
  --out MODEL           model file to write (format: docs/file-formats.md)
  --bin-m W             range bin width in metres (default 0.01)
  --min-per-bin N       readings a bin needs to be fitted (default 500)
  --max-borrow-bins K   a sparse bin may pool up to K neighbours each side (default 5)
  --max-fit-samples S   subsample for the iterative fits and KS (default 2048)
  --summary FILE.csv    one row per material and fitted bin
  --plot FILE.png       mean intensity against range with a 1-sd band per material
  --range-column NAME, --intensity-column NAME, --material-column NAME
                        other column names (defaults range_m, intensity, material)
  --help                this text
)";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "footing-train: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

bool write_summary(const std::string& path, const IntensityModel& model) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "material,bin_lo_m,bin_hi_m,n,mean,family,p1,p2,ks\n");
  for (const MaterialModel& m : model.materials) {
    for (std::uint32_t b = 0; b < model.bin_count; ++b) {
      const BinModel& bin = m.bins[b];
      if (!bin.valid) continue;
      std::fprintf(f, "%s,%.4f,%.4f,%u,%.6g,%s,%.9g,%.9g,%.6f\n", m.name.c_str(), model.bin_lo_m(b),
                   model.bin_lo_m(b + 1), bin.n_fit, bin.mean, std::string(to_string(bin.dist.family)).c_str(),
                   bin.dist.p1, bin.dist.p2, bin.ks);
    }
  }
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv,
                               {"readings", "out", "bin-m", "min-per-bin", "max-borrow-bins", "max-fit-samples",
                                "summary", "plot", "range-column", "intensity-column", "material-column"});
  if (args.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!args.error.empty()) return usage_error(args.error);
  const auto readings_path = args.get("readings");
  const auto out_path = args.get("out");
  if (!readings_path || !out_path) return usage_error("--readings and --out are required");

  TrainingOptions opt;
  if (const auto v = args.get("bin-m"); v && (!parse_number(*v, opt.bin_m) || !(opt.bin_m > 0.0))) {
    return usage_error("--bin-m must be a positive number of metres, got '" + *v + "'");
  }
  if (const auto v = args.get("min-per-bin"); v && (!parse_number(*v, opt.min_per_bin) || opt.min_per_bin < 2)) {
    return usage_error("--min-per-bin must be an integer >= 2, got '" + *v + "'");
  }
  if (const auto v = args.get("max-borrow-bins"); v && !parse_number(*v, opt.max_borrow_bins)) {
    return usage_error("--max-borrow-bins must be an integer >= 0, got '" + *v + "'");
  }
  if (const auto v = args.get("max-fit-samples"); v && (!parse_number(*v, opt.max_fit_samples) || opt.max_fit_samples < 16)) {
    return usage_error("--max-fit-samples must be an integer >= 16, got '" + *v + "'");
  }
  ColumnSpec spec;
  if (const auto v = args.get("range-column")) spec.range = *v;
  if (const auto v = args.get("intensity-column")) spec.intensity = *v;
  if (const auto v = args.get("material-column")) spec.material = *v;

  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  auto table = load_readings(*readings_path, spec);
  if (!table) {
    std::fprintf(stderr, "footing-train: %s\n", table.error().c_str());
    return 1;
  }
  if (table->material_names.size() > kMaxMaterials) {
    std::fprintf(stderr, "footing-train: %s: %zu materials, a model holds at most %zu\n", readings_path->c_str(),
                 table->material_names.size(), kMaxMaterials);
    return 1;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  std::printf("read %zu readings of %zu materials from %s (%zu blank lines skipped)\n", table->rows(),
              table->material_names.size(), readings_path->c_str(), table->blank_lines);
  if (table->has_incidence) {
    std::printf("incidence_rad present and ignored: keying the model on (range, incidence) was measured not to "
                "help on the robot's geometry (docs/intensity-model.md, \"Incidence angle\"; "
                "bench/intensity/run_incidence_experiment.sh)\n");
  }

  ProgressBar bar("fitting");
  opt.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
  const auto model =
      train(TrainingInput{table->range_m, table->intensity, table->material, table->material_names}, opt);
  bar.finish();
  if (!model) {
    std::fprintf(stderr, "footing-train: training failed: %s\n", std::string(to_string(model.error())).c_str());
    return 1;
  }
  // Nothing is written that the loader would refuse (model_check.hpp): e.g. training from
  // one row gives a model without a fitted bin.
  if (auto c = check_model(*model); !c) {
    std::fprintf(stderr, "footing-train: %s: no usable model from these readings: %s\n",
                 readings_path->c_str(), c.error().message.c_str());
    return 1;
  }
  const auto t2 = std::chrono::steady_clock::now();
  const std::clock_t c2 = std::clock();

  const auto bytes = encode_model(*model);
  if (auto w = write_bytes(*out_path, bytes); !w) {
    std::fprintf(stderr, "footing-train: %s\n", w.error().c_str());
    return 1;
  }
  if (const auto s = args.get("summary"); s && !write_summary(*s, *model)) {
    std::fprintf(stderr, "footing-train: %s: cannot write summary\n", s->c_str());
    return 1;
  }
  if (const auto p = args.get("plot")) {
    if (auto w = platform::write_png(*p, plot_curves(*model)); !w) {
      std::fprintf(stderr, "footing-train: %s\n", w.error().message.c_str());
      return 1;
    }
  }

  std::printf("grid: %u bins of %.4f m from %.4f m; min %u readings a bin, borrowing up to %u bins each side\n",
              model->bin_count, model->bin_m, model->range_lo_m, model->min_per_bin, model->max_borrow_bins);
  for (const MaterialModel& m : model->materials) {
    std::size_t valid = 0, borrowed = 0, sparse = 0, sparse_readings = 0;
    std::map<std::string, std::size_t> families;
    for (const BinModel& b : m.bins) {
      if (b.valid) {
        ++valid;
        borrowed += b.borrow_bins > 0 ? 1 : 0;
        ++families[std::string(to_string(b.dist.family))];
      } else if (b.n_own > 0) {
        ++sparse;
        sparse_readings += b.n_own;
      }
    }
    std::string fam;
    for (const auto& [name, count] : families) fam += " " + name + "=" + std::to_string(count);
    std::printf("  %-12s (%s) fitted bins %zu (of which borrowed %zu), too sparse %zu (%zu readings unused); families:%s\n",
                m.name.c_str(), std::string(to_string(m.terrain)).c_str(), valid, borrowed, sparse, sparse_readings,
                fam.c_str());
  }
  const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  const auto cpu = [](std::clock_t a, std::clock_t b) { return static_cast<double>(b - a) / CLOCKS_PER_SEC; };
  std::printf("wrote %s (%zu bytes); read %.2f s (cpu %.2f s), fit %.2f s (cpu %.2f s)\n", out_path->c_str(),
              bytes.size(), sec(t0, t1), cpu(c0, c1), sec(t1, t2), cpu(c1, c2));
  return 0;
}
