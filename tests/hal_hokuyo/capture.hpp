// Reads the real Hokuyo captures carried in tests/data/hokuyo (FOOTING_TEST_DATA_DIR; layout
// and provenance in the README there: records of 4-byte seconds, 4-byte microseconds, 4-byte length, all big-endian,
// then the payload).
#pragma once

#include <cstdint>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace footing::test {

struct CaptureRecord {
  std::uint32_t sec = 0;
  std::uint32_t usec = 0;
  std::vector<std::uint8_t> bytes;
};

inline std::string capture_path(const std::string& name) {
  // Built with append: GCC 12 warns (falsely) about operator+ on string literals here.
  std::string p = FOOTING_TEST_DATA_DIR;
  p.append("/hokuyo/");
  p.append(name);
  return p;
}

inline std::vector<CaptureRecord> read_capture_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    // Say which file is missing rather than fail later on an empty byte stream.
    std::fprintf(stderr, "capture not found: %s (tests/data/hokuyo in the source tree)\n", path.c_str());
  }
  const std::vector<std::uint8_t> d((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<CaptureRecord> out;
  auto be32 = [&](std::size_t i) {
    return (std::uint32_t{d[i]} << 24U) | (std::uint32_t{d[i + 1]} << 16U) |
           (std::uint32_t{d[i + 2]} << 8U) | std::uint32_t{d[i + 3]};
  };
  std::size_t i = 0;
  while (i + 12 <= d.size()) {
    CaptureRecord r;
    r.sec = be32(i);
    r.usec = be32(i + 4);
    const std::uint32_t n = be32(i + 8);
    i += 12;
    if (i + n > d.size()) break;
    r.bytes.assign(d.begin() + static_cast<std::ptrdiff_t>(i), d.begin() + static_cast<std::ptrdiff_t>(i + n));
    i += n;
    out.push_back(std::move(r));
  }
  return out;
}

inline std::vector<CaptureRecord> read_capture(const std::string& name) {
  return read_capture_file(capture_path(name));
}

inline std::vector<std::uint8_t> capture_stream(const std::string& name) {
  std::vector<std::uint8_t> s;
  for (const auto& r : read_capture(name)) s.insert(s.end(), r.bytes.begin(), r.bytes.end());
  return s;
}

}  // namespace footing::test
