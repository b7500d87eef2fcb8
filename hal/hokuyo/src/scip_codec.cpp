#include "footing/hal/hokuyo/scip_codec.hpp"

namespace footing::hal::hokuyo {

ScipStatusClass classify_status(std::string_view cmd, std::string_view status) noexcept {
  if (status.size() != 2) return ScipStatusClass::other;
  if (status == "00") return ScipStatusClass::ok;
  if (status == "99") return ScipStatusClass::data_follows;
  if (status == "98") return ScipStatusClass::resumed;
  if (status == "0L") return ScipStatusClass::abnormal;
  if (status == "0D" || status == "0E") return ScipStatusClass::undefined_command;
  if (status == "10") return ScipStatusClass::denied;
  // "02" from BM is "laser already on"; from TM0/TM2 it is "already in / out of adjust
  // mode". Both leave the sensor where we wanted it, so they are not errors.
  if (status == "02" && (cmd == "BM" || cmd == "TM")) return ScipStatusClass::already;
  const auto n = parse_decimal(status);
  if (n && *n >= 50 && *n <= 97) return ScipStatusClass::abnormal;
  if (n && *n >= 1 && *n <= 9) return ScipStatusClass::parameter_error;
  return ScipStatusClass::other;
}

std::string_view status_name(std::string_view status) noexcept {
  if (status == "00") return "ok";
  if (status == "99") return "data_follows";
  if (status == "98") return "resumed_after_error";
  if (status == "0A") return "internal_reply_error";
  if (status == "0B") return "buffer_shortage_or_repeated_command";
  if (status == "0C") return "insufficient_parameters";
  if (status == "0D" || status == "0E") return "undefined_command";
  if (status == "0F") return "insufficient_parameters";
  if (status == "0G" || status == "0H") return "bad_string_tag";
  if (status == "0I") return "firmware_update_mode";
  if (status == "0L") return "abnormal_state";
  if (status == "10") return "denied_in_this_state";
  const auto n = parse_decimal(status);
  if (n && *n >= 50 && *n <= 97) return "hardware_trouble";
  if (n && *n >= 1 && *n <= 9) return "parameter_error";
  return "unknown_status";
}

std::string_view range_error_name(std::uint32_t code) noexcept {
  switch (code) {
    case 0: return "no_object";
    case 1: case 2: case 3: case 4: case 5: return "weak_echo";
    case 6: return "possible_far_object";
    case 7: return "neighbour_steps_in_error";
    case 9: return "error_in_last_two_scans";
    case 16: return "ambiguous_range";
    case 18: return "unspecified";
    case 19: return "not_measurable";
    default: return "measurement_error";
  }
}

}  // namespace footing::hal::hokuyo
