// The one validation layer over a YAML document (parse_yaml_document, yaml_document.hpp):
// used by the configuration (platform/src/config.cpp), the camera_info reader and the
// simulator's scenes (sim/world/src/scene.cpp). A Section wraps one YAML map: each typed
// getter declares a key (so the rest are unknown), converts and range-checks its value,
// and records a ConfigError with the file, line:column and key path instead of throwing,
// so that a file's every error is reported at once. A missing optional key leaves the
// default in place; a value that fails its check leaves it too.
//
// Link footing::platform_io. Allocates; start-up only.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "footing/platform/config_error.hpp"
#include "footing/platform/yaml_document.hpp"

namespace footing::platform::schema {

enum Requirement : std::uint8_t { optional, required };

// The values a number may take: [lo, hi], or (lo, hi] when lo_open. Numbers are finite
// whatever the range (NaN and infinities are refused by every getter).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;

  // (lo, hi]: "must be > lo".
  static constexpr Range above(double lo, double hi = std::numeric_limits<double>::infinity()) noexcept {
    return {lo, hi, true};
  }
  [[nodiscard]] constexpr bool contains(double v) const noexcept {
    return (lo_open ? v > lo : v >= lo) && v <= hi;
  }
  // "[0.2, 60]", "(0, 100]", "[0, inf)".
  [[nodiscard]] std::string to_string() const;
};

inline constexpr Range kAnyNumber{};

// A number as the messages write it ("%g": 0.2, 1e+308).
std::string format_real(double v);

struct Context {
  std::string file;
  std::filesystem::path base_dir;
  ConfigErrors errors;

  void error_plain(int line, int column, std::string path, std::string message);
  // What parse_yaml_document refused: "YAML syntax error: ..." at its line:column, or a
  // file-level error (too large) without a position.
  void yaml_error(const YamlError& e);
  void error(const std::string& in_file, const YAML::Mark& mark, std::string path, std::string message);
  // The name used in messages for another file (calibration, extrinsics).
  [[nodiscard]] std::string other_file(const std::filesystem::path& p) const { return p.string(); }
  // Loads another YAML file named by `key` of `from`; errors are reported at that key.
  std::optional<YAML::Node> load_other(const std::filesystem::path& p, const class Section& from,
                                       std::string_view key);
  // The errors in reading order: this file's first by position, then the files it references.
  [[nodiscard]] ConfigErrors sorted_errors() &&;
};

class Section {
 public:
  Section(Context& ctx, YAML::Node node, std::string path, std::string file,
          YAML::Mark parent_mark = YAML::Mark());
  Section(Section&& other) noexcept;
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;
  Section& operator=(Section&&) = delete;
  ~Section();  // calls finish()

  [[nodiscard]] bool present() const noexcept { return map_; }
  [[nodiscard]] bool is_map() const noexcept { return map_; }

  Section section(std::string_view key, Requirement req = optional);
  // The list under `key` whose items are maps, each a section "key[i]"; a list of more
  // than max_items is refused (and gives no sections).
  std::vector<Section> sections(std::string_view key, std::size_t max_items, Requirement req = optional);

