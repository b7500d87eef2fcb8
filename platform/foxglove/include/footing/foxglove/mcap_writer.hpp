// A streaming MCAP writer (MCAP format version 0, the one Foxglove, the mcap CLI and
// @mcap/core read): chunked, indexed, with a summary section, so a viewer seeks without
// reading the whole file. Byte layout: docs/file-formats.md, "MCAP".
//
//   magic, Header, [Schema, Channel]... , Chunk, MessageIndex..., Chunk, ..., DataEnd,
//   summary: Schema..., Channel..., Statistics, ChunkIndex...; SummaryOffset...; Footer, magic
//
// Messages collect in one chunk buffer (uncompressed: compression "") until the next
// would pass `chunk_bytes`; the chunk and its message indexes are then written with
// their CRC and the buffer is reused. Memory is the chunk buffer plus, per chunk
// written, one chunk index entry (~60 bytes + 10 per channel) kept for the summary:
// it does not grow with the messages. A process that dies mid-recording leaves every
// chunk already written readable by a streaming reader (the file then lacks DataEnd,
// summary and footer; readers report the truncation).
//
// Stamps: MCAP's log_time/publish_time are unsigned nanoseconds; Footing's monotonic
// stamps are written as they are (a negative stamp is refused: Error::invalid_argument).
// Not thread-safe: one writer thread.
#pragma once

#include <array>
#include <boost/crc.hpp>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/foxglove/schemas.hpp"

namespace footing::foxglove {

// Where the bytes go. write() either takes all of `bytes` or returns an error.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual Status write(std::span<const std::byte> bytes) noexcept = 0;
};

// A file, written with write(2) (a finished chunk is in the kernel's hands at once).
class FileSink final : public ByteSink {
 public:
  // Error::io_error when the file cannot be created (truncates an existing one).
  static Result<std::unique_ptr<FileSink>> create(const std::filesystem::path& path);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  Status write(std::span<const std::byte> bytes) noexcept override;
  Status close() noexcept;  // fdatasync + close; idempotent

 private:
  explicit FileSink(int fd) noexcept : fd_(fd) {}
  int fd_ = -1;
};

// Bytes in memory (tests, and a viewer that wants a whole file in a buffer).
class MemorySink final : public ByteSink {
 public:
  Status write(std::span<const std::byte> bytes) noexcept override;
  std::vector<std::byte> bytes;
};

// MCAP record opcodes (the spec's numbers).
enum class McapOp : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  statistics = 0x0B,
  summary_offset = 0x0E,
  data_end = 0x0F,
};
inline constexpr std::array<std::uint8_t, 8> kMcapMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

struct McapWriterOptions {
  std::size_t chunk_bytes = 1U << 20;  // a chunk is written when the next message would pass this
  std::string profile;                 // the Header's profile ("": none of ros1/ros2)
  std::string library = "footing";     // the Header's library
};

struct McapCounters {
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t bytes = 0;              // written to the sink
  std::uint64_t refused = 0;            // write() calls refused (unknown channel, negative stamp, finished)
  std::uint64_t write_errors = 0;       // the sink failed (the writer stops: every later call is refused)
  std::size_t largest_chunk_bytes = 0;  // uncompressed records of the largest chunk
};

class McapWriter {
 public:
  // Writes the magic and the Header at once. Error::io_error when the sink refuses it.
  static Result<std::unique_ptr<McapWriter>> start(ByteSink& sink, McapWriterOptions options = {});
  ~McapWriter() = default;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Declares a channel (its schema once per distinct name+encoding+text): writes the
  // Schema and Channel records into the data section (closing the open chunk first).
  // Returns the channel id (1, 2, ...). Allocates.
  Result<std::uint16_t> add_channel(const ChannelSpec& spec);

  // One message. Error::invalid_argument: unknown channel or negative stamp (counted in
  // refused); Error::io_error: the sink failed now or before.
  Status write(std::uint16_t channel_id, Nanoseconds log_time_ns, Nanoseconds publish_time_ns,
               std::span<const std::byte> data) noexcept;
  Status write(std::uint16_t channel_id, Nanoseconds log_time_ns, std::string_view json) noexcept {
    return write(channel_id, log_time_ns, log_time_ns,
                 std::as_bytes(std::span<const char>(json.data(), json.size())));
  }

  // Writes the open chunk, DataEnd, the summary and the footer. Idempotent; after it
  // every write is refused.
  Status finish();

  [[nodiscard]] const McapCounters& counters() const noexcept { return counters_; }
  // Messages written per channel id (index 0 unused).
  [[nodiscard]] std::span<const std::uint64_t> channel_message_counts() const noexcept {
    return per_channel_;
  }

 private:
  struct SchemaRecord {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRecord {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
  };
  struct ChunkIndexRecord {
    std::uint64_t start_ns, end_ns, chunk_offset, chunk_length, index_length, records_bytes;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
  };
  struct IndexEntry {
    std::uint64_t log_time_ns, offset;
  };

  McapWriter(ByteSink& sink, McapWriterOptions options);
  Status emit(std::span<const std::byte> bytes) noexcept;
  Status emit_record(McapOp op, const std::vector<std::byte>& content) noexcept;
  Status flush_chunk() noexcept;
  Status fail() noexcept;

  ByteSink& sink_;
  McapWriterOptions options_;
  std::uint64_t position_ = 0;
  bool in_summary_ = false, finished_ = false, failed_ = false;
  boost::crc_32_type data_crc_, summary_crc_;

  std::vector<SchemaRecord> schemas_;
  std::vector<ChannelRecord> channels_;
  std::vector<std::uint64_t> per_channel_{0};

  // The open chunk.
  std::vector<std::byte> chunk_;                // its records (Message records)
  std::vector<std::vector<IndexEntry>> index_;  // by channel id
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<std::byte> scratch_;  // one record's content (chunk, index, summary)

  std::vector<ChunkIndexRecord> chunk_indexes_;
  std::uint64_t message_start_ns_ = 0, message_end_ns_ = 0;
  McapCounters counters_;
};

}  // namespace footing::foxglove
