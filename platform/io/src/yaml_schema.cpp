#include "footing/platform/yaml_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>
#include <tuple>

#include "footing/platform/yaml_document.hpp"

namespace footing::platform::schema {

namespace fs = std::filesystem;

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

// yaml-cpp gives quoted scalars the non-specific tag "!", plain ones "?".
bool quoted(const YAML::Node& v) {
  return v.Tag() == "!";
}

std::string describe(const YAML::Node& v) {
  switch (v.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "no value";
    case YAML::NodeType::Scalar: return (quoted(v) ? "the string \"" : "\"") + v.Scalar() + "\"";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string number(double v) {
  return format_real(v);
}

// Decimal or 0x hexadecimal digits, all of them, without a sign.
std::optional<std::uint64_t> parse_magnitude(std::string_view digits) {
  int base = 10;
  if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    base = 16;
    digits.remove_prefix(2);
  }
  std::uint64_t n = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n, base);
  if (digits.empty() || ec != std::errc{} || ptr != digits.data() + digits.size()) return std::nullopt;
  return n;
}

}  // namespace

std::string format_real(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Range::to_string() const {
  return (lo_open || std::isinf(lo) ? "(" : "[") + number(lo) + ", " + number(hi) +
         (std::isinf(hi) ? ")" : "]");
}

void Context::error_plain(int line, int column, std::string path, std::string message) {
  errors.push_back({file, line, column, std::move(path), std::move(message)});
}

void Context::yaml_error(const YamlError& e) {
  error_plain(e.line, e.column, "", e.line > 0 ? "YAML syntax error: " + e.message : e.message);
}

void Context::error(const std::string& in_file, const YAML::Mark& mark, std::string path,
                    std::string message) {
  const bool has_mark = !mark.is_null() && mark.line >= 0;
  errors.push_back({in_file, has_mark ? mark.line + 1 : 0, has_mark ? mark.column + 1 : 0, std::move(path),
                    std::move(message)});
}

ConfigErrors Context::sorted_errors() && {
  std::stable_sort(errors.begin(), errors.end(), [&](const ConfigError& a, const ConfigError& b) {
    return std::tuple(a.file != file, a.file, a.line, a.column) <
           std::tuple(b.file != file, b.file, b.line, b.column);
  });
  return std::move(errors);
}

std::optional<YAML::Node> Context::load_other(const fs::path& p, const Section& from, std::string_view key) {
  auto doc = load_yaml_file(p, kMaxConfigYamlBytes);
  if (!doc) {
    const YamlError& e = doc.error();
    if (e.line == 0) {
      error(from.file(), from.mark_of(key), from.key_path(key), p.string() + ": " + e.message);
    } else {
      errors.push_back({p.string(), e.line, e.column, "",
                        "YAML syntax error: " + e.message + " (referenced by " + from.key_path(key) + ")"});
    }
    return std::nullopt;
  }
  if (!doc->IsMap()) {
    error(p.string(), doc->Mark(), "",
          "expected a YAML map at the top (referenced by " + from.key_path(key) + ")");
    return std::nullopt;
  }
  return *doc;
}

Section::Section(Context& ctx, YAML::Node node, std::string path, std::string file, YAML::Mark parent_mark)
    : ctx_(&ctx),
      node_(std::move(node)),
      path_(std::move(path)),
      file_(std::move(file)),
      parent_mark_(parent_mark) {
  if (!node_.IsDefined()) return;
  if (!node_.IsMap()) {
    ctx_->error(file_, node_.Mark(), path_, "expected a map, got " + describe(node_));
    return;
  }
  map_ = true;
}

Section::Section(Section&& other) noexcept
    : ctx_(other.ctx_),
      node_(std::move(other.node_)),
      path_(std::move(other.path_)),
      file_(std::move(other.file_)),
      parent_mark_(other.parent_mark_),
      known_(std::move(other.known_)),
      map_(other.map_),
      finished_(other.finished_),
      allow_others_(other.allow_others_) {
  other.finished_ = true;
}

Section::~Section() {
  finish();
}

std::string Section::key_path(std::string_view key) const {
  if (key.empty()) return path_;
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

YAML::Mark Section::mark_of(std::string_view key) const {
  if (map_ && !key.empty()) {
    YAML::Node v = node_[std::string(key)];
    if (v.IsDefined()) return v.Mark();
  }
  return map_ ? node_.Mark() : parent_mark_;
}

std::optional<YAML::Node> Section::value(std::string_view key, Requirement req) {
  known_.emplace_back(key);
  if (!map_) {
    // An absent optional section: its required keys are reported with the section.
    return std::nullopt;
  }
  YAML::Node v = node_[std::string(key)];
  if (!v.IsDefined()) {
    if (req == required) ctx_->error(file_, node_.Mark(), key_path(key), "required key is missing");
    return std::nullopt;
  }
  if (v.IsNull()) {
    ctx_->error(file_, v.Mark(), key_path(key), "has no value");
    return std::nullopt;
  }
  return v;
}

Section Section::section(std::string_view key, Requirement req) {
  known_.emplace_back(key);
  if (!map_) return Section(*ctx_, YAML::Node(YAML::NodeType::Undefined), key_path(key), file_, parent_mark_);
  YAML::Node v = node_[std::string(key)];
  if (!v.IsDefined() && req == required) {
    ctx_->error(file_, node_.Mark(), key_path(key), "required section is missing");
  }
  return Section(*ctx_, v, key_path(key), file_, node_.Mark());
}

std::vector<Section> Section::sections(std::string_view key, std::size_t max_items, Requirement req) {
  std::vector<Section> out;
  auto v = value(key, req);
  if (!v) return out;
  if (!v->IsSequence()) {
    ctx_->error(file_, v->Mark(), key_path(key), "expected a list, got " + describe(*v));
    return out;
  }
  if (v->size() > max_items) {
    ctx_->error(
        file_, v->Mark(), key_path(key),
        "a list of at most " + std::to_string(max_items) + " items, got " + std::to_string(v->size()));
    return out;
  }
  out.reserve(v->size());
  std::size_t i = 0;
  for (const auto& item : *v) {
    out.emplace_back(*ctx_, item, key_path(key) + "[" + std::to_string(i++) + "]", file_, v->Mark());
  }
  return out;
}

std::optional<std::int64_t> Section::parse_integer(std::string_view key, const YAML::Node& v) {
  if (!v.IsScalar() || quoted(v)) {
    ctx_->error(file_, v.Mark(), key_path(key), "expected an integer, got " + describe(v));
    return std::nullopt;
  }
  const std::string& s = v.Scalar();
  std::string_view digits = s;
  bool negative = false;
  if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) {
    negative = digits.front() == '-';
    digits.remove_prefix(1);
  }
  const auto magnitude = parse_magnitude(digits);
  if (!magnitude || *magnitude > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    ctx_->error(file_, v.Mark(), key_path(key), "expected an integer, got " + describe(v));
    return std::nullopt;
  }
  const auto signed_value = static_cast<std::int64_t>(*magnitude);
  return negative ? -signed_value : signed_value;
}

std::optional<double> Section::parse_real(const std::string& path, const YAML::Node& v) {
  const std::string s = v.IsScalar() && !quoted(v) ? v.Scalar() : std::string();
  // YAML's core schema allows a sign; from_chars takes only '-'.
  const std::size_t skip = s.size() > 1 && s[0] == '+' && s[1] != '-' ? 1 : 0;
  double d = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), d);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(d)) {
    ctx_->error(file_, v.Mark(), path, "expected a number, got " + describe(v));
    return std::nullopt;
  }
  return d;
}

