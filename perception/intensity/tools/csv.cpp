#include "csv.hpp"

namespace footing::intensity::tools {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

bool CsvParser::emit(std::string_view line, const RowFn& fn) {
  ++line_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  fields_.clear();
  if (!trim(line).empty()) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields_.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  return fn(CsvRow{line_, line, fields_});
}

bool CsvParser::feed(std::string_view chunk, const RowFn& fn) {
  while (!chunk.empty()) {
    const std::size_t nl = chunk.find('\n');
    if (nl == std::string_view::npos) {
      partial_.append(chunk);
      return true;
    }
    bool go = true;
    if (partial_.empty()) {
      go = emit(chunk.substr(0, nl), fn);
    } else {
      // The line began in an earlier chunk: only this line is copied.
      partial_.append(chunk.substr(0, nl));
      go = emit(partial_, fn);
      partial_.clear();
    }
    if (!go) return false;
    chunk.remove_prefix(nl + 1);
  }
  return true;
}

bool CsvParser::finish(const RowFn& fn) {
  bool go = true;
  if (!partial_.empty()) go = emit(partial_, fn);
  partial_.clear();
  line_ = 0;
  return go;
}

}  // namespace footing::intensity::tools
