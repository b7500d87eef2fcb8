// footing-object-forest: an object forest file (footing_train_objects.py) scored on a
// features CSV: accuracy, per-class recall and precision, the mean classification time per
// object, optionally every row's class probabilities.
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/object_class.hpp"
#include "footing/objects/random_forest.hpp"
#include "footing/platform/csv_fields.hpp"
#include "footing/platform/read_file.hpp"
#include "footing/tool/run_tool.hpp"

using namespace footing;
using namespace footing::objects;

namespace {

constexpr const char* kName = "footing-object-forest";
constexpr const char* kDescription =
    "Loads an object forest file (docs/file-formats.md, \"Object forest file\"; written by "
    "perception/objects/tools/footing_train_objects.py) and classifies every row of a features CSV (a header "
    "line with a 'class' column of object class names and a column for each of the model's features, by "
    "name, "
    "in any order; other columns ignored; lines starting with '#' skipped). Prints the accuracy, each "
    "class's "
    "recall and precision and the mean classification time per object; --probabilities writes every row's "
    "class probabilities.";
constexpr std::uintmax_t kMaxModelBytes = 512ULL << 20;
constexpr std::uintmax_t kMaxCsvBytes = 1ULL << 30;

struct Options {
  std::string model, features, probabilities;
  int repeat = 10;
};

using platform::split_csv_fields;
using platform::trim_field;

// A float as the trainer reads it (numpy's float32 of the decimal); "nan", "inf" kept, the
// forest refuses them.
bool to_float(std::string_view s, float& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct Table {
  std::vector<ObjectClass> truth;
  std::vector<float> values;  // rows x model features, in the model's order
};

Detailed<Table> read_table(const std::string& path, const RandomForest& forest) {
  auto text = platform::read_file(path, kMaxCsvBytes);
  if (!text) return std::unexpected(text.error());
  const std::string_view all = *text;
  Table t;
  std::vector<std::string_view> fields;
  std::vector<std::size_t> column(forest.feature_count());
  std::size_t class_column = 0, columns = 0, line_no = 0, pos = 0;
  bool have_header = false;
  while (pos < all.size()) {
    const std::size_t eol = all.find('\n', pos);
    const std::string_view line =
        trim_field(all.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos));
    pos = eol == std::string_view::npos ? all.size() : eol + 1;
    ++line_no;
    const std::string at = path + ": " + std::to_string(line_no) + ": ";
    if (line.empty() || line.front() == '#') continue;
    split_csv_fields(line, fields);
    if (!have_header) {
      const auto find = [&](std::string_view name) -> std::size_t {
        for (std::size_t i = 0; i < fields.size(); ++i) {
          if (fields[i] == name) return i;
        }
        return fields.size();
      };
      class_column = find("class");
      if (class_column == fields.size()) return fail(Error::parse_error, at + "header has no 'class' column");
      for (std::size_t j = 0; j < column.size(); ++j) {
        column[j] = find(forest.feature_names()[j]);
        if (column[j] == fields.size()) {
          return fail(Error::parse_error, at + "header has no column '" + forest.feature_names()[j] +
                                              "', a feature of the model");
        }
      }
      columns = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != columns) {
      return fail(Error::parse_error,
                  at + std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns));
    }
    const auto c = object_class_from_string(fields[class_column]);
    if (!c)
      return fail(Error::parse_error,
                  at + "field 'class': '" + std::string(fields[class_column]) + "' is no object class");
    t.truth.push_back(*c);
    for (std::size_t j = 0; j < column.size(); ++j) {
      float v = 0.0F;
      if (!to_float(fields[column[j]], v)) {
        return fail(Error::parse_error, at + "field '" + forest.feature_names()[j] + "': '" +
                                            std::string(fields[column[j]]) + "' is not a number");
      }
      t.values.push_back(v);
    }
  }
  if (!have_header) return fail(Error::parse_error, path + ": no header line");
  return t;
}

std::string pct(std::size_t num, std::size_t den) {
  if (den == 0) return "     -";
  char b[32];
  std::snprintf(b, sizeof b, "%6.2f", 100.0 * static_cast<double>(num) / static_cast<double>(den));
  return b;
}