  template <typename T>
  void integer(std::string_view key, T& out, std::int64_t lo, std::int64_t hi, Requirement req = optional);
  // Any integer 0 .. 2^64 - 1 (seeds).
  void unsigned_integer(std::string_view key, std::uint64_t& out, Requirement req = optional);
  void real(std::string_view key, double& out, Range range, Requirement req = optional);
  void real(std::string_view key, double& out, double lo, double hi, Requirement req = optional) {
    real(key, out, Range{lo, hi}, req);
  }
  void boolean(std::string_view key, bool& out, Requirement req = optional);
  void string(std::string_view key, std::string& out, std::size_t min_len, std::size_t max_len,
              Requirement req = optional);
  // "auto" -> 0, else an integer in [lo, hi].
  void auto_or_integer(std::string_view key, int& out, std::int64_t lo, std::int64_t hi);
  // Resolved against the context's base_dir; must_exist: a readable regular file.
  void path(std::string_view key, std::filesystem::path& out, Requirement req = optional,
            bool must_exist = true);
  // A list of n finite numbers, min_n <= n <= max_n.
  void real_list(std::string_view key, std::size_t min_n, std::size_t max_n, Requirement req = optional,
                 std::vector<double>* out = nullptr);
  // Exactly out.size() numbers in `range` into `out` (left unchanged unless all are valid).
  void reals(std::string_view key, std::span<double> out, Range range = kAnyNumber,
             Requirement req = optional);
  // Exactly three finite numbers into `out` (left unchanged when absent or invalid).
  void vec3(std::string_view key, std::array<double, 3>& out) { reals(key, out); }
  // A list of rows, each a list of `columns` numbers in `range` ("polygon: [[x, y], ...]"),
  // appended row after row to `out`. Returns false (and appends nothing) on any error.
  bool real_rows(std::string_view key, std::size_t columns, Range range, std::vector<double>& out,
                 Requirement req = optional);
  template <typename E>
  void choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> names,
              Requirement req = optional);

  // A value read before, checked against a range that depends on other keys (cx within
  // the image's width): "X is out of range R" at `key`, or at the section when absent.
  void check(std::string_view key, double value, Range range);
  // The same for item `index` of the list under `key`, at that item; `what` names the
  // value in the message ("fx 1e+308 is out of range [32, 32000]").
  void check_item(std::string_view key, std::size_t index, double value, Range range,
                  std::string_view what = {});
  // An error about this section's key (at its value), or the section itself.
  void error_at(std::string_view key, std::string message);
  // An error about item `index` of the list under `key` ("polygon[2]"), at that item.
  void error_at_item(std::string_view key, std::size_t index, std::string message);
  // Keys not declared by a getter are accepted (foreign formats such as camera_info).
  void allow_others() noexcept { allow_others_ = true; }
  // Reports unknown and duplicate keys once.
  void finish();

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::string key_path(std::string_view key) const;
  [[nodiscard]] YAML::Mark mark_of(std::string_view key) const;
  // How many errors the context holds (to tell whether a group of getters succeeded).
  [[nodiscard]] std::size_t error_count() const noexcept { return ctx_->errors.size(); }

 private:
  // The value of `key`, or nullopt (missing: reported if required).
  std::optional<YAML::Node> value(std::string_view key, Requirement req);
  std::optional<std::int64_t> parse_integer(std::string_view key, const YAML::Node& v);
  // A finite number at `v` (reported at `path` if not).
  std::optional<double> parse_real(const std::string& path, const YAML::Node& v);
  void range_error(const YAML::Mark& mark, const std::string& path, double value, const Range& range);
  void choice_error(std::string_view key, const YAML::Node& v, std::string allowed);

  Context* ctx_;
  YAML::Node node_;
  std::string path_;
  std::string file_;
  YAML::Mark parent_mark_;
  std::vector<std::string> known_;
  bool map_ = false;
  bool finished_ = false;
  bool allow_others_ = false;
};

template <typename T>
void Section::integer(std::string_view key, T& out, std::int64_t lo, std::int64_t hi, Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  auto n = parse_integer(key, *v);
  if (!n) return;
  if (*n < lo || *n > hi) {
    ctx_->error(
        file_, v->Mark(), key_path(key),
        std::to_string(*n) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return;
  }
  out = static_cast<T>(*n);
}

template <typename E>
void Section::choice(std::string_view key, E& out,
                     std::initializer_list<std::pair<std::string_view, E>> names, Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  if (v->IsScalar()) {
    for (const auto& [name, e] : names) {
      if (v->Scalar() == name) {
        out = e;
        return;
      }
    }
  }
  std::string allowed;
  for (const auto& [name, e] : names) {
    if (!allowed.empty()) allowed += " | ";
    allowed += name;
  }
  choice_error(key, *v, allowed);
}

}  // namespace footing::platform::schema
