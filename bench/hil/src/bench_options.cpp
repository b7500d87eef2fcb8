// The bench's options by name: the table's classifiers and segmenters, and the fault
// list of --faults (bench_run.hpp).
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "footing/bench/hil/bench_run.hpp"

namespace footing::bench::hil {

const char* to_string(BenchClassifier c) noexcept {
  switch (c) {
    case BenchClassifier::simple: return "simple";
    case BenchClassifier::majority: return "majority";
    case BenchClassifier::probability_vote: return "probability-vote";
    case BenchClassifier::likelihood: return "likelihood";
  }
  return "?";
}

const char* to_string(pipeline::SegmenterKind k) noexcept {
  switch (k) {
    case pipeline::SegmenterKind::laser: return "laser";
    case pipeline::SegmenterKind::intensity: return "intensity";
    case pipeline::SegmenterKind::cloud: return "cloud";
    case pipeline::SegmenterKind::color: return "color";
  }
  return "?";
}

const char* to_string(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::corrupt_bytes: return "corrupt";
    case FaultKind::bad_checksum: return "checksum";
    case FaultKind::drop_scans: return "drop";
    case FaultKind::unplug: return "unplug";
    case FaultKind::camera_stall: return "camera-stall";
    case FaultKind::bus_off: return "bus-off";
  }
  return "?";
}

Detailed<std::vector<FaultSpec>> parse_faults(const std::string& spec) {
  std::vector<FaultSpec> out;
  std::size_t pos = 0;
  while (pos < spec.size()) {
    const std::size_t comma = std::min(spec.find(',', pos), spec.size());
    const std::string item = spec.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const std::size_t at = item.find('@');
    auto bad = [&](const std::string& why) {
      return fail(Error::parse_error, "--faults: '" + item + "': " + why);
    };
    if (at == std::string::npos) return bad("expected KIND@SECONDS[:ARG]");
    const std::string kind = item.substr(0, at);
    FaultSpec f;
    if (kind == "corrupt")
      f.kind = FaultKind::corrupt_bytes;
    else if (kind == "checksum")
      f.kind = FaultKind::bad_checksum;
    else if (kind == "drop")
      f.kind = FaultKind::drop_scans;
    else if (kind == "unplug")
      f.kind = FaultKind::unplug;
    else if (kind == "camera-stall")
      f.kind = FaultKind::camera_stall;
    else if (kind == "bus-off")
      f.kind = FaultKind::bus_off;
    else
      return bad("unknown kind (corrupt, checksum, drop, unplug, camera-stall, bus-off)");
    const std::string rest = item.substr(at + 1);
    const std::size_t colon = rest.find(':');
    char* end = nullptr;
    const std::string when = rest.substr(0, colon);
    f.at_s = std::strtod(when.c_str(), &end);
    if (when.empty() || *end != '\0' || !(f.at_s >= 0.0)) return bad("time must be seconds >= 0");
    const bool timed =
        f.kind == FaultKind::unplug || f.kind == FaultKind::camera_stall || f.kind == FaultKind::bus_off;
    f.duration_s = timed ? 0.5 : 0.0;
    if (colon != std::string::npos) {
      const std::string arg = rest.substr(colon + 1);
      const double v = std::strtod(arg.c_str(), &end);
      if (arg.empty() || *end != '\0' || !(v > 0.0)) return bad("argument must be a positive number");
      if (timed)
        f.duration_s = v;
      else
        f.count = static_cast<int>(std::lround(v));
    }
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FaultSpec& a, const FaultSpec& b) { return a.at_s < b.at_s; });
  return out;
}

}  // namespace footing::bench::hil
