#include "files.hpp"

#include <cstdio>
#include <memory>

namespace footing::intensity::tools {

std::expected<void, std::string> write_bytes(const std::string& path, std::span<const std::uint8_t> bytes) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) return std::unexpected(path + ": cannot open for writing");
  if (std::fwrite(bytes.data(), 1, bytes.size(), f.get()) != bytes.size()) return std::unexpected(path + ": write error");
  if (std::fclose(f.release()) != 0) return std::unexpected(path + ": write error on close");
  return {};
}

}  // namespace footing::intensity::tools
