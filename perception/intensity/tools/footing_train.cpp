// footing-train: readings CSV -> intensity model file (+ summary CSV, + Fig. 2 plot).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "column_options.hpp"
#include "files.hpp"
#include "footing/intensity/model_check.hpp"
#include "footing/intensity/model_codec.hpp"
#include "footing/intensity/train.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/tool/run_tool.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "readings.hpp"
#include "summary.hpp"

using namespace footing;
using namespace footing::intensity;
using namespace footing::intensity::tools;

namespace {

constexpr const char* kDescription =
    "Fits the distance-binned intensity model (docs/intensity-model.md) to labelled readings.";

struct Options {
  std::string readings_path;
  std::string out_path;
  std::optional<std::string> summary;
  std::optional<std::string> plot;
  TrainingOptions training;
  ColumnSpec spec;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--readings", o.readings_path,
                 "header row with at least range_m, intensity, material columns (optional incidence_rad: "
                 "validated, then ignored -- keying on it did not help, docs/intensity-model.md \"Incidence "
                 "angle\"; any other columns are ignored)")
      ->type_name("FILE.csv")
      ->required();
  app.add_option("--out", o.out_path, "model file to write (format: docs/file-formats.md)")
      ->type_name("MODEL")
      ->required();
  tool::add_defaulted_option(app, "--bin-m", o.training.bin_m, "range bin width in metres", "W")
      ->check(CLI::PositiveNumber);
  tool::add_defaulted_option(app, "--min-per-bin", o.training.min_per_bin, "readings a bin needs to be fitted", "N")
      ->check(CLI::Range(std::uint32_t{2}, std::numeric_limits<std::uint32_t>::max()));
  tool::add_defaulted_option(app, "--max-borrow-bins", o.training.max_borrow_bins,
                             "a sparse bin may pool up to K neighbours each side", "K");
  tool::add_defaulted_option(app, "--max-fit-samples", o.training.max_fit_samples,
                             "subsample for the iterative fits and KS", "S")
      ->check(CLI::Range(std::uint32_t{16}, std::numeric_limits<std::uint32_t>::max()));
  app.add_option("--summary", o.summary, "one row per material and fitted bin")->type_name("FILE.csv");
  app.add_option("--plot", o.plot, "mean intensity against range with a 1-sd band per material")
      ->type_name("FILE.png");
  add_column_options(app, o.spec);
}

int train_model(const Options& o) {
  TrainingOptions opt = o.training;
  const ColumnSpec& spec = o.spec;

  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  auto table = load_readings(o.readings_path, spec);
  if (!table) {
    std::fprintf(stderr, "footing-train: %s\n", table.error().c_str());
    return 1;
  }
  if (table->material_names.size() > kMaxMaterials) {
    std::fprintf(stderr, "footing-train: %s: %zu materials, a model holds at most %zu\n",
                 o.readings_path.c_str(), table->material_names.size(), kMaxMaterials);
    return 1;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  std::printf("read %zu readings of %zu materials from %s (%zu blank lines skipped)\n", table->rows(),
              table->material_names.size(), o.readings_path.c_str(), table->blank_lines);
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
                 o.readings_path.c_str(), c.error().message.c_str());
    return 1;
  }
  const auto t2 = std::chrono::steady_clock::now();
  const std::clock_t c2 = std::clock();

  const auto bytes = encode_model(*model);
  if (auto w = write_bytes(o.out_path, bytes); !w) {
    std::fprintf(stderr, "footing-train: %s\n", w.error().c_str());
    return 1;
  }
  if (const auto& s = o.summary; s && !write_model_summary(*s, *model)) {
    std::fprintf(stderr, "footing-train: %s: cannot write summary\n", s->c_str());
    return 1;
  }
  if (const auto& p = o.plot) {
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
  std::printf("wrote %s (%zu bytes); read %.2f s (cpu %.2f s), fit %.2f s (cpu %.2f s)\n", o.out_path.c_str(),
              bytes.size(), sec(t0, t1), cpu(c0, c1), sec(t1, t2), cpu(c1, c2));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-train", kDescription, [&](CLI::App& app) { define_options(app, o); },
      [&] { return train_model(o); });
}
