// The MCAP writer's byte layout, read back with a reader of the test's own
// (mcap_parse.hpp): magic at both ends, record opcodes in the spec's order, the chunk,
// data-section and summary CRCs, message and chunk indexes pointing at their records,
// chunks bounded by chunk_bytes, and every fault counted.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>

#include "footing/foxglove/mcap_writer.hpp"
#include "mcap_parse.hpp"

namespace fg = footing::foxglove;
using fg::McapOp;
using namespace fg::test;

namespace {

fg::ChannelSpec spec(std::string_view topic) {
  return {topic, fg::log_schema(), fg::kJsonMessageEncoding};
}

std::span<const std::byte> bytes_of(std::string_view s) {
  return std::as_bytes(std::span<const char>(s.data(), s.size()));
}

// Writes `n` messages alternating between two channels, stamps 1000 + 10 i.
std::vector<std::byte> sample(std::size_t n, std::size_t chunk_bytes, fg::McapCounters* counters = nullptr) {
  fg::MemorySink sink;
  auto w =
      fg::McapWriter::start(sink, {.chunk_bytes = chunk_bytes, .profile = "", .library = "footing-test"});
  REQUIRE(w);
  auto a = (*w)->add_channel(spec("/a"));
  auto b = (*w)->add_channel(spec("/b"));
  REQUIRE(a);
  REQUIRE(b);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string msg = "{\"i\":" + std::to_string(i) + "}";
    REQUIRE((*w)->write(i % 2 == 0 ? *a : *b, static_cast<footing::Nanoseconds>(1000 + 10 * i), msg));
  }
  REQUIRE((*w)->finish());
  if (counters != nullptr) *counters = (*w)->counters();
  return sink.bytes;
}

}  // namespace

TEST_CASE("an MCAP file starts and ends with the magic and has the spec's record order") {
  const auto file = sample(10, 1 << 20);
  const std::span<const std::byte> f(file);
  REQUIRE(file.size() > 16);
  REQUIRE(std::memcmp(file.data(), fg::kMcapMagic.data(), 8) == 0);
  REQUIRE(std::memcmp(file.data() + file.size() - 8, fg::kMcapMagic.data(), 8) == 0);

  const auto recs = records(f, 8, file.size() - 8);
  std::vector<std::uint8_t> ops;
  for (const auto& r : recs) ops.push_back(r.op);
  // Header, schema (shared), channel a, channel b, one chunk, its two message indexes,
  // DataEnd, summary: schema, 2 channels, statistics, chunk index; 4 summary offsets; footer.
  const std::vector<std::uint8_t> expected = {0x01, 0x03, 0x04, 0x04, 0x06, 0x07, 0x07, 0x0F, 0x03,
                                              0x04, 0x04, 0x0B, 0x08, 0x0E, 0x0E, 0x0E, 0x0E, 0x02};
  CHECK(ops == expected);
  REQUIRE(recs.back().offset + 9 + recs.back().content.size() == file.size() - 8);
  CHECK(str(recs[0].content, 0).empty());            // profile
  CHECK(str(recs[0].content, 4) == "footing-test");  // library
  CHECK(str(recs[1].content, 2) == "foxglove.Log");  // schema name
  CHECK(str(recs[2].content, 4) == "/a");            // channel topic after id, schema id
  CHECK(le(recs[2].content, 2, 2) == 1);             // schema id of channel a
}

