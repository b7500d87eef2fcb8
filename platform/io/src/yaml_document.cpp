#include "footing/platform/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <optional>
#include <sstream>
#include <vector>

#include "footing/platform/config_error.hpp"
#include "footing/platform/read_file.hpp"

namespace footing::platform {

namespace {

YamlError at(const YAML::Mark& mark, std::string message) {
  const bool has = !mark.is_null() && mark.line >= 0;
  return {Error::parse_error, has ? mark.line + 1 : 0, has ? mark.column + 1 : 0, std::move(message)};
}

// The first byte that is not part of a well-formed UTF-8 sequence (no overlongs, no
// surrogates, nothing above U+10FFFF), or npos.
std::size_t first_invalid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the first continuation byte
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return i;
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? lo : 0x80U) || b > (k == 1 ? hi : 0xBFU)) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

YamlError error_at_offset(std::string_view text, std::size_t offset, std::string message) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {Error::parse_error, line, column, std::move(message)};
}

// Where the quoted scalar that starts at (or after the properties at) `pos` ends: true
// when its closing quote is in `text`. Properties are a tag (!x, !!str, !<...>) and an
// anchor (&name), in either order, separated by blanks.
bool quote_closes(std::string_view text, std::size_t pos) {
  for (int props = 0; props < 2 && pos < text.size() && (text[pos] == '!' || text[pos] == '&'); ++props) {
    while (pos < text.size() && text[pos] != ' ' && text[pos] != '\t' && text[pos] != '\n' &&
           text[pos] != '\r')
      ++pos;
    while (pos < text.size() &&
           (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n' || text[pos] == '\r')) {
      ++pos;
    }
  }
  if (pos >= text.size()) return true;
  const char q = text[pos];
  if (q != '"' && q != '\'') return true;  // plain or block scalar
  for (std::size_t i = pos + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') {
      ++i;  // an escaped character
    } else if (text[i] == q) {
      if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' inside single quotes is one quote
      } else {
        return true;
      }
    }
  }
  return false;
}

// yaml-cpp 0.7 accepts a quoted scalar without its closing quote when the file ends
// after a line break: the scalar then runs to the end of the file, so it is the last
// node of the document. Follows the last child down from the root (maps and sequences
// keep document order) and checks that node's quote. Bounded: an alias can make a node
// its own child, so the walk stops when it does not move forward.
std::optional<YamlError> unterminated_quote(const YAML::Node& root, std::string_view text, std::size_t bom) {
  // Node::operator= writes through to the node it refers to (it would edit the
  // document); reset() only rebinds the handle.
  YAML::Node n;
  n.reset(root);
  for (;;) {
    const YAML::Mark m = n.Mark();
    if (m.is_null() || m.pos < 0) return std::nullopt;
    YAML::Node next;
    if (n.IsMap()) {
      YAML::Node key, value;
      for (const auto& kv : n) {
        key.reset(kv.first);
        value.reset(kv.second);
      }
      if (!key.IsDefined()) return std::nullopt;
      // A key with no value ("b:" or a lone key at the end) leaves the key last.
      const bool value_last = value.IsDefined() && !value.IsNull() && !value.Mark().is_null() &&
                              value.Mark().pos >= key.Mark().pos;
      next.reset(value_last ? value : key);
    } else if (n.IsSequence()) {
      if (n.size() == 0) return std::nullopt;
      next.reset(n[n.size() - 1]);
    } else {
      if (!n.IsScalar() || quote_closes(text, static_cast<std::size_t>(m.pos) + bom)) return std::nullopt;
      return at(m, "unterminated quoted string (no closing quote before the end of the file)");
    }
    // A collection's children start after it (a block map's first key shares its
    // position, but a key is a scalar); anything else came through an alias.
    if (!next.IsScalar() && next.Mark().pos <= m.pos) return std::nullopt;
    n.reset(next);
  }
}

// Counts document starts and keeps the second one's position; ignores the content.
struct DocumentStarts final : YAML::EventHandler {
  int count = 0;
  YAML::Mark second = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++count == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

std::string format_yaml_error(std::string_view file, const YamlError& e) {
  std::string out(file);
  if (e.line > 0) out += ":" + std::to_string(e.line) + ":" + std::to_string(e.column);
  return out + ": " + e.message;
}

std::expected<YAML::Node, YamlError> parse_yaml_document(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes) {
    return std::unexpected(YamlError{Error::capacity_exceeded, 0, 0,
                                     "larger than the limit of " + std::to_string(max_bytes) + " bytes (" +
                                         std::to_string(text.size()) + " bytes)"});
  }
  if (const std::size_t bad = first_invalid_utf8(text); bad != std::string_view::npos) {
    return std::unexpected(error_at_offset(text, bad, "not UTF-8 text (YAML is Unicode)"));
  }
  // yaml-cpp's marks do not count a UTF-8 byte-order mark.
  const std::size_t bom = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  try {
    // Count the documents first, stopping at the second. Not YAML::LoadAll: on a flow
    // entry at the top level (the text "," or `{a: 1},`) yaml-cpp 0.7's parser returns
    // empty document after empty document without consuming the token, and LoadAll
    // collects them until memory runs out (found by fuzz_scene). Not YAML::Load alone
    // either: it stops after the first document and never looks at the rest, which may
    // not even parse.
    {
      std::istringstream in{std::string(text)};
      YAML::Parser parser(in);
      DocumentStarts starts;
      const bool first = parser.HandleNextDocument(starts);
      if (first && parser.HandleNextDocument(starts)) {
        // Report the separator's line if there is one before the second document.
        const std::string message = "a second YAML document (after ---): one document per file";
        const YAML::Mark m = starts.second;
        const std::size_t end =
            m.pos >= 0 ? std::min(static_cast<std::size_t>(m.pos) + bom, text.size()) : text.size();
        // (The second document's start mark is on its "---" when it has one.)
        const std::size_t sep = text.substr(0, std::min(end + 4, text.size())).rfind("\n---");
        if (sep != std::string_view::npos) return std::unexpected(error_at_offset(text, sep + 1, message));
        return std::unexpected(
            at(m, "text after the end of the first YAML document (read as a second one): one document per file"));
      }
      if (!first) return YAML::Node(YAML::NodeType::Null);
    }
    const std::vector<YAML::Node> docs{YAML::Load(std::string(text))};
    if (auto e = unterminated_quote(docs[0], text, bom)) return std::unexpected(*e);
    return docs[0];
  } catch (const YAML::Exception& e) {
    return std::unexpected(at(e.mark, e.msg));
  }
}

std::expected<YAML::Node, YamlError> load_yaml_file(const std::filesystem::path& file,
                                                    std::size_t max_bytes) {
  auto text = read_file(file, max_bytes);
  if (!text) return std::unexpected(YamlError{text.error().code, 0, 0, reason_after_path(file.string(), text.error())});
  return parse_yaml_document(*text, max_bytes);
}

}  // namespace footing::platform
