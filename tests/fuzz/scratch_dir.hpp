// A per-process scratch directory for harnesses whose parser reads files by name. A
// fuzzer that finds a crash dies without running atexit handlers, so directories left by
// processes that no longer exist are removed at the next start.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace footing::fuzz {

inline std::filesystem::path make_scratch_dir(const std::filesystem::path& base, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(base, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
  const fs::path dir = base / (prefix + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

}  // namespace footing::fuzz
