// The tools' CSV splitter (fed split at every position) and readings loader (errors name
// file, line and field; nothing dropped silently).
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "csv.hpp"
#include "readings.hpp"

using namespace footing::intensity::tools;

namespace {

struct Collected {
  std::vector<std::size_t> lines;
  std::vector<std::vector<std::string>> fields;
};

Collected collect(const std::vector<std::string_view>& chunks) {
  Collected c;
  CsvParser p;
  const CsvParser::RowFn fn = [&](const CsvRow& r) {
    c.lines.push_back(r.line);
    c.fields.emplace_back(r.fields.begin(), r.fields.end());
    return true;
  };
  for (const auto ch : chunks) REQUIRE(p.feed(ch, fn));
  REQUIRE(p.finish(fn));
  return c;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / ("footing_intensity_" + name)).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return path;
}

std::string load_error(const std::string& name, const std::string& text, ColumnSpec spec = {}) {
  const auto r = load_readings(write_temp(name, text), spec);
  REQUIRE_FALSE(r.has_value());
  return r.error();
}

}  // namespace

TEST_CASE("CSV rows are the same however the input is split", "[intensity][tools]") {
  const std::string text = "range_m, intensity ,material\r\n1.0,2000,grass\n\n1.25,1500.5,sand\n 2 ,3, metal";
  const Collected whole = collect({text});
  REQUIRE(whole.lines == std::vector<std::size_t>{1, 2, 3, 4, 5});
  CHECK(whole.fields[0] == std::vector<std::string>{"range_m", "intensity", "material"});
  CHECK(whole.fields[2].empty());  // blank line reported with no fields
  CHECK(whole.fields[4] == std::vector<std::string>{"2", "3", "metal"});
  const std::string_view v(text);
  for (std::size_t i = 0; i <= text.size(); ++i) {
    for (std::size_t j = i; j <= text.size(); j += 7) {
      const Collected split = collect({v.substr(0, i), v.substr(i, j - i), v.substr(j)});
      INFO("split at " << i << " and " << j);
      CHECK(split.lines == whole.lines);
      CHECK(split.fields == whole.fields);
    }
  }
  const Collected bytewise = [&] {
    std::vector<std::string_view> one;
    for (std::size_t i = 0; i < text.size(); ++i) one.push_back(v.substr(i, 1));
    return collect(one);
  }();
  CHECK(bytewise.fields == whole.fields);
}

TEST_CASE("readings load with named columns in any order and count blank lines", "[intensity][tools]") {
  const auto path = write_temp("ok.csv", "segment,material,intensity,range_m,incidence_rad\n"
                                         "a,grass,2000,1.5,0.1\n\nb,metal,3000.5,0.75,0.2\na,grass,1999,1.51,0.3\n");
  ColumnSpec spec;
  spec.segment = "segment";
  const auto t = load_readings(path, spec);
  REQUIRE(t.has_value());
  CHECK(t->rows() == 3);
  CHECK(t->blank_lines == 1);
  CHECK(t->material_names == std::vector<std::string>{"grass", "metal"});
  CHECK(t->material == std::vector<std::uint16_t>{0, 1, 0});
  CHECK(t->segment == std::vector<std::uint32_t>{0, 1, 0});
  CHECK(t->range_m[1] == 0.75F);
  CHECK(t->intensity[1] == 3000.5F);
  CHECK(t->has_incidence);
  CHECK(t->incidence_rad[2] == Approx(0.3F));
  CHECK(t->line_of_row == std::vector<std::size_t>{2, 4, 5});
}

TEST_CASE("bad readings are refused naming file, line and field", "[intensity][tools]") {
  CHECK_THAT(load_error("short.csv", "range_m,intensity,material\n1,2,grass\n1,2\n"),
             Catch::Contains("short.csv:3: expected 3 fields, got 2"));
  CHECK_THAT(load_error("nan.csv", "range_m,intensity,material\n1,2,grass\nnan,2,grass\n"),
             Catch::Contains("nan.csv:3: field 'range_m' must be a finite range >= 0, got 'nan'"));
  CHECK_THAT(load_error("neg.csv", "range_m,intensity,material\n-0.5,2,grass\n"),
             Catch::Contains("neg.csv:2: field 'range_m' must be a finite range >= 0"));
  CHECK_THAT(load_error("text.csv", "range_m,intensity,material\n1.0,bright,grass\n"),
             Catch::Contains("text.csv:2: field 'intensity' is not a number: 'bright'"));
  CHECK_THAT(load_error("col.csv", "range,intensity,material\n1,2,grass\n"),
             Catch::Contains("col.csv:1: missing column 'range_m'"));
  CHECK_THAT(load_error("empty.csv", ""), Catch::Contains("empty.csv: empty input"));
  CHECK_THAT(load_error("header.csv", "range_m,intensity,material\n\n"), Catch::Contains("no readings"));
  CHECK_THAT(load_error("mat.csv", "range_m,intensity,material\n1,2,\n"), Catch::Contains("mat.csv:2: empty field 'material'"));
  CHECK_THAT(load_error("missing.csv", "range_m,intensity\n1,2\n"), Catch::Contains("missing column 'material'"));
  ColumnSpec optional_material;
  optional_material.require_material = false;
  CHECK(load_readings(write_temp("nomat.csv", "range_m,intensity\n1,2\n"), optional_material).has_value());
  CHECK_THAT(load_readings("/nonexistent/footing.csv", {}).error(), Catch::Contains("cannot open"));
}
