// Recording of raw sensor streams, as they arrived, and their replay.
//
// A recording is a directory of segment files `footing-<12-digit index>.frec`, each a
// 16-byte header followed by records
//   {sync, stream id, flags, payload length, host stamp ns, payload, CRC-32}
// (docs/file-formats.md, "Recordings", has the byte layout). RecordWriter appends,
// starts a new segment when the current one would pass `segment_bytes`, and keeps the
// whole directory under `max_bytes` by deleting the oldest segments. RecordReader
// iterates the records of every segment in index order, refusing corrupt ones (bad CRC,
// bad sync, impossible length, truncated tail) and bad segment files (not a file, short,
// wrong magic or version) with a named count per segment instead of an error.
//
// Allocation: open() allocates (segment table, read buffer); write() and next() do not.
// Blocking: write() and next() do file I/O, so they belong on a recorder/replay thread,
// fed by an SpscQueue, never on the perception loop. Not thread-safe: one thread each.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/core/time_math.hpp"

namespace footing::platform {

// What a record's payload is. Wire values: never renumber.
enum class StreamId : std::uint16_t {
  scip_bytes = 1,    // bytes read from the Hokuyo, exactly as read(2) returned them
  camera_frame = 2,  // CameraFramePayload header + the frame's bytes as the driver gave them
  gpio_event = 3,    // GpioEventPayload
  tilt_event = 4,    // TiltEventPayload
  can_rx = 5,        // a received CAN frame (candump line text, see candump_log.hpp)
  annotation = 100,  // UTF-8 text: what the recording is, configuration name, markers
};

// Little-endian, packed layouts (docs/file-formats.md) for the structured streams.
struct CameraFramePayloadHeader {  // 16 bytes, then the frame bytes
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  std::uint32_t fourcc = 0;        // V4L2 pixel format ('YUYV', 'MJPG')
  std::uint32_t sequence = 0;      // the driver's frame sequence number
  std::uint32_t bytes_per_line = 0;  // row stride of YUYV/RGB24 data; 0 for MJPEG (or 2*width YUYV)
};
// Which input a GPIO event came from. Wire values (one byte): never renumber; 0 and
// values above e_stop are refused on replay.
enum class GpioLineRole : std::uint8_t { tilt_index = 1, scanner_sync = 2, e_stop = 3 };
struct GpioEventPayload {          // 16 bytes
  GpioLineRole line_role{};        // 0 until set: not a valid role
  std::uint8_t rising = 0;         // 1 rising edge, 0 falling
  std::uint16_t reserved = 0;
  std::uint32_t reserved2 = 0;
  std::int64_t kernel_stamp_ns = 0;
};
struct TiltEventPayload {          // 16 bytes
  float commanded_angle_rad = 0.0F;
  std::uint32_t kind = 0;          // 1 command sent, 2 sweep start, 3 sweep end
  std::int64_t stamp_ns = 0;
};

struct RecordOptions {
  std::filesystem::path dir;
  std::uint64_t max_bytes = 1ULL << 30;       // whole directory, >= 2 * segment_bytes
  std::uint64_t segment_bytes = 64ULL << 20;  // one segment file, >= 64 KiB
};

struct RecordWriterCounters {
  std::uint64_t records = 0;
  std::uint64_t bytes = 0;             // record bytes written (headers included)
  std::uint64_t segments_started = 0;
  std::uint64_t segments_deleted = 0;  // oldest segments removed to honour max_bytes
  std::uint64_t write_errors = 0;      // records lost to a failed write
  std::uint64_t refused = 0;           // records larger than a segment can hold
};

class RecordWriter {
 public:
  static constexpr std::size_t kHeaderBytes = 16;        // segment header
  static constexpr std::size_t kRecordOverhead = 24;     // record header 20 + CRC 4
  static constexpr std::uint32_t kMaxPayload = 16U << 20;  // a reader refuses longer ones

  // Creates `dir` if needed; counts segments already there towards max_bytes and starts
  // a new one after the highest index. Error::invalid_argument for inconsistent sizes,
  // Error::io_error when the directory or file cannot be created.
  static Result<std::unique_ptr<RecordWriter>> open(const RecordOptions& options);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  // Appends one record (one writev). Error::capacity_exceeded: payload longer than
  // kMaxPayload or than a segment can hold (counted in refused). Error::io_error: the
  // write failed (counted; the segment is closed and the next record starts a new one).
  Status write(StreamId stream, Nanoseconds stamp_ns, std::span<const std::byte> payload) noexcept;
  // fdatasync of the current segment.
  Status flush() noexcept;

  [[nodiscard]] RecordWriterCounters counters() const noexcept { return counters_; }
  // Bytes in the directory's segments now (this writer's view).
  [[nodiscard]] std::uint64_t total_bytes() const noexcept { return total_bytes_; }
  [[nodiscard]] std::size_t segment_count() const noexcept { return ring_count_; }

 private:
  struct Segment {
    std::uint64_t index = 0;
    std::uint64_t bytes = 0;
  };
  RecordWriter() = default;
  Status start_segment() noexcept;
  void delete_oldest() noexcept;
  void segment_path(std::uint64_t index, char* out, std::size_t cap) const noexcept;

