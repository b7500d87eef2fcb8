// Recording container: round trip, rotation under a disk bound, corrupt records refused
// with counts, no allocation per record, and replay pacing.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/platform/record.hpp"
#include "record_test_dir.hpp"

namespace fs = std::filesystem;
using namespace footing;
using namespace footing::platform;
using footing::platform::test::TempDir;

namespace {

std::vector<std::byte> bytes_of(const std::string& s) {
  std::vector<std::byte> v(s.size());
  std::memcpy(v.data(), s.data(), s.size());
  return v;
}

std::string text_of(std::span<const std::byte> b) { return std::string(reinterpret_cast<const char*>(b.data()), b.size()); }

std::vector<fs::path> segments(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::uint64_t dir_bytes(const fs::path& dir) {
  std::uint64_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.file_size();
  return n;
}

void patch(const fs::path& file, std::size_t offset, const std::string& bytes) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

TEST_CASE("records round-trip in order with stream, stamp and payload", "[record]") {
  TempDir dir("roundtrip");
  {
    auto w = RecordWriter::open({dir.path, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    REQUIRE((*w)->write(StreamId::annotation, 5, bytes_of("sim.yaml")));
    REQUIRE((*w)->write(StreamId::scip_bytes, 1'000'000, bytes_of("MD0000108001000\n")));
    REQUIRE((*w)->write(StreamId::gpio_event, 1'000'500, {}));  // empty payloads are records too
    REQUIRE((*w)->write(StreamId::scip_bytes, -7, bytes_of("negative stamps survive")));
    CHECK((*w)->counters().records == 4);
  }
  auto r = RecordReader::open(dir.path);
  REQUIRE(r.has_value());
  Record rec;
  std::vector<std::string> got;
  while (true) {
    auto more = (*r)->next(rec);
    REQUIRE(more.has_value());
    if (!*more) break;
    got.push_back(std::to_string(static_cast<int>(rec.stream)) + "@" + std::to_string(rec.stamp_ns) + ":" +
                  text_of(rec.payload));
  }
  CHECK(got == std::vector<std::string>{"100@5:sim.yaml", "1@1000000:MD0000108001000\n", "3@1000500:",
                                        "1@-7:negative stamps survive"});
  CHECK((*r)->counters().corrupt == 0);
  CHECK((*r)->counters().truncated == 0);
}

TEST_CASE("segments rotate and the directory stays under max_bytes", "[record]") {
  TempDir dir("rotate");
  const std::uint64_t max_bytes = 256 << 10, seg = 64 << 10;
  std::vector<std::byte> payload(1000, std::byte{0xAB});
  std::int64_t last = 0;
  {
    auto w = RecordWriter::open({dir.path, max_bytes, seg});
    REQUIRE(w.has_value());
    for (std::int64_t i = 1; i <= 1000; ++i) {  // ~1 MB: four times the bound
      std::memcpy(payload.data(), &i, sizeof i);
      REQUIRE((*w)->write(StreamId::camera_frame, i, payload));
      REQUIRE(dir_bytes(dir.path) <= max_bytes);
      last = i;
    }
    CHECK((*w)->counters().segments_deleted > 0);
    CHECK((*w)->total_bytes() == dir_bytes(dir.path));
    for (const auto& s : segments(dir.path)) CHECK(fs::file_size(s) <= seg);
  }
  // What is left is the newest, contiguous tail of the stream.
  auto r = RecordReader::open(dir.path);
  REQUIRE(r.has_value());
  Record rec;
  std::int64_t expect = -1, n = 0;
  while (*(*r)->next(rec)) {
    std::int64_t i = 0;
    std::memcpy(&i, rec.payload.data(), sizeof i);
    CHECK(i == rec.stamp_ns);
    if (expect >= 0) CHECK(i == expect);
    expect = i + 1;
    ++n;
  }
  CHECK(expect == last + 1);
  CHECK(n > 150);  // most of 256 KiB of ~1 KB records
}

TEST_CASE("a new writer continues after existing segments and counts them", "[record]") {
  TempDir dir("resume");
  {
    auto w = RecordWriter::open({dir.path, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    REQUIRE((*w)->write(StreamId::annotation, 1, bytes_of("first run")));
  }
  {
    auto w = RecordWriter::open({dir.path, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    REQUIRE((*w)->write(StreamId::annotation, 2, bytes_of("second run")));
    CHECK((*w)->segment_count() == 2);
  }
  const auto segs = segments(dir.path);
  REQUIRE(segs.size() == 2);
  CHECK(segs[0].filename() == "footing-000000000001.frec");
  CHECK(segs[1].filename() == "footing-000000000002.frec");
  auto r = RecordReader::open(dir.path);
  Record rec;
  REQUIRE(*(*r)->next(rec));
  CHECK(text_of(rec.payload) == "first run");
  REQUIRE(*(*r)->next(rec));
  CHECK(text_of(rec.payload) == "second run");
  CHECK(rec.segment == 2);
}

TEST_CASE("corrupt records are refused and counted; the rest are read", "[record]") {
  TempDir dir("corrupt");
  {
    auto w = RecordWriter::open({dir.path, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    for (int i = 0; i < 5; ++i) REQUIRE((*w)->write(StreamId::scip_bytes, i, bytes_of("record-" + std::to_string(i))));
  }
  const fs::path seg = segments(dir.path).at(0);
  constexpr std::size_t rec_size = 24 + 8;  // "record-N"
  auto read_all = [&](RecordReaderCounters& c) {
    auto r = RecordReader::open(dir.path);
    REQUIRE(r.has_value());
    std::vector<std::string> got;
    Record rec;
    while (*(*r)->next(rec)) got.push_back(text_of(rec.payload));
    c = (*r)->counters();
    return got;
  };
  RecordReaderCounters c;

  patch(seg, 16 + 1 * rec_size + 20 + 3, "X");  // a payload byte of record 1: CRC mismatch
  CHECK(read_all(c) == std::vector<std::string>{"record-0", "record-2", "record-3", "record-4"});
  CHECK(c.corrupt == 1);

  patch(seg, 16 + 3 * rec_size, "JUNK");  // record 3's sync word: lost sync, resync at 4
  CHECK(read_all(c) == std::vector<std::string>{"record-0", "record-2", "record-4"});
  CHECK(c.corrupt == 1);
  CHECK(c.resyncs == 1);
  CHECK(c.skipped_bytes == rec_size);

  fs::resize_file(seg, fs::file_size(seg) - 3);  // power cut inside the last record
  CHECK(read_all(c) == std::vector<std::string>{"record-0", "record-2"});
  CHECK(c.truncated == 1);

  // A length that cannot be right is corrupt too, and does not make the reader allocate.
  patch(seg, 16 + 8, std::string("\xff\xff\xff\x7f", 4));  // record 0's length
  CHECK(read_all(c) == std::vector<std::string>{"record-2"});
  CHECK(c.corrupt == 2);

  // A file that is not a segment at all is skipped whole.
  { std::ofstream(dir.path / "footing-000000000009.frec") << "not a recording"; }
  CHECK(read_all(c) == std::vector<std::string>{"record-2"});
  CHECK(c.bad_segments == 1);
}

TEST_CASE("records larger than a segment are refused", "[record]") {
  TempDir dir("big");
  auto w = RecordWriter::open({dir.path, 1 << 20, 64 << 10});
  REQUIRE(w.has_value());
  std::vector<std::byte> big(64 << 10);
  auto s = (*w)->write(StreamId::camera_frame, 1, big);
  REQUIRE_FALSE(s);
  CHECK(s.error() == Error::capacity_exceeded);
  CHECK((*w)->counters().refused == 1);
  CHECK_FALSE(RecordWriter::open({dir.path, 100 << 10, 64 << 10}).has_value());  // max < 2 segments
}

TEST_CASE("writing and reading records allocates nothing after open", "[record][alloc]") {
  TempDir dir("alloc");
  std::vector<std::byte> payload(4000, std::byte{1});
  {
    auto w = RecordWriter::open({dir.path, 512 << 10, 64 << 10});
    REQUIRE(w.has_value());
    footing::test::AllocationCounter counter;
    for (int i = 0; i < 500; ++i) REQUIRE((*w)->write(StreamId::camera_frame, i, payload));  // rotates
    CHECK((*w)->counters().segments_started > 5);
    CHECK((*w)->counters().segments_deleted > 0);
    CHECK(counter.allocations() == 0);
  }
  auto r = RecordReader::open(dir.path);
  REQUIRE(r.has_value());
  footing::test::AllocationCounter counter;
  Record rec;
  int n = 0;
  while (*(*r)->next(rec)) ++n;
  CHECK(n > 50);
  CHECK(counter.allocations() == 0);
}

TEST_CASE("replay pacing scales recorded time; speed 0 is as fast as possible", "[record]") {
  CHECK(replay_due_ns(1000, 50, 1000, 1.0) == 50);
  CHECK(replay_due_ns(1000, 50, 3000, 1.0) == 2050);
  CHECK(replay_due_ns(1000, 50, 3000, 4.0) == 550);
  CHECK(replay_due_ns(1000, 50, 3000, 0.0) == 50);
}

TEST_CASE("record CRC is the IEEE CRC-32", "[record]") {
  const auto b = bytes_of("123456789");
  CHECK(record_crc32(b, {}) == 0xCBF43926U);
  CHECK(record_crc32(std::span<const std::byte>(b).first(4), std::span<const std::byte>(b).subspan(4)) == 0xCBF43926U);
}

// Issue 18: a record with a good CRC and the stamp INT64_MAX overflowed in the replay's
// CAN monitor. Stamps outside +-kMaxStampNs (core/time_math.hpp) are refused as corrupt.
TEST_CASE("records with a valid CRC but an impossible stamp are refused and counted", "[record]") {
  TempDir dir("stamps");
  {
    auto w = RecordWriter::open({dir.path, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    REQUIRE((*w)->write(StreamId::annotation, 1, bytes_of("first")));
    REQUIRE((*w)->write(StreamId::can_rx, std::numeric_limits<Nanoseconds>::max(), bytes_of("max")));
    REQUIRE((*w)->write(StreamId::can_rx, std::numeric_limits<Nanoseconds>::min(), bytes_of("min")));
    REQUIRE((*w)->write(StreamId::can_rx, kMaxStampNs + 1, bytes_of("just over")));
    REQUIRE((*w)->write(StreamId::annotation, kMaxStampNs, bytes_of("largest")));
    REQUIRE((*w)->write(StreamId::annotation, -kMaxStampNs, bytes_of("smallest")));
  }
  auto r = RecordReader::open(dir.path);
  REQUIRE(r.has_value());
  Record rec;
  std::vector<std::string> got;
  while (true) {
    auto more = (*r)->next(rec);
    REQUIRE(more.has_value());
    if (!*more) break;
    got.push_back(text_of(rec.payload));
  }
  CHECK(got == std::vector<std::string>{"first", "largest", "smallest"});
  CHECK((*r)->counters().corrupt == 3);
  CHECK((*r)->counters().resyncs == 0);
}

TEST_CASE("replay pacing saturates instead of overflowing", "[record]") {
  constexpr Nanoseconds kMax = std::numeric_limits<Nanoseconds>::max();
  constexpr Nanoseconds kMin = std::numeric_limits<Nanoseconds>::min();
  CHECK(replay_due_ns(kMin, 0, kMax, 1.0) == kMax);
  CHECK(replay_due_ns(kMax, 0, kMin, 1.0) == kMin);
  CHECK(replay_due_ns(0, kMax, kMax, 0.5) == kMax);
  CHECK(replay_due_ns(0, 10, kMax, 1e-300) == kMax);
}

// A segment written out by hand from docs/file-formats.md ("Recordings"), not by
// RecordWriter: the reader must find these values in these bytes, and the writer must
// produce the same bytes, so a byte-order or layout change cannot pass as a round trip.
TEST_CASE("a segment known byte for byte reads as known records and is written back the same", "[record]") {
  const std::vector<unsigned char> segment = {
      0x46, 0x54, 0x47, 0x52, 0x45, 0x43, 0x0d, 0x0a,  // magic "FTGREC\r\n"
      0x01, 0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00,  // version 1, header 16 bytes, reserved
      // record 1: can_rx, stamp 0x0102030405060708 ns, payload "abc"
      0x46, 0x43, 0x52, 0x31,                          // sync "FCR1"
      0x05, 0x00, 0x00, 0x00,                          // stream 5, flags 0
      0x03, 0x00, 0x00, 0x00,                          // payload 3 bytes
      0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // stamp
      0x61, 0x62, 0x63,                                // "abc"
      0x16, 0x59, 0xd8, 0xec,                          // CRC-32 0xecd85916 (zlib's)
      // record 2: annotation, stamp -2 ns, empty payload
      0x46, 0x43, 0x52, 0x31, 0x64, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xfe, 0xff, 0xff, 0xff, 0xff,
      0xff, 0xff, 0xff,        // stamp -2 (two's complement)
      0xbe, 0x8a, 0x07, 0x89,  // CRC-32 0x89078abe
  };
  constexpr Nanoseconds kStamp1 = 0x0102030405060708LL;
  TempDir hand("known-bytes");
  fs::create_directories(hand.path);
  {
    std::ofstream f(hand.path / "footing-000000000001.frec", std::ios::binary);
    f.write(reinterpret_cast<const char*>(segment.data()), static_cast<std::streamsize>(segment.size()));
  }
  auto reader = RecordReader::open(hand.path);
  REQUIRE(reader.has_value());
  Record rec;
  auto got = (*reader)->next(rec);
  REQUIRE(got.has_value());
  REQUIRE(*got);
  CHECK(rec.stream == StreamId::can_rx);
  CHECK(rec.flags == 0);
  CHECK(rec.stamp_ns == kStamp1);
  CHECK(text_of(rec.payload) == "abc");
  got = (*reader)->next(rec);
  REQUIRE(got.has_value());
  REQUIRE(*got);
  CHECK(rec.stream == StreamId::annotation);
  CHECK(rec.stamp_ns == -2);
  CHECK(rec.payload.empty());
  got = (*reader)->next(rec);
  REQUIRE(got.has_value());
  CHECK_FALSE(*got);
  CHECK((*reader)->counters().records == 2);
  CHECK((*reader)->counters().corrupt == 0);

  TempDir written("known-bytes-written");
  {
    auto w = RecordWriter::open({written.path, 1ULL << 20, 256ULL << 10});
    REQUIRE(w.has_value());
    REQUIRE((*w)->write(StreamId::can_rx, kStamp1, bytes_of("abc")).has_value());
    REQUIRE((*w)->write(StreamId::annotation, -2, {}).has_value());
  }
  std::ifstream in(written.path / "footing-000000000001.frec", std::ios::binary);
  const std::vector<unsigned char> file{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(file == segment);
}
