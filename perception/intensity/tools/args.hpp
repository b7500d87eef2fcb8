// Minimal "--name value" argument parsing shared by the intensity tools.
#pragma once

#include <charconv>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace footing::intensity::tools {

struct Args {
  std::map<std::string, std::string, std::less<>> values;
  bool help = false;
  std::string error;  // non-empty: a usage error to print

  [[nodiscard]] std::optional<std::string> get(std::string_view name) const {
    const auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  }
};

// Every option takes a value; `allowed` lists the names (without "--").
inline Args parse_args(int argc, char** argv, std::initializer_list<std::string_view> allowed) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      a.help = true;
      continue;
    }
    if (!arg.starts_with("--")) {
      a.error = "unexpected argument '" + std::string(arg) + "'";
      return a;
    }
    const std::string_view name = arg.substr(2);
    bool known = false;
    for (const auto n : allowed) known = known || n == name;
    if (!known) {
      a.error = "unknown option '" + std::string(arg) + "'";
      return a;
    }
    if (i + 1 >= argc) {
      a.error = "option '" + std::string(arg) + "' needs a value";
      return a;
    }
    a.values[std::string(name)] = argv[++i];
  }
  return a;
}

template <typename T>
bool parse_number(const std::string& s, T& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

}  // namespace footing::intensity::tools