void Section::range_error(const YAML::Mark& mark, const std::string& path, double value, const Range& range) {
  ctx_->error(file_, mark, path, number(value) + " is out of range " + range.to_string());
}

void Section::real(std::string_view key, double& out, Range range, Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  const auto d = parse_real(key_path(key), *v);
  if (!d) return;
  if (!range.contains(*d)) return range_error(v->Mark(), key_path(key), *d, range);
  out = *d;
}

void Section::unsigned_integer(std::string_view key, std::uint64_t& out, Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  const std::string s = v->IsScalar() && !quoted(*v) ? v->Scalar() : std::string();
  std::string_view digits = s;
  if (digits.starts_with('+')) digits.remove_prefix(1);
  const auto n = parse_magnitude(digits);
  if (!n) {
    ctx_->error(file_, v->Mark(), key_path(key), "expected a non-negative integer, got " + describe(*v));
    return;
  }
  out = *n;
}

void Section::boolean(std::string_view key, bool& out, Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  if (v->IsScalar() && !quoted(*v) && (v->Scalar() == "true" || v->Scalar() == "false")) {
    out = v->Scalar() == "true";
    return;
  }
  ctx_->error(file_, v->Mark(), key_path(key), "expected true or false, got " + describe(*v));
}

void Section::string(std::string_view key, std::string& out, std::size_t min_len, std::size_t max_len,
                     Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  if (!v->IsScalar()) {
    ctx_->error(file_, v->Mark(), key_path(key), "expected a string, got " + describe(*v));
    return;
  }
  const std::string& s = v->Scalar();
  if (s.size() < min_len || s.size() > max_len) {
    ctx_->error(file_, v->Mark(), key_path(key),
                "length " + std::to_string(s.size()) + " is out of range [" + std::to_string(min_len) + ", " +
                    std::to_string(max_len) + "]");
    return;
  }
  out = s;
}