int run(const Options& o) {
  auto bytes = platform::read_file(o.model, kMaxModelBytes);
  if (!bytes) {
    std::fprintf(stderr, "%s: %s\n", kName, bytes.error().message.c_str());
    return 1;
  }
  auto forest = RandomForest::load(platform::as_bytes(*bytes));
  if (!forest) {
    std::fprintf(stderr, "%s: %s: %s\n", kName, o.model.c_str(), forest.error().message.c_str());
    return 1;
  }
  auto table = read_table(o.features, *forest);
  if (!table) {
    std::fprintf(stderr, "%s: %s\n", kName, table.error().message.c_str());
    return 1;
  }
  const std::size_t d = forest->feature_count();
  const std::size_t rows = table->truth.size();
  std::printf("model %s: %zu trees, %zu nodes, depth %u, %zu features, classes", o.model.c_str(),
              forest->tree_count(), forest->node_count(), forest->max_depth(), d);
  for (const ObjectClass c : forest->classes()) std::printf(" %s", std::string(to_string(c)).c_str());
  std::printf("\n");

  std::vector<ObjectPrediction> predicted(rows);
  std::vector<bool> refused(rows, false);
  double sink = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int pass = 0; pass < o.repeat; ++pass) {
    for (std::size_t r = 0; r < rows; ++r) {
      const auto p = forest->predict(std::span<const float>(table->values).subspan(r * d, d));
      if (p) {
        predicted[r] = *p;
        sink += p->probability[1];
      } else {
        refused[r] = true;
        predicted[r] = ObjectPrediction{};
      }
    }
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::array<std::array<std::size_t, kObjectClassCount>, kObjectClassCount> n{};  // [truth][predicted]
  std::size_t right = 0, refusals = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    n[static_cast<std::size_t>(table->truth[r])][static_cast<std::size_t>(predicted[r].label)]++;
    right += predicted[r].label == table->truth[r] ? 1U : 0U;
    refusals += refused[r] ? 1U : 0U;
  }
  std::printf("%s: %zu rows, accuracy %s %%, refused (non-finite feature) %zu\n", o.features.c_str(), rows,
              pct(right, rows).c_str(), refusals);
  std::printf("  %-8s %7s %9s %11s\n", "class", "rows", "recall %", "precision %");
  for (std::size_t c = 0; c < kObjectClassCount; ++c) {
    std::size_t truth = 0, as = 0;
    for (std::size_t j = 0; j < kObjectClassCount; ++j) {
      truth += n[c][j];
      as += n[j][c];
    }
    if (truth == 0 && as == 0) continue;
    std::printf("  %-8s %7zu %9s %11s\n", std::string(to_string(static_cast<ObjectClass>(c))).c_str(), truth,
                pct(n[c][c], truth).c_str(), pct(n[c][c], as).c_str());
  }
  const double per_object_us = rows == 0 ? 0.0 : 1e6 * elapsed_s / (static_cast<double>(rows) * o.repeat);
  std::printf("classification: %.3f us per object (mean of %d passes over %zu rows; checksum %.3g)\n",
              per_object_us, o.repeat, rows, sink);

  if (!o.probabilities.empty()) {
    std::ofstream f(o.probabilities);
    f << "row,class,predicted";
    for (const ObjectClass c : forest->classes()) f << ",p_" << to_string(c);
    f << '\n';
    char b[32];
    for (std::size_t r = 0; r < rows; ++r) {
      f << r << ',' << to_string(table->truth[r]) << ','
        << (refused[r] ? "refused" : to_string(predicted[r].label));
      for (const ObjectClass c : forest->classes()) {
        std::snprintf(b, sizeof b, ",%.9g", predicted[r].probability[static_cast<std::size_t>(c)]);
        f << b;
      }
      f << '\n';
    }
    f.close();
    if (!f) {
      std::fprintf(stderr, "%s: %s: cannot write\n", kName, o.probabilities.c_str());
      return 1;
    }
    std::printf("wrote %s\n", o.probabilities.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, kName, kDescription,
      [&](CLI::App& app) {
        app.add_option("--model", o.model, "the object forest file")->type_name("MODEL.ftrf")->required();
        app.add_option("--features", o.features, "the features CSV to classify")
            ->type_name("FILE.csv")
            ->required();
        app.add_option("--probabilities", o.probabilities,
                       "write row, class, predicted and p_<class> per row")
            ->type_name("OUT.csv");
        tool::add_defaulted_option(app, "--repeat", o.repeat, "passes over the rows for the timing", "N")
            ->check(CLI::Range(1, 100000).description(""));
      },
      [&] { return run(o); });
}
