#include "files.hpp"

#include <cstdio>
#include <memory>

namespace footing::intensity::tools {

std::expected<std::vector<std::uint8_t>, std::string> read_bytes(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return std::unexpected(path + ": cannot open for reading");
  std::vector<std::uint8_t> out;
  std::uint8_t buf[65536];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, f.get())) out.insert(out.end(), buf, buf + n);
  if (std::ferror(f.get())) return std::unexpected(path + ": read error");
  return out;
}

std::expected<void, std::string> write_bytes(const std::string& path, std::span<const std::uint8_t> bytes) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) return std::unexpected(path + ": cannot open for writing");
  if (std::fwrite(bytes.data(), 1, bytes.size(), f.get()) != bytes.size()) return std::unexpected(path + ": write error");
  if (std::fclose(f.release()) != 0) return std::unexpected(path + ": write error on close");
  return {};
}

}  // namespace footing::intensity::tools
