#include "footing/hal/hokuyo/sensor_info.hpp"

#include <numbers>

#include "footing/hal/hokuyo/scip_codec.hpp"

namespace footing::hal::hokuyo {

double SensorInfo::angle_rad(std::uint32_t step) const noexcept {
  if (ares == 0) return 0.0;
  return (static_cast<double>(step) - static_cast<double>(afrt)) * 2.0 * std::numbers::pi /
         static_cast<double>(ares);
}

std::int64_t SensorInfo::scan_period_ns() const noexcept {
  if (scan_rpm == 0) return 0;
  return 60'000'000'000LL / static_cast<std::int64_t>(scan_rpm);
}

std::int64_t SensorInfo::step_period_ns() const noexcept {
  if (ares == 0) return 0;
  return scan_period_ns() / static_cast<std::int64_t>(ares);
}

bool apply_info_lines(std::span<const std::string_view> lines, SensorInfo& info) {
  bool ok = true;
  for (const std::string_view line : lines) {
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string_view key = line.substr(0, colon);
    const std::string_view value = line.substr(colon + 1);
    auto number = [&](std::uint32_t& field) {
      const auto v = parse_decimal(value);
      if (v) {
        field = *v;
      } else {
        ok = false;
      }
    };
    if (key == "VEND") info.vendor = value;
    else if (key == "PROD") info.product = value;
    else if (key == "FIRM") info.firmware = value;
    else if (key == "PROT") info.protocol = value;
    else if (key == "SERI") info.serial = value;
    else if (key == "MODL") info.model = value;
    else if (key == "DMIN") number(info.dmin_mm);
    else if (key == "DMAX") number(info.dmax_mm);
    else if (key == "ARES") number(info.ares);
    else if (key == "AMIN") number(info.amin);
    else if (key == "AMAX") number(info.amax);
    else if (key == "AFRT") number(info.afrt);
    else if (key == "SCAN") number(info.scan_rpm);
    else if (key == "LASR") info.laser = value;
    else if (key == "SCSP") info.speed = value;
    else if (key == "MESM") info.mode = value;
    else if (key == "SBPS") info.bitrate = value;
    else if (key == "TIME") info.time = value;
    else if (key == "STAT") info.state = value;
  }
  return ok;
}

}  // namespace footing::hal::hokuyo