TEST_CASE("the chunk's CRC, the data-section CRC and the summary CRC match their bytes") {
  const auto file = sample(25, 1 << 20);
  const std::span<const std::byte> f(file);
  const auto recs = records(f, 8, file.size() - 8);
  const auto chunk = std::find_if(recs.begin(), recs.end(), [](const RawRecord& r) { return r.op == 0x06; });
  REQUIRE(chunk != recs.end());
  const auto& c = chunk->content;
  const auto uncompressed = le(c, 16, 8);
  const auto crc = static_cast<std::uint32_t>(le(c, 24, 4));
  CHECK(str(c, 28).empty());  // no compression
  const auto records_len = le(c, 32, 8);
  REQUIRE(records_len == uncompressed);
  CHECK(crc32(c.subspan(40, records_len)) == crc);
  CHECK(le(c, 0, 8) == 1000);        // message_start_time
  CHECK(le(c, 8, 8) == 1000 + 240);  // message_end_time

  const auto data_end =
      std::find_if(recs.begin(), recs.end(), [](const RawRecord& r) { return r.op == 0x0F; });
  REQUIRE(data_end != recs.end());
  CHECK(le(data_end->content, 0, 4) == crc32(f.subspan(0, data_end->offset)));

  const auto& footer = recs.back();
  REQUIRE(footer.op == 0x02);
  const auto summary_start = le(footer.content, 0, 8);
  const auto summary_offset_start = le(footer.content, 8, 8);
  CHECK(summary_start == data_end->offset + 9 + 4);
  CHECK(summary_offset_start > summary_start);
  const auto summary_crc = le(footer.content, 16, 4);
  CHECK(summary_crc == crc32(f.subspan(summary_start, footer.offset + 9 + 16 - summary_start)));

  SECTION("a flipped byte in a chunk no longer matches its CRC") {
    auto bad = file;
    bad[chunk->offset + 9 + 40 + 5] ^= std::byte{0x01};
    const auto brecs = records(std::span<const std::byte>(bad), 8, bad.size() - 8);
    const auto bc = std::find_if(brecs.begin(), brecs.end(), [](const RawRecord& r) { return r.op == 0x06; });
    CHECK(crc32(bc->content.subspan(40, records_len)) != crc);
  }
}

TEST_CASE("message indexes and the chunk index point at their records") {
  const auto file = sample(40, 256);  // small chunks: several of them
  const std::span<const std::byte> f(file);
  const auto recs = records(f, 8, file.size() - 8);
  std::map<std::size_t, const RawRecord*> at;
  for (const auto& r : recs) at[r.offset] = &r;
  std::size_t chunk_indexes = 0, messages_indexed = 0;
  for (const auto& r : recs) {
    if (r.op != 0x08) continue;
    ++chunk_indexes;
    const auto& ci = r.content;
    const auto chunk_offset = static_cast<std::size_t>(le(ci, 16, 8));
    REQUIRE(at.count(chunk_offset) == 1);
    const RawRecord& chunk = *at[chunk_offset];
    REQUIRE(chunk.op == 0x06);
    CHECK(le(ci, 24, 8) == 9 + chunk.content.size());  // chunk_length
    CHECK(le(ci, 0, 8) == le(chunk.content, 0, 8));
    CHECK(le(ci, 8, 8) == le(chunk.content, 8, 8));
    const auto map_len = static_cast<std::size_t>(le(ci, 32, 4));
    REQUIRE(map_len % 10 == 0);
    const auto chunk_records = chunk.content.subspan(40);
    for (std::size_t e = 0; e < map_len; e += 10) {
      const auto channel = le(ci, 36 + e, 2);
      const auto index_offset = static_cast<std::size_t>(le(ci, 36 + e + 2, 8));
      REQUIRE(at.count(index_offset) == 1);
      const RawRecord& mi = *at[index_offset];
      REQUIRE(mi.op == 0x07);
      CHECK(le(mi.content, 0, 2) == channel);
      const auto entries_len = static_cast<std::size_t>(le(mi.content, 2, 4));
      for (std::size_t k = 0; k < entries_len; k += 16) {
        const auto t = le(mi.content, 6 + k, 8);
        const auto off = static_cast<std::size_t>(le(mi.content, 6 + k + 8, 8));
        // The offset is into the chunk's records: a Message of this channel and time.
        REQUIRE(off + 9 + 22 <= chunk_records.size());
        CHECK(std::to_integer<int>(chunk_records[off]) == 0x05);
        CHECK(le(chunk_records, off + 9, 2) == channel);
        CHECK(le(chunk_records, off + 9 + 6, 8) == t);
        ++messages_indexed;
      }
    }
  }
  CHECK(chunk_indexes > 3);
  CHECK(messages_indexed == 40);
}

TEST_CASE("statistics count messages per channel, and chunks stay within chunk_bytes") {
  fg::McapCounters counters;
  const auto file = sample(101, 512, &counters);
  const auto recs = records(std::span<const std::byte>(file), 8, file.size() - 8);
  const auto stats = std::find_if(recs.begin(), recs.end(), [](const RawRecord& r) { return r.op == 0x0B; });
  REQUIRE(stats != recs.end());
  const auto& s = stats->content;
  CHECK(le(s, 0, 8) == 101);
  CHECK(le(s, 8, 2) == 1);   // one schema, shared
  CHECK(le(s, 10, 4) == 2);  // channels
  CHECK(le(s, 22, 4) == counters.chunks);
  CHECK(le(s, 26, 8) == 1000);
  CHECK(le(s, 34, 8) == 2000);
  CHECK(le(s, 42, 4) == 20);
  CHECK(le(s, 46, 2) == 1);
  CHECK(le(s, 48, 8) == 51);
  CHECK(le(s, 56, 2) == 2);
  CHECK(le(s, 58, 8) == 50);
  CHECK(counters.largest_chunk_bytes <= 512);
  CHECK(counters.chunks >= 101 * 32 / 512);
}

