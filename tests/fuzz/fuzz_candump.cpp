// libFuzzer target: candump log lines (platform/candump_log.cpp). The input is split into
// lines; every line that parses must format back to a line that parses to the same
// record (stamp, interface, id, flags, length, data), and a refusal is a value.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "footing/platform/candump_log.hpp"

using footing::platform::CandumpRecord;

namespace {

bool same(const CandumpRecord& a, const CandumpRecord& b) {
  const auto& fa = a.frame;
  const auto& fb = b.frame;
  if (a.stamp_ns != b.stamp_ns || a.iface != b.iface || a.remote != b.remote) return false;
  if (fa.id != fb.id || fa.len != fb.len || fa.extended != fb.extended || fa.fd != fb.fd ||
      fa.error_frame != fb.error_frame || fa.stamp_ns != fb.stamp_ns) {
    return false;
  }
  for (std::size_t i = 0; i < fa.len; ++i) {
    if (fa.data[i] != fb.data[i]) return false;
  }
  return true;
}

void check_line(std::string_view line) {
  const auto rec = footing::platform::parse_candump_line(line);
  if (!rec) return;
  const auto& f = rec->frame;
  // What the header promises about an accepted line.
  if (f.len > (f.fd ? 64U : 8U)) std::abort();
  if (f.stamp_ns != rec->stamp_ns || rec->stamp_ns < 0) std::abort();
  if (!f.extended && !f.error_frame && f.id > 0x7FFU) std::abort();
  if (f.id > 0x1FFFFFFFU || rec->iface.empty()) std::abort();
  // The writer has no remote-request form ("#R" is read only): no round trip for those.
  if (rec->remote) return;
  const std::string again = footing::platform::format_candump_line(f, rec->iface, rec->stamp_ns);
  const auto back = footing::platform::parse_candump_line(again);
  if (!back || !same(*rec, *back)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view in(reinterpret_cast<const char*>(data), size);
  check_line(in);  // the whole input as one line (embedded '\n' included)
  while (!in.empty()) {
    const auto nl = in.find('\n');
    const std::string_view line = in.substr(0, nl == std::string_view::npos ? in.size() : nl + 1);
    check_line(line);
    in.remove_prefix(line.size());
  }
  return 0;
}
