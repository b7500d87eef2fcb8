#include "footing/platform/config_error.hpp"

namespace footing::platform {

std::string format(const ConfigError& e) {
  std::string out = e.file;
  if (e.line > 0) out += ":" + std::to_string(e.line) + ":" + std::to_string(e.column);
  out += ": ";
  if (!e.path.empty()) out += e.path + ": ";
  out += e.message;
  return out;
}

std::string format(const ConfigErrors& errors) {
  std::string out;
  for (const ConfigError& e : errors) {
    if (!out.empty()) out += '\n';
    out += format(e);
  }
  return out;
}

}  // namespace footing::platform
