// Tiny command-line helper shared by the world tools: --key value pairs and flags.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace footing::sim::world::tools {

class Args {
 public:
  // `valued` lists the options that take a value, `flags` those that do not.
  Args(int argc, char** argv, const std::vector<std::string_view>& valued, const std::vector<std::string_view>& flags) {
    for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      if (a == "--help" || a == "-h") {
        help_ = true;
        continue;
      }
      bool known = false;
      for (auto f : flags) {
        if (a == f) {
          values_[std::string(a)] = "";
          known = true;
        }
      }
      for (auto v : valued) {
        if (a == v) {
          known = true;
          if (i + 1 >= argc) {
            error_ = std::string(a) + " needs a value";
          } else {
            values_[std::string(a)] = argv[++i];
          }
        }
      }
      if (!known && error_.empty()) error_ = "unknown argument '" + std::string(a) + "'";
    }
  }
  [[nodiscard]] bool help() const { return help_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] bool has(std::string_view k) const { return values_.contains(std::string(k)); }
  [[nodiscard]] std::string get(std::string_view k, std::string def = "") const {
    const auto it = values_.find(std::string(k));
    return it == values_.end() ? def : it->second;
  }
  // Parses a number option; sets error() and returns def when it is malformed.
  template <typename T>
  T number(std::string_view k, T def) {
    const auto it = values_.find(std::string(k));
    if (it == values_.end()) return def;
    T v{};
    const auto& s = it->second;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) {
      if (error_.empty()) error_ = std::string(k) + ": not a number: '" + s + "'";
      return def;
    }
    return v;
  }

 private:
  std::map<std::string, std::string> values_;
  std::string error_;
  bool help_ = false;
};

}  // namespace footing::sim::world::tools
