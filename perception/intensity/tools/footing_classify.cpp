// footing-classify: model + readings CSV -> a label per row or per segment, accuracy and
// confusion matrix when the CSV carries the true material.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "column_options.hpp"
#include "csv.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/intensity/model_codec.hpp"
#include "footing/platform/read_file.hpp"
#include "footing/tool/run_tool.hpp"
#include "readings.hpp"

using namespace footing;
using namespace footing::intensity;
using namespace footing::intensity::tools;

namespace {

constexpr const char* kDescription =
    "Labels readings with a trained intensity model (docs/intensity-model.md).";

struct Options {
  std::string model_path;
  std::string readings_path;
  std::string method_name;
  std::optional<std::string> segment_column;
  std::optional<std::string> out;
  ClassifierOptions classifier;
  ColumnSpec spec;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--model", o.model_path, "model file written by footing-train")
      ->type_name("MODEL")
      ->required();
  app.add_option(
         "--readings", o.readings_path,
         "header row with at least range_m and intensity; with a material column, prints accuracy and a "
         "confusion matrix")
      ->type_name("FILE.csv")
      ->required();
  app.add_option("--method", o.method_name,
                 "simple | probability (per point), majority | probability-vote | likelihood (per segment)")
      ->type_name("METHOD")
      ->required();
  app.add_option("--segment-column", o.segment_column,
                 "rows with the same value form a segment; every row gets its segment's label (needed by the "
                 "segment methods)")
      ->type_name("NAME");
  tool::add_defaulted_option(app, "--min-margin", o.classifier.min_likelihood_margin_nats,
                             "likelihood: unknown below this margin; with a material column the tool prints "
                             "coverage and accuracy for a range of thresholds, to calibrate it",
                             "NATS")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--out", o.out, "the input rows with an added 'predicted' column")->type_name("PRED.csv");
  add_column_options(app, o.spec);
}

int fail_msg(const std::string& msg) {
  std::fprintf(stderr, "footing-classify: %s\n", msg.c_str());
  return 1;
}

// Second pass over the input: every line with ",<predicted>" appended.
bool write_predictions(const std::string& in, const std::string& out, const std::vector<std::string>& names,
                       const std::vector<std::int8_t>& labels, std::string& error) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> src(std::fopen(in.c_str(), "rb"), &std::fclose);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> dst(std::fopen(out.c_str(), "wb"), &std::fclose);
  if (!src || !dst) {
    error = (src ? out + ": cannot open for writing" : in + ": cannot reopen");
    return false;
  }
  std::size_t row = 0;
  bool header = true;
  CsvParser parser;
  const CsvParser::RowFn fn = [&](const CsvRow& r) {
    if (r.fields.empty()) return true;  // blank lines were skipped when reading, too
    std::fwrite(r.raw.data(), 1, r.raw.size(), dst.get());
    if (header) {
      std::fputs(",predicted\n", dst.get());
      header = false;
      return true;
    }
    const std::int8_t l = row < labels.size() ? labels[row] : kUnknownMaterial;
    ++row;
    std::fputc(',', dst.get());
    std::fputs(l >= 0 ? names[static_cast<std::size_t>(l)].c_str() : "unknown", dst.get());
    std::fputc('\n', dst.get());
    return true;
  };
  std::vector<char> buf(1 << 20);
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), src.get())) parser.feed({buf.data(), n}, fn);
  parser.finish(fn);
  if (std::fclose(dst.release()) != 0) {
    error = out + ": write error";
    return false;
  }
  return true;
}

