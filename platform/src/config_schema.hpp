// The small validation layer under config.cpp (private to platform/src). A Section wraps
// one YAML map: each typed getter declares a key (so the rest are unknown), converts and
// range-checks its value, and records an error with the key path and line:column instead
// of throwing. A missing optional key leaves the default in place.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "footing/platform/config.hpp"

namespace footing::platform::config_detail {

enum Requirement : std::uint8_t { optional, required };

struct Context {
  std::string file;
  std::filesystem::path base_dir;
  ConfigErrors errors;

  void error_plain(int line, int column, std::string path, std::string message);
  void error(const std::string& in_file, const YAML::Mark& mark, std::string path, std::string message);
  // The name used in messages for another file (calibration, extrinsics).
  [[nodiscard]] std::string other_file(const std::filesystem::path& p) const { return p.string(); }
  // Loads another YAML file named by `key` of `from`; errors are reported at that key.
  std::optional<YAML::Node> load_other(const std::filesystem::path& p, const class Section& from, std::string_view key);
};

class Section {
 public:
  Section(Context& ctx, YAML::Node node, std::string path, std::string file, YAML::Mark parent_mark = YAML::Mark());
  Section(Section&& other) noexcept;
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;
  Section& operator=(Section&&) = delete;
  ~Section();  // calls finish()

  [[nodiscard]] bool present() const noexcept { return map_; }
  [[nodiscard]] bool is_map() const noexcept { return map_; }

  Section section(std::string_view key, Requirement req = optional);
  template <typename T>
  void integer(std::string_view key, T& out, std::int64_t lo, std::int64_t hi, Requirement req = optional);
  void real(std::string_view key, double& out, double lo, double hi, Requirement req = optional);
  void boolean(std::string_view key, bool& out, Requirement req = optional);
  void string(std::string_view key, std::string& out, std::size_t min_len, std::size_t max_len,
              Requirement req = optional);
  // "auto" -> 0, else an integer in [lo, hi].
  void auto_or_integer(std::string_view key, int& out, std::int64_t lo, std::int64_t hi);
  // Resolved against the context's base_dir; must_exist: a readable regular file.
  void path(std::string_view key, std::filesystem::path& out, Requirement req = optional, bool must_exist = true);
  // A list of n finite numbers, min_n <= n <= max_n.
  void real_list(std::string_view key, std::size_t min_n, std::size_t max_n, Requirement req = optional,
                 std::vector<double>* out = nullptr);
  // Exactly three finite numbers into `out` (left unchanged when absent or invalid).
  void vec3(std::string_view key, std::array<double, 3>& out);
  template <typename E>
  void choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> names,
              Requirement req = optional);

  // An error about this section's key (at its value), or the section itself.
  void error_at(std::string_view key, std::string message);
  // Keys not declared by a getter are accepted (foreign formats such as camera_info).
  void allow_others() noexcept { allow_others_ = true; }
  // Reports unknown and duplicate keys once.
  void finish();

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::string key_path(std::string_view key) const;
  [[nodiscard]] YAML::Mark mark_of(std::string_view key) const;

 private:
  // The value of `key`, or nullopt (missing: reported if required).
  std::optional<YAML::Node> value(std::string_view key, Requirement req);
  std::optional<std::int64_t> parse_integer(std::string_view key, const YAML::Node& v);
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
    ctx_->error(file_, v->Mark(), key_path(key),
                std::to_string(*n) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return;
  }
  out = static_cast<T>(*n);
}

template <typename E>
void Section::choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> names,
                     Requirement req) {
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

}  // namespace footing::platform::config_detail
