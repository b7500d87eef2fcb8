// An incremental CSV line splitter: bytes in (any chunking), rows out. Pure, no I/O.
// Dialect: one record per line ("\n" or "\r\n"), fields separated by ',', surrounding
// spaces and tabs trimmed, no quoting (a field may not contain ',' or a newline). The last
// line may lack its newline. Lines are numbered from 1; blank lines are reported too (with
// zero fields) so the caller can count them.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace footing::intensity::tools {

struct CsvRow {
  std::size_t line = 0;                      // 1-based line number
  std::string_view raw;                      // the line without its newline
  std::span<const std::string_view> fields;  // empty for a blank line
};

class CsvParser {
 public:
  // Return false to stop parsing (feed/finish then return false too).
  using RowFn = std::function<bool(const CsvRow&)>;

  // Feeds the next chunk; complete lines are emitted, a trailing partial line is kept.
  bool feed(std::string_view chunk, const RowFn& fn);
  // Emits the last line if it had no newline. The parser is then reset.
  bool finish(const RowFn& fn);
  [[nodiscard]] std::size_t lines() const noexcept { return line_; }

 private:
  bool emit(std::string_view line, const RowFn& fn);
  std::string partial_;
  std::vector<std::string_view> fields_;
  std::size_t line_ = 0;
};

}  // namespace footing::intensity::tools