int classify(const Options& o) {
  const auto method = method_from_string(o.method_name);
  if (!method) throw footing::tool::UsageError("unknown method '" + o.method_name + "'");
  const bool segment_method = *method == Method::majority || *method == Method::probability_vote || *method == Method::likelihood;
  const auto& segment_column = o.segment_column;
  if (segment_method && !segment_column) {
    throw footing::tool::UsageError("method '" + o.method_name + "' needs --segment-column");
  }
  const ClassifierOptions& copt = o.classifier;

  const auto bytes = platform::read_file(o.model_path);
  if (!bytes) return fail_msg(bytes.error().message);
  const auto model = decode_model(platform::as_bytes(*bytes));
  if (!model)
    return fail_msg(o.model_path + ": " + std::string(to_string(model.error().code)) + ": " +
                    model.error().message);

  ColumnSpec spec = o.spec;
  spec.require_material = false;
  if (segment_column) spec.segment = *segment_column;
  const auto table = load_readings(o.readings_path, spec);
  if (!table) return fail_msg(table.error());

  // True materials must be ones the model knows, or accuracy would be meaningless.
  std::vector<int> truth_index(table->material_names.size(), -1);
  for (std::size_t i = 0; i < table->material_names.size(); ++i) {
    const auto m = model->find_material(table->material_names[i]);
    if (!m) {
      std::size_t row = 0;
      while (table->material[row] != i) ++row;
      return fail_msg(o.readings_path + ":" + std::to_string(table->line_of_row[row]) + ": material '" +
                      table->material_names[i] + "' is not in the model " + o.model_path);
    }
    truth_index[i] = static_cast<int>(*m);
  }

  const Classifier classifier(*model, copt);
  const std::size_t n = table->rows();
  std::vector<std::int8_t> label(n, kUnknownMaterial);
  std::size_t skipped_points = 0, segments = 0;
  // Likelihood calibration: each segment's margin and whether its top material is right.
  std::vector<std::pair<float, bool>> margins;
  const auto t0 = std::chrono::steady_clock::now();
  if (segment_column) {
    // Gather each segment's readings contiguously (counting sort by segment id).
    const std::size_t s_count = table->segment_names.size();
    std::vector<std::size_t> start(s_count + 1, 0);
    for (const std::uint32_t s : table->segment) ++start[s + 1];
    for (std::size_t s = 0; s < s_count; ++s) start[s + 1] += start[s];
    std::vector<std::size_t> order(n);
    std::vector<float> r(n), x(n);
    {
      std::vector<std::size_t> cursor(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = cursor[table->segment[i]]++;
        order[k] = i;
        r[k] = table->range_m[i];
        x[k] = table->intensity[i];
      }
    }
    for (std::size_t s = 0; s < s_count; ++s) {
      const std::size_t len = start[s + 1] - start[s];
      const SegmentLabel sl = classifier.classify_segment(std::span(r).subspan(start[s], len),
                                                          std::span(x).subspan(start[s], len), *method);
      skipped_points += sl.points_skipped;
      if (*method == Method::likelihood && table->has_material && sl.best >= 0 && len > 0) {
        const auto truth = truth_index[table->material[order[start[s]]]];
        margins.emplace_back(sl.margin, sl.best == truth);
      }
      for (std::size_t k = start[s]; k < start[s + 1]; ++k) label[order[k]] = sl.material;
    }
    segments = s_count;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      label[i] = classifier.classify_point(table->range_m[i], table->intensity[i], *method).material;
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  std::size_t unknown = 0;
  for (const std::int8_t l : label) unknown += l < 0 ? 1 : 0;
  std::printf("%zu rows%s, method %s: %zu labelled, %zu unknown", n,
              segment_column ? (" in " + std::to_string(segments) + " segments").c_str() : "",
              o.method_name.c_str(), n - unknown, unknown);
  if (segment_column) std::printf(" (%zu points outside every material's trained range or non-finite)", skipped_points);
  std::printf("; classified in %.2f ms\n", ms);

  if (table->has_material) {
    const std::size_t mats = model->materials.size();
    std::vector<std::vector<std::size_t>> confusion(mats, std::vector<std::size_t>(mats + 1, 0));
    std::size_t correct = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto t = static_cast<std::size_t>(truth_index[table->material[i]]);
      const std::size_t p = label[i] < 0 ? mats : static_cast<std::size_t>(label[i]);
      ++confusion[t][p];
      correct += (p == t) ? 1 : 0;
    }
    std::printf("accuracy %.4f over all rows (unknown counts as wrong), %.4f over labelled rows\n",
                static_cast<double>(correct) / static_cast<double>(n),
                n > unknown ? static_cast<double>(correct) / static_cast<double>(n - unknown) : 0.0);
    std::printf("confusion (rows: true, columns: predicted)\n%-12s", "");
    for (const auto& m : model->materials) std::printf(" %10.10s", m.name.c_str());
    std::printf(" %10s\n", "unknown");
    for (std::size_t t = 0; t < mats; ++t) {
      std::printf("%-12.12s", model->materials[t].name.c_str());
      for (std::size_t p = 0; p <= mats; ++p) std::printf(" %10zu", confusion[t][p]);
      std::printf("\n");
    }
  }

  if (!margins.empty()) {
    // Segments are taken as labelled by the material of their first row.
    std::printf("likelihood margin threshold (nats): segments labelled / correct among labelled\n");
    for (const double t : {0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0}) {
      std::size_t kept = 0, right = 0;
      for (const auto& [m, good] : margins) {
        if (static_cast<double>(m) < t) continue;
        ++kept;
        right += good ? 1 : 0;
      }
      std::printf("  %5.1f  %.4f  %.4f\n", t, static_cast<double>(kept) / static_cast<double>(margins.size()),
                  kept ? static_cast<double>(right) / static_cast<double>(kept) : 0.0);
    }
  }

  if (const auto& out = o.out) {
    std::vector<std::string> names;
    for (const auto& m : model->materials) names.push_back(m.name);
    std::string error;
    if (!write_predictions(o.readings_path, *out, names, label, error)) return fail_msg(error);
    std::printf("wrote %s\n", out->c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-classify", kDescription, [&](CLI::App& app) { define_options(app, o); },
      [&] { return classify(o); });
}