TEST_CASE("message records carry channel, sequence, both times and the data") {
  fg::MemorySink sink;
  auto w = fg::McapWriter::start(sink);
  REQUIRE(w);
  const auto id = (*w)->add_channel(spec("/x"));
  REQUIRE(id);
  REQUIRE((*w)->write(*id, 5, 7, bytes_of("hello")));
  REQUIRE((*w)->write(*id, 6, 8, bytes_of("world")));
  REQUIRE((*w)->finish());
  const std::span<const std::byte> f(sink.bytes);
  const auto recs = records(f, 8, f.size() - 8);
  const auto chunk = std::find_if(recs.begin(), recs.end(), [](const RawRecord& r) { return r.op == 0x06; });
  REQUIRE(chunk != recs.end());
  const auto msgs = records(chunk->content, 40, chunk->content.size());
  REQUIRE(msgs.size() == 2);
  CHECK(msgs[1].op == 0x05);
  CHECK(le(msgs[1].content, 0, 2) == *id);
  CHECK(le(msgs[1].content, 2, 4) == 1);  // sequence per channel
  CHECK(le(msgs[1].content, 6, 8) == 6);
  CHECK(le(msgs[1].content, 14, 8) == 8);
  CHECK(std::memcmp(msgs[1].content.data() + 22, "world", 5) == 0);
}

TEST_CASE("refusals and sink failures are counted, never silent") {
  fg::MemorySink sink;
  auto w = fg::McapWriter::start(sink);
  REQUIRE(w);
  const auto id = (*w)->add_channel(spec("/x"));
  REQUIRE(id);
  CHECK_FALSE((*w)->write(9, 1, "{}"));     // unknown channel
  CHECK_FALSE((*w)->write(*id, -1, "{}"));  // negative stamp
  CHECK((*w)->counters().refused == 2);
  REQUIRE((*w)->finish());
  CHECK_FALSE((*w)->write(*id, 1, "{}"));  // after finish
  CHECK((*w)->counters().refused == 3);
  CHECK((*w)->finish());  // idempotent

  struct FailingSink final : fg::ByteSink {
    bool broken = false;
    footing::Status write(std::span<const std::byte>) noexcept override {
      if (broken) return std::unexpected(footing::Error::io_error);
      return {};
    }
  } failing;
  auto w2 = fg::McapWriter::start(failing, {.chunk_bytes = 64, .profile = "", .library = "x"});
  REQUIRE(w2);
  auto id2 = (*w2)->add_channel(spec("/y"));
  REQUIRE(id2);
  failing.broken = true;  // the disk fills up: the next chunk cannot be written
  bool failed = false;
  for (int i = 0; i < 20 && !failed; ++i) failed = !(*w2)->write(*id2, i, "{\"some\":\"message text\"}");
  CHECK(failed);
  CHECK((*w2)->counters().write_errors == 1);
  CHECK_FALSE((*w2)->finish());
}

TEST_CASE("a file cut anywhere keeps every chunk written before the cut") {
  const auto file = sample(30, 200);
  const std::span<const std::byte> f(file);
  const auto recs = records(f, 8, file.size() - 8);
  std::vector<std::size_t> chunk_ends;
  for (const auto& r : recs) {
    if (r.op == 0x06) chunk_ends.push_back(r.offset + 9 + r.content.size());
  }
  REQUIRE(chunk_ends.size() > 2);
  // Cut at every position: the records before the cut are whole and the chunks among
  // them still match their CRCs (what a streaming reader recovers after a crash).
  for (std::size_t cut = 8; cut < file.size(); cut += 7) {
    const auto kept = records(f, 8, cut);
    const std::size_t whole = static_cast<std::size_t>(
        std::count_if(chunk_ends.begin(), chunk_ends.end(), [&](std::size_t e) { return e <= cut; }));
    std::size_t chunks = 0;
    for (const auto& r : kept) {
      if (r.op != 0x06) continue;
      ++chunks;
      const auto len = le(r.content, 32, 8);
      CHECK(crc32(r.content.subspan(40, len)) == le(r.content, 24, 4));
    }
    CHECK(chunks == whole);
  }
}
