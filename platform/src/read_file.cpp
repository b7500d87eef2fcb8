#include "footing/platform/read_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

namespace footing::platform {

namespace {

std::unexpected<DetailedError> file_fail(Error code, const std::filesystem::path& path,
                                         const std::string& what) {
  return fail(code, path.string() + ": " + what);
}

}  // namespace

Detailed<std::string> read_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // std::FILE, not iostreams: errno says why an open failed.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return file_fail(Error::io_error, path, std::string("cannot open: ") + std::strerror(errno));
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return file_fail(Error::io_error, path, "is a directory");
  std::string out;
  // The size is a hint (pipes and /proc files report 0); the loop reads to the end either way.
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) {
    return file_fail(Error::capacity_exceeded, path,
                     std::to_string(size) + " bytes, more than the limit of " + std::to_string(max_bytes));
  }
  if (!ec && size <= out.max_size()) out.reserve(static_cast<std::size_t>(size));
  char buf[65536];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, f.get())) {
    if (out.size() + n > max_bytes) {
      return file_fail(Error::capacity_exceeded, path,
                       "more than the limit of " + std::to_string(max_bytes) + " bytes");
    }
    out.append(buf, n);
  }
  if (std::ferror(f.get()) != 0)
    return file_fail(Error::io_error, path, std::string("read error: ") + std::strerror(errno));
  return out;
}

}  // namespace footing::platform
