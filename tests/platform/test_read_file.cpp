// platform::read_file(): the one whole-file reader. Content byte for byte, errors that name
// the file and say why, the size cap refused before reading.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "footing/platform/read_file.hpp"

namespace fs = std::filesystem;
using footing::platform::read_file;

namespace {

fs::path scratch_file(const std::string& name, const std::string& content) {
  const fs::path p =
      fs::temp_directory_path() / ("footing_read_file_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

}  // namespace

TEST_CASE("read_file: the whole content, binary bytes included", "[tools][read_file]") {
  std::string content = "line 1\r\nline 2\n";
  content.push_back('\0');
  content += std::string(200000, 'x');  // more than one read buffer
  const fs::path p = scratch_file("content", content);
  const auto r = read_file(p);
  REQUIRE(r.has_value());
  CHECK(*r == content);
  CHECK(footing::platform::as_bytes(*r).size() == content.size());
  const fs::path e = scratch_file("empty", "");
  const auto empty = read_file(e);
  REQUIRE(empty.has_value());
  CHECK(empty->empty());
  fs::remove(p);
  fs::remove(e);
}

TEST_CASE("read_file: errors name the file and say why", "[tools][read_file]") {
  const auto missing = read_file("/nonexistent/footing.yaml");
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().code == footing::Error::io_error);
  CHECK(missing.error().message == "/nonexistent/footing.yaml: cannot open: No such file or directory");
  const auto dir = read_file(fs::temp_directory_path());
  REQUIRE_FALSE(dir.has_value());
  CHECK(dir.error().code == footing::Error::io_error);
}

TEST_CASE("read_file: a file above max_bytes is refused", "[tools][read_file]") {
  const fs::path p = scratch_file("cap", std::string(1000, 'y'));
  CHECK(read_file(p, 1000).has_value());
  const auto big = read_file(p, 999);
  REQUIRE_FALSE(big.has_value());
  CHECK(big.error().code == footing::Error::capacity_exceeded);
  CHECK(big.error().message == p.string() + ": larger than the limit of 999 bytes (1000 bytes)");
  fs::remove(p);
}