  RecordOptions options_;
  std::string dir_;
  int fd_ = -1;
  std::vector<Segment> ring_;  // fixed capacity; oldest at ring_head_
  std::size_t ring_head_ = 0;
  std::size_t ring_count_ = 0;
  std::uint64_t next_index_ = 1;
  std::uint64_t total_bytes_ = 0;
  RecordWriterCounters counters_;
};

struct Record {
  StreamId stream = StreamId::annotation;
  std::uint16_t flags = 0;
  Nanoseconds stamp_ns = 0;
  std::span<const std::byte> payload;  // valid until the next call to next()
  std::uint64_t segment = 0;           // index of the segment it came from
};

struct RecordReaderCounters {
  std::uint64_t records = 0;        // good records returned
  std::uint64_t corrupt = 0;        // records refused: crc_mismatch + oversize + bad_stamp
  std::uint64_t crc_mismatch = 0;   // records whose CRC-32 did not match
  std::uint64_t oversize = 0;       // records declaring a payload over kMaxPayload
  std::uint64_t bad_stamp = 0;      // good CRC, stamp outside +-kMaxStampNs (core/time_math.hpp)
  std::uint64_t resyncs = 0;        // times the reader lost the sync word and searched for it
  std::uint64_t skipped_bytes = 0;  // bytes passed over while resynchronising
  std::uint64_t truncated = 0;      // segments that ended inside a record
  std::uint64_t bad_segments = 0;   // files skipped whole: the five below together
  std::uint64_t not_regular = 0;    // a segment's name on a directory or other non-file
  std::uint64_t unreadable = 0;     // open(2) or read(2) of the header failed
  std::uint64_t short_header = 0;   // shorter than the segment header (an empty file too)
  std::uint64_t bad_magic = 0;      // the first 8 bytes are not the magic (random bytes too)
  std::uint64_t bad_version = 0;    // another format version
};

// Why a whole segment file was skipped.
enum class SegmentFault : std::uint8_t {
  none,
  not_regular,
  unreadable,
  short_header,
  bad_magic,
  bad_version
};
[[nodiscard]] std::string_view to_string(SegmentFault f) noexcept;

// One file named like a segment, and what reading it refused (the replay logs these).
struct SegmentReport {
  std::filesystem::path path;
  std::uint64_t index = 0;
  SegmentFault fault = SegmentFault::none;  // not none: skipped whole
  std::uint16_t version = 0;                // as found, for bad_version
  std::uint64_t file_bytes = 0;
  std::uint64_t records = 0;
  std::uint64_t crc_mismatch = 0;
  std::uint64_t oversize = 0;
  std::uint64_t bad_stamp = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t skipped_bytes = 0;
  std::uint64_t truncated = 0;  // 0 or 1: the segment ended inside a record
  // Something was refused in it (a truncated tail alone, what a power cut leaves, is not).
  [[nodiscard]] bool damaged() const noexcept {
    return fault != SegmentFault::none || crc_mismatch != 0 || oversize != 0 || bad_stamp != 0 || resyncs != 0;
  }
};

class RecordReader {
 public:
  // Lists the directory's segments (sorted by index) and checks each one's header, so a
  // bad one is known (segments(), counters()) before the first record. Error::io_error
  // if it is not a readable directory. An empty directory is a recording with no records
  // (the replay refuses it).
  static Result<std::unique_ptr<RecordReader>> open(const std::filesystem::path& dir);
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  // true: `out` holds the next good record. false: end of the recording.
  // Error::io_error only when a read system call fails.
  Result<bool> next(Record& out) noexcept;
  [[nodiscard]] RecordReaderCounters counters() const noexcept { return counters_; }
  // Every file named like a segment, in index order (faulty ones included).
  [[nodiscard]] std::span<const SegmentReport> segments() const noexcept { return reports_; }
  [[nodiscard]] std::size_t segment_count() const noexcept { return reports_.size(); }
  // Segments whose header was good at open().
  [[nodiscard]] std::size_t readable_segment_count() const noexcept;
  // The report of the segment with this index (Record::segment), or null.
  [[nodiscard]] const SegmentReport* segment(std::uint64_t index) const noexcept;

 private:
  RecordReader() = default;
  bool open_next_segment() noexcept;
  // Buffered reads from fd_: fills buf_[pos_..end_).
  bool ensure(std::size_t n) noexcept;
  void count_fault(SegmentReport& r, SegmentFault f) noexcept;

  std::vector<SegmentReport> reports_;
  std::size_t next_segment_ = 0;
  SegmentReport* current_ = nullptr;
  int fd_ = -1;
  bool read_error_ = false;
  std::vector<std::byte> buf_;  // capacity fixed at open
  std::size_t pos_ = 0, end_ = 0;
  RecordReaderCounters counters_;
};

// Replay pacing. speed 1 = recorded timing, 4 = four times faster, 0 = as fast as
// possible. Returns when (in the replaying process's clock) a record stamped
// `stamp_ns` is due, given the first record's stamp and the replay's start time.
// Pure; the replay's *results* do not depend on it, because the pipeline is driven by
// the recorded stamps, not by the time of delivery.
// Saturates instead of overflowing for any stamps.
inline Nanoseconds replay_due_ns(Nanoseconds first_stamp_ns, Nanoseconds start_ns, Nanoseconds stamp_ns,
                                 double speed) noexcept {
  if (!(speed > 0.0)) return start_ns;
  const double offset = static_cast<double>(saturating_sub_ns(stamp_ns, first_stamp_ns)) / speed;
  return saturating_add_ns(start_ns, saturating_ns_from_double(offset));
}

// CRC-32 (IEEE 802.3, the zlib/PNG polynomial) as used in the records.
std::uint32_t record_crc32(std::span<const std::byte> a, std::span<const std::byte> b) noexcept;

}  // namespace footing::platform