void Section::auto_or_integer(std::string_view key, int& out, std::int64_t lo, std::int64_t hi) {
  auto v = value(key, optional);
  if (!v) return;
  if (v->IsScalar() && v->Scalar() == "auto") {
    out = 0;
    return;
  }
  if (!v->IsScalar() || quoted(*v)) {
    ctx_->error(file_, v->Mark(), key_path(key), "expected auto or an integer, got " + describe(*v));
    return;
  }
  auto n = parse_integer(key, *v);
  if (!n) return;
  if (*n < lo || *n > hi) {
    ctx_->error(file_, v->Mark(), key_path(key),
                std::to_string(*n) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "] (or auto)");
    return;
  }
  out = static_cast<int>(*n);
}

void Section::path(std::string_view key, fs::path& out, Requirement req, bool must_exist) {
  auto v = value(key, req);
  if (!v) return;
  if (!v->IsScalar() || v->Scalar().empty()) {
    ctx_->error(file_, v->Mark(), key_path(key), "expected a file path, got " + describe(*v));
    return;
  }
  fs::path p = v->Scalar();
  if (p.is_relative()) p = ctx_->base_dir / p;
  p = p.lexically_normal();
  if (must_exist) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      ctx_->error(file_, v->Mark(), key_path(key), "no such file: " + p.string());
      return;
    }
  }
  out = p;
}

void Section::reals(std::string_view key, std::span<double> out, Range range, Requirement req) {
  auto v = value(key, req);
  if (!v) return;
  if (!v->IsSequence() || v->size() != out.size()) {
    ctx_->error(file_, v->Mark(), key_path(key),
                "expected a list of " + std::to_string(out.size()) + " numbers, got " +
                    (v->IsSequence() ? std::to_string(v->size()) + " items" : describe(*v)));
    return;
  }
  std::array<double, 16> got{};
  bool ok = out.size() <= got.size();
  for (std::size_t i = 0; ok && i < out.size(); ++i) {
    const YAML::Node item = (*v)[i];
    const std::string path = key_path(key) + "[" + std::to_string(i) + "]";
    const auto d = parse_real(path, item);
    if (d && !range.contains(*d)) range_error(item.Mark(), path, *d, range);
    if (!d || !range.contains(*d)) {
      ok = false;
      continue;
    }
    got[i] = *d;
  }
  if (ok) std::copy_n(got.begin(), out.size(), out.begin());
}

