// Bad segment files are counted by name and reason, never skipped silently (issue 18):
// wrong version or magic, empty and 10-byte files, random bytes, a directory in place of
// a segment, a header longer than its file. The inputs are written here.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "footing/platform/record.hpp"
#include "record_test_dir.hpp"

namespace fs = std::filesystem;
using namespace footing;
using namespace footing::platform;
using footing::platform::test::TempDir;

namespace {

fs::path seg(const TempDir& d, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "footing-%012d.frec", index);
  return d.path / name;
}

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string header(std::uint16_t version, std::uint16_t header_bytes = 16) {
  std::string h = "FTGREC\r\n";
  h.push_back(static_cast<char>(version & 0xFF));
  h.push_back(static_cast<char>(version >> 8));
  h.push_back(static_cast<char>(header_bytes & 0xFF));
  h.push_back(static_cast<char>(header_bytes >> 8));
  h.append(4, '\0');
  return h;
}

// A good segment with one annotation record, written by the writer.
void good_segment(const TempDir& d) {
  auto w = RecordWriter::open({d.path, 1 << 20, 64 << 10});
  REQUIRE(w.has_value());
  const std::string note = "good";
  REQUIRE((*w)->write(StreamId::annotation, 1, std::as_bytes(std::span(note.data(), note.size()))));
}

std::vector<std::string> drain(RecordReader& r) {
  std::vector<std::string> got;
  Record rec;
  for (;;) {
    auto more = r.next(rec);
    REQUIRE(more.has_value());
    if (!*more) break;
    got.emplace_back(reinterpret_cast<const char*>(rec.payload.data()), rec.payload.size());
  }
  return got;
}

}  // namespace

TEST_CASE("every kind of bad segment file is counted with its name and reason", "[record][faults]") {
  TempDir d("kinds", TempDir::Start::created);
  good_segment(d);                                        // footing-000000000001.frec
  write(seg(d, 2), header(2));                            // another version
  write(seg(d, 3), "FTGREC\n\n" + std::string(8, '\0'));  // CR/LF mangled magic
  write(seg(d, 4), "");                                   // empty
  write(seg(d, 5), header(1).substr(0, 10));              // 10 bytes
  fs::create_directory(seg(d, 6));                        // a directory in place of a segment
  std::string noise(4096, '\0');
  std::mt19937 rng(7);
  for (char& c : noise) c = static_cast<char>(rng());
  write(seg(d, 7), noise);                 // random bytes
  write(seg(d, 8), header(1, 60000));      // a header longer than the file
  write(d.path / "notes.txt", "ignored");  // not named like a segment: not a segment

  auto r = RecordReader::open(d.path);
  REQUIRE(r.has_value());
  // Known at open, before the first record.
  const RecordReaderCounters c = (*r)->counters();
  CHECK(c.bad_segments == 7);
  CHECK(c.bad_version == 1);
  CHECK(c.bad_magic == 2);
  CHECK(c.short_header == 3);
  CHECK(c.not_regular == 1);
  CHECK((*r)->segment_count() == 8);
  CHECK((*r)->readable_segment_count() == 1);
  const SegmentFault expected[] = {SegmentFault::none,         SegmentFault::bad_version,
                                   SegmentFault::bad_magic,    SegmentFault::short_header,
                                   SegmentFault::short_header, SegmentFault::not_regular,
                                   SegmentFault::bad_magic,    SegmentFault::short_header};
  const auto reports = (*r)->segments();
  REQUIRE(reports.size() == 8);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    INFO("segment " << i + 1);
    CHECK(reports[i].index == i + 1);
    CHECK(reports[i].path == seg(d, static_cast<int>(i + 1)));
    CHECK(reports[i].fault == expected[i]);
    CHECK(reports[i].damaged() == (i != 0));
  }
  CHECK(reports[1].version == 2);
  CHECK(to_string(SegmentFault::bad_version) == "bad_version");

  CHECK(drain(**r) == std::vector<std::string>{"good"});
  CHECK((*r)->counters().bad_segments == 7);  // not counted twice while reading
  CHECK((*r)->counters().records == 1);
  CHECK((*r)->segment(1)->records == 1);
  CHECK((*r)->segment(99) == nullptr);
}

TEST_CASE("record faults are attributed to their segment", "[record][faults]") {
  TempDir d("attrib", TempDir::Start::created);
  {
    auto w = RecordWriter::open({d.path, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    for (int i = 0; i < 3; ++i) {
      const std::string p = "rec-" + std::to_string(i);
      REQUIRE((*w)->write(StreamId::scip_bytes, i, std::as_bytes(std::span(p.data(), p.size()))));
    }
  }
  {
    std::fstream f(seg(d, 1), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(16 + 20);  // first payload byte: CRC mismatch
    f.write("X", 1);
  }
  fs::resize_file(seg(d, 1), fs::file_size(seg(d, 1)) - 2);  // power cut in the last record
  auto r = RecordReader::open(d.path);
  REQUIRE(r.has_value());
  CHECK(drain(**r) == std::vector<std::string>{"rec-1"});
  const SegmentReport* s = (*r)->segment(1);
  REQUIRE(s != nullptr);
  CHECK(s->crc_mismatch == 1);
  CHECK(s->truncated == 1);
  CHECK(s->records == 1);
  CHECK(s->damaged());
  CHECK((*r)->counters().crc_mismatch == 1);
  CHECK((*r)->counters().corrupt == 1);
}

TEST_CASE("a truncated tail alone is not damage; an empty directory has no segments", "[record][faults]") {
  TempDir d("tail", TempDir::Start::created);
  good_segment(d);
  fs::resize_file(seg(d, 1), fs::file_size(seg(d, 1)) - 1);
  auto r = RecordReader::open(d.path);
  REQUIRE(r.has_value());
  CHECK(drain(**r).empty());
  CHECK((*r)->segment(1)->truncated == 1);
  CHECK_FALSE((*r)->segment(1)->damaged());

  TempDir empty("empty", TempDir::Start::created);
  auto e = RecordReader::open(empty.path);
  REQUIRE(e.has_value());
  CHECK((*e)->segment_count() == 0);
  CHECK((*e)->readable_segment_count() == 0);
  CHECK_FALSE(RecordReader::open(empty.path / "missing").has_value());
}
