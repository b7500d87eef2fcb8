// libFuzzer target: the recording reader (record.cpp). The input is written as one segment
// file of a scratch recording directory (tmpfs when there is one) and read back record by
// record. Properties: every record returned lies inside the file, with a payload no
// longer than the format's limit; the counters add up (records returned, bytes consumed
// never more than the file holds); the reader ends (no endless resync) and reports no
// I/O error on a readable file. ASan checks that no read leaves the buffer.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "footing/platform/record.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace footing::platform;

namespace {

fs::path g_dir;
fs::path g_segment;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  g_dir = footing::fuzz::make_scratch_dir(base, "footing-fuzz-record-");
  g_segment = g_dir / "footing-000000000001.frec";
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = ::open(g_segment.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0 || ::write(fd, data, size) != static_cast<ssize_t>(size) || ::close(fd) != 0) std::abort();

  auto reader = RecordReader::open(g_dir);
  if (!reader || (*reader)->segment_count() != 1) std::abort();
  Record rec;
  std::uint64_t records = 0;
  std::uint64_t record_bytes = 0;
  for (;;) {
    const auto more = (*reader)->next(rec);
    if (!more) std::abort();  // a readable file never gives an I/O error
    if (!*more) break;
    ++records;
    if (rec.payload.size() > RecordWriter::kMaxPayload) std::abort();
    record_bytes += rec.payload.size() + RecordWriter::kRecordOverhead;
    if (record_bytes + RecordWriter::kHeaderBytes > size) std::abort();
    if (rec.segment != 1) std::abort();
    // Touch every payload byte: ASan sees a span that points outside the buffer.
    unsigned sum = 0;
    for (const std::byte b : rec.payload) sum += std::to_integer<unsigned>(b);
    if (sum > 255U * rec.payload.size()) std::abort();
    if (records > size) std::abort();  // each record takes at least 24 bytes
  }
  const RecordReaderCounters c = (*reader)->counters();
  if (c.records != records) std::abort();
  if (c.skipped_bytes > size) std::abort();
  if (c.bad_segments > 1 || c.truncated > 1) std::abort();
  return 0;
}
