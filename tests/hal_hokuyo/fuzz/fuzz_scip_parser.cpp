// libFuzzer target for the SCIP parser. The input is a byte stream; it is parsed whole
// and again in chunks whose sizes come from the input itself, and the two event
// sequences must agree (the parser is incremental). Events must respect the capacities.
// Built by clang++ directly (see tests/hal_hokuyo/CMakeLists.txt), run by ctest -L fuzz.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "footing/hal/hokuyo/scip_parser.hpp"

using namespace footing::hal::hokuyo;

namespace {

// A compact fingerprint of everything an event says.
void record(const ScipParser& p, ScipEvent ev, std::string& log) {
  if (ev == ScipEvent::none) return;  // how often feed() returns empty-handed depends on the split
  log.push_back(static_cast<char>('0' + static_cast<int>(ev)));
  if (ev == ScipEvent::reply) {
    const ScipReplyView r = p.reply();
    if (r.lines.size() > ScipParser::kMaxReplyLines) std::abort();
    log.append(r.echo).append(r.status);
    for (auto l : r.lines) log.append(l).push_back('|');
  } else if (ev == ScipEvent::scan) {
    const ScipScanView s = p.scan();
    if (s.range_mm.size() != s.command.value_count()) std::abort();
    if (!s.intensity.empty() && s.intensity.size() != s.range_mm.size()) std::abort();
    if (s.range_mm.size() > 1081) std::abort();
    log.append(s.echo);
    for (auto v : s.range_mm) log.append(std::to_string(v)).push_back(',');
    for (auto v : s.intensity) log.append(std::to_string(v)).push_back(',');
    log.append(std::to_string(s.stamp_ms));
  } else if (ev == ScipEvent::fault) {
    log.push_back(static_cast<char>('a' + static_cast<int>(p.fault())));
  }
}

std::string run(std::span<const std::uint8_t> data, std::span<const std::uint8_t> sizes) {
  ScipParser p(1081);
  std::string log;
  std::size_t k = 0;
  while (!data.empty()) {
    std::size_t n = data.size();
    if (!sizes.empty()) n = std::min<std::size_t>(n, 1U + sizes[k++ % sizes.size()] % 97U);
    std::span<const std::uint8_t> chunk = data.first(n);
    data = data.subspan(n);
    while (!chunk.empty()) {
      ScipEvent ev{};
      const std::size_t used = p.feed(chunk, ev);
      if (used == 0 || used > chunk.size()) std::abort();
      chunk = chunk.subspan(used);
      record(p, ev, log);
    }
  }
  return log;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  const std::string whole = run(in, {});
  const std::span<const std::uint8_t> sizes = in.first(std::min<std::size_t>(size, 16));
  if (run(in, sizes) != whole) std::abort();
  return 0;
}
