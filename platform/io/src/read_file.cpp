#include "footing/platform/read_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace footing::platform {

namespace {

std::unexpected<DetailedError> file_fail(Error code, const std::filesystem::path& path,
                                         const std::string& what) {
  return fail(code, path.string() + ": " + what);
}

std::string over_limit(std::uintmax_t max_bytes) {
  return "larger than the limit of " + std::to_string(max_bytes) + " bytes";
}

}  // namespace

Detailed<std::string> read_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // std::FILE, not iostreams: errno says why an open failed.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return file_fail(Error::io_error, path, std::string("cannot open: ") + std::strerror(errno));
  // fstat on the open file, not stat on the name: it is the file that will be read.
  struct stat st {};
  if (::fstat(::fileno(f.get()), &st) != 0) {
    return file_fail(Error::io_error, path, std::string("cannot stat: ") + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) return file_fail(Error::io_error, path, "is a directory");
  std::string out;
  // The size of a regular file is checked before reading. For anything else (pipes and
  // /proc files report 0) and for a file that grows, the loop checks as it reads.
  if (S_ISREG(st.st_mode)) {
    const auto size = static_cast<std::uintmax_t>(st.st_size);
    if (size > max_bytes) {
      return file_fail(Error::capacity_exceeded, path,
                       over_limit(max_bytes) + " (" + std::to_string(size) + " bytes)");
    }
    if (size <= out.max_size()) out.reserve(static_cast<std::size_t>(size));
  }
  char buf[65536];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, f.get())) {
    if (out.size() + n > max_bytes) return file_fail(Error::capacity_exceeded, path, over_limit(max_bytes));
    out.append(buf, n);
  }
  if (std::ferror(f.get()) != 0)
    return file_fail(Error::io_error, path, std::string("read error: ") + std::strerror(errno));
  return out;
}

}  // namespace footing::platform
