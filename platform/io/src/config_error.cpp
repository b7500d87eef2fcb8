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

std::string reason_after_path(const std::string& path, const DetailedError& e) {
  std::string_view reason = e.message;
  const std::string prefix = path + ": ";
  if (reason.starts_with(prefix)) reason.remove_prefix(prefix.size());
  return std::string(reason);
}

FileErrors file_errors(const std::string& path, DetailedError e) {
  FileErrors out;
  out.errors.push_back({path, 0, 0, "", reason_after_path(path, e)});
  out.code = e.code;
  out.message = std::move(e.message);
  return out;
}

FileErrors file_errors(Error code, ConfigErrors errors) {
  FileErrors out;
  out.code = code;
  out.message = format(errors);
  out.errors = std::move(errors);
  return out;
}

}  // namespace footing::platform