bool Section::real_rows(std::string_view key, std::size_t columns, Range range, std::vector<double>& out,
                        Requirement req) {
  auto v = value(key, req);
  if (!v) return req == optional;
  if (!v->IsSequence()) {
    ctx_->error(file_, v->Mark(), key_path(key), "expected a list, got " + describe(*v));
    return false;
  }
  const std::size_t errors_before = ctx_->errors.size();
  const std::size_t size_before = out.size();
  std::size_t i = 0;
  for (const auto& row : *v) {
    const std::string row_path = key_path(key) + "[" + std::to_string(i++) + "]";
    if (!row.IsSequence() || row.size() != columns) {
      ctx_->error(file_, row.Mark(), row_path,
                  "expected a list of " + std::to_string(columns) + " numbers, got " +
                      (row.IsSequence() ? std::to_string(row.size()) + " items" : describe(row)));
      continue;
    }
    std::size_t j = 0;
    for (const auto& item : row) {
      const std::string path = row_path + "[" + std::to_string(j++) + "]";
      const auto d = parse_real(path, item);
      if (!d) continue;
      if (!range.contains(*d)) {
        range_error(item.Mark(), path, *d, range);
        continue;
      }
      out.push_back(*d);
    }
  }
  if (ctx_->errors.size() == errors_before) return true;
  out.resize(size_before);
  return false;
}

void Section::real_list(std::string_view key, std::size_t min_n, std::size_t max_n, Requirement req,
                        std::vector<double>* out) {
  auto v = value(key, req);
  if (!v) return;
  if (!v->IsSequence() || v->size() < min_n || v->size() > max_n) {
    ctx_->error(
        file_, v->Mark(), key_path(key),
        "expected a list of " +
            (min_n == max_n ? std::to_string(min_n) : std::to_string(min_n) + ".." + std::to_string(max_n)) +
            " numbers, got " + (v->IsSequence() ? std::to_string(v->size()) + " items" : describe(*v)));
    return;
  }
  for (std::size_t i = 0; i < v->size(); ++i) {
    const YAML::Node item = (*v)[i];
    double d = 0.0;
    const std::string s = item.IsScalar() ? item.Scalar() : std::string();
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
    if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(d)) {
      ctx_->error(file_, item.Mark(), key_path(key) + "[" + std::to_string(i) + "]",
                  "expected a number, got " + describe(item));
    } else if (out != nullptr) {
      out->push_back(d);
    }
  }
}

void Section::choice_error(std::string_view key, const YAML::Node& v, std::string allowed) {
  ctx_->error(file_, v.Mark(), key_path(key), "expected one of " + allowed + ", got " + describe(v));
}

void Section::check(std::string_view key, double value, Range range) {
  if (!range.contains(value)) range_error(mark_of(key), key_path(key), value, range);
}

void Section::check_item(std::string_view key, std::size_t index, double value, Range range,
                         std::string_view what) {
  if (range.contains(value)) return;
  std::string message(what);
  if (!message.empty()) message += ' ';
  error_at_item(key, index, message + number(value) + " is out of range " + range.to_string());
}

void Section::error_at(std::string_view key, std::string message) {
  ctx_->error(file_, mark_of(key), key_path(key), std::move(message));
}

void Section::error_at_item(std::string_view key, std::size_t index, std::string message) {
  YAML::Mark mark = mark_of(key);
  if (map_) {
    const YAML::Node list = node_[std::string(key)];
    if (list.IsSequence() && index < list.size()) mark = list[index].Mark();
  }
  ctx_->error(file_, mark, key_path(key) + "[" + std::to_string(index) + "]", std::move(message));
}

void Section::finish() {
  if (finished_) return;
  finished_ = true;
  if (!map_) return;
  std::vector<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar()) {
      ctx_->error(file_, k.Mark(), path_, "keys must be plain names, got " + describe(k));
      continue;
    }
    const std::string& name = k.Scalar();
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      ctx_->error(file_, k.Mark(), key_path(name), "duplicate key");
      continue;
    }
    seen.push_back(name);
    if (allow_others_ || std::find(known_.begin(), known_.end(), name) != known_.end()) continue;
    std::string message = "unknown key";
    std::size_t best = 3;  // suggest only close names
    std::string suggestion;
    for (const auto& candidate : known_) {
      const std::size_t d = edit_distance(name, candidate);
      if (d < best) {
        best = d;
        suggestion = candidate;
      }
    }
    if (!suggestion.empty()) message += " (did you mean " + suggestion + "?)";
    ctx_->error(file_, k.Mark(), key_path(name), message);
  }
}

}  // namespace footing::platform::schema
