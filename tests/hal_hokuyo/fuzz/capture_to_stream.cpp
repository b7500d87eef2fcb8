// Writes the sensor byte stream of a capture (its .logr payloads concatenated): the seed
// corpus of the parser fuzzer. Usage: hokuyo_capture_to_stream CAPTURE.logr OUT
#include <cstdio>

#include "../capture.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: hokuyo_capture_to_stream CAPTURE.logr OUT\n");
    return 2;
  }
  std::ifstream probe(argv[1], std::ios::binary);
  if (!probe) {
    std::fprintf(stderr, "hokuyo_capture_to_stream: cannot read %s\n", argv[1]);
    return 1;
  }
  std::vector<std::uint8_t> bytes;
  for (const auto& r : footing::test::read_capture_file(argv[1])) bytes.insert(bytes.end(), r.bytes.begin(), r.bytes.end());
  std::FILE* f = std::fopen(argv[2], "wb");
  if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "hokuyo_capture_to_stream: cannot write %s\n", argv[2]);
    return 1;
  }
  return 0;
}
