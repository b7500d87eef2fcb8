#include "footing/platform/record.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <boost/crc.hpp>
#include <boost/endian/conversion.hpp>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace footing::platform {

namespace fs = std::filesystem;

namespace {

constexpr std::byte kMagic[8] = {std::byte{'F'}, std::byte{'T'}, std::byte{'G'}, std::byte{'R'},
                                 std::byte{'E'}, std::byte{'C'}, std::byte{'\r'}, std::byte{'\n'}};
constexpr std::uint16_t kVersion = 1;
constexpr std::uint32_t kSync = 0x31524346U;  // bytes "FCR1" in file order
constexpr std::size_t kRecordHeader = 20;
constexpr std::size_t kReadChunk = 64 * 1024;

// The headers' fields are little-endian at any offset (docs/file-formats.md): Boost.Endian
// stores and loads them with an explicit byte order and no alignment requirement.
unsigned char* raw(std::byte* p) noexcept {
  return reinterpret_cast<unsigned char*>(p);
}
const unsigned char* raw(const std::byte* p) noexcept {
  return reinterpret_cast<const unsigned char*>(p);
}
void put_u16(std::byte* p, std::uint16_t v) noexcept {
  boost::endian::store_little_u16(raw(p), v);
}
void put_u32(std::byte* p, std::uint32_t v) noexcept {
  boost::endian::store_little_u32(raw(p), v);
}
void put_u64(std::byte* p, std::uint64_t v) noexcept {
  boost::endian::store_little_u64(raw(p), v);
}
std::uint16_t get_u16(const std::byte* p) noexcept {
  return boost::endian::load_little_u16(raw(p));
}
std::uint32_t get_u32(const std::byte* p) noexcept {
  return boost::endian::load_little_u32(raw(p));
}
std::uint64_t get_u64(const std::byte* p) noexcept {
  return boost::endian::load_little_u64(raw(p));
}

// "footing-000000000042.frec" -> 42; 0 when the name is not a segment's.
std::uint64_t segment_index(const std::string& name) {
  constexpr std::string_view prefix = "footing-", suffix = ".frec";
  if (name.size() != prefix.size() + 12 + suffix.size()) return 0;
  if (name.compare(0, prefix.size(), prefix) != 0 || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return 0;
  std::uint64_t v = 0;
  const char* b = name.data() + prefix.size();
  const auto r = std::from_chars(b, b + 12, v);
  return (r.ec == std::errc{} && r.ptr == b + 12) ? v : 0;
}

// The structured payloads (record.hpp) are memcpy'd between the structs and the records,
// so the structs' memory is the file's layout: 16 bytes without padding, little-endian.
// Every target (x86_64, aarch64, armhf) is little-endian; a big-endian one would need
// boost::endian buffer types in those structs, and stops here instead of misreading.
static_assert(std::endian::native == std::endian::little, "record payload structs are little-endian");
static_assert(sizeof(CameraFramePayloadHeader) == 16 && sizeof(GpioEventPayload) == 16 &&
              sizeof(TiltEventPayload) == 16);

}  // namespace

std::uint32_t record_crc32(std::span<const std::byte> a, std::span<const std::byte> b) noexcept {
  boost::crc_32_type crc;
  crc.process_bytes(a.data(), a.size());
  crc.process_bytes(b.data(), b.size());
  return crc.checksum();
}

// ---------------------------------------------------------------- writer

Result<std::unique_ptr<RecordWriter>> RecordWriter::open(const RecordOptions& options) {
  if (options.dir.empty() || options.segment_bytes < (64U << 10) || options.max_bytes < 2 * options.segment_bytes) {
    return fail(Error::invalid_argument);
  }
  std::error_code ec;
  fs::create_directories(options.dir, ec);
  if (ec || !fs::is_directory(options.dir, ec)) return fail(Error::io_error);

  std::unique_ptr<RecordWriter> w(new RecordWriter());
  w->options_ = options;
  w->dir_ = options.dir.string();
  std::vector<Segment> existing;
  for (const auto& entry : fs::directory_iterator(options.dir, ec)) {
    const std::uint64_t index = segment_index(entry.path().filename().string());
    if (index == 0 || !entry.is_regular_file(ec)) continue;
    existing.push_back({index, static_cast<std::uint64_t>(entry.file_size(ec))});
  }
  if (ec) return fail(Error::io_error);
  std::sort(existing.begin(), existing.end(), [](const Segment& a, const Segment& b) { return a.index < b.index; });
  // Two consecutive closed segments always hold more than segment_bytes, so this bounds
  // the number of segments that fit under max_bytes, plus slack for failed writes.
  const std::size_t capacity =
      existing.size() + static_cast<std::size_t>(2 * (options.max_bytes / options.segment_bytes)) + 4;
  w->ring_.resize(capacity);
  for (const Segment& s : existing) {
    w->ring_[w->ring_count_++] = s;
    w->total_bytes_ += s.bytes;
    w->next_index_ = s.index + 1;
  }
  while (w->total_bytes_ > options.max_bytes && w->ring_count_ > 0) w->delete_oldest();
  return w;
}

RecordWriter::~RecordWriter() {
  if (fd_ >= 0) {
    ::fdatasync(fd_);
    ::close(fd_);
  }
}

void RecordWriter::segment_path(std::uint64_t index, char* out, std::size_t cap) const noexcept {
  std::snprintf(out, cap, "%s/footing-%012llu.frec", dir_.c_str(), static_cast<unsigned long long>(index));
}

void RecordWriter::delete_oldest() noexcept {
  if (ring_count_ == 0) return;
  const Segment& s = ring_[ring_head_];
  char path[4096];
  segment_path(s.index, path, sizeof path);
  ::unlink(path);
  total_bytes_ -= std::min(total_bytes_, s.bytes);
  ring_head_ = (ring_head_ + 1) % ring_.size();
  --ring_count_;
  ++counters_.segments_deleted;
}

Status RecordWriter::start_segment() noexcept {
  if (fd_ >= 0) {
    ::fdatasync(fd_);
    ::close(fd_);
    fd_ = -1;
  }
  if (ring_count_ == ring_.size()) delete_oldest();
  while (ring_count_ > 0 && total_bytes_ + kHeaderBytes > options_.max_bytes) delete_oldest();
  char path[4096];
  segment_path(next_index_, path, sizeof path);
  fd_ = ::open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0640);
  if (fd_ < 0) return fail(Error::io_error);
  std::byte header[kHeaderBytes]{};
  std::memcpy(header, kMagic, sizeof kMagic);
  put_u16(header + 8, kVersion);
  put_u16(header + 10, static_cast<std::uint16_t>(kHeaderBytes));
  if (::write(fd_, header, sizeof header) != static_cast<ssize_t>(sizeof header)) {
    ::close(fd_);
    fd_ = -1;
    ::unlink(path);
    return fail(Error::io_error);
  }
  ring_[(ring_head_ + ring_count_) % ring_.size()] = {next_index_, kHeaderBytes};
  ++ring_count_;
  ++next_index_;
  total_bytes_ += kHeaderBytes;
  ++counters_.segments_started;
  return ok();
}

Status RecordWriter::write(StreamId stream, Nanoseconds stamp_ns, std::span<const std::byte> payload) noexcept {
  const std::uint64_t n = kRecordOverhead + payload.size();
  if (payload.size() > kMaxPayload || kHeaderBytes + n > options_.segment_bytes) {
    ++counters_.refused;
    return fail(Error::capacity_exceeded);
  }
  Segment* current = ring_count_ > 0 ? &ring_[(ring_head_ + ring_count_ - 1) % ring_.size()] : nullptr;
  if (fd_ < 0 || current == nullptr || current->bytes + n > options_.segment_bytes) {
    if (auto s = start_segment(); !s) {
      ++counters_.write_errors;
      return s;
    }
    current = &ring_[(ring_head_ + ring_count_ - 1) % ring_.size()];
  }
  // The current segment is the newest, so deleting the oldest never removes it.
  while (ring_count_ > 1 && total_bytes_ + n > options_.max_bytes) delete_oldest();

  std::byte header[kRecordHeader];
  put_u32(header, kSync);
  put_u16(header + 4, static_cast<std::uint16_t>(stream));
  put_u16(header + 6, 0);
  put_u32(header + 8, static_cast<std::uint32_t>(payload.size()));
  put_u64(header + 12, static_cast<std::uint64_t>(stamp_ns));
  std::byte crc[4];
  put_u32(crc, record_crc32(std::span<const std::byte>(header + 4, kRecordHeader - 4), payload));
  iovec iov[3] = {{header, sizeof header}, {const_cast<std::byte*>(payload.data()), payload.size()}, {crc, sizeof crc}};
  const ssize_t r = ::writev(fd_, iov, 3);
  if (r != static_cast<ssize_t>(n)) {
    ++counters_.write_errors;
    // A partial record is a truncated tail the reader skips; start afresh next time.
    if (r > 0) {
      current->bytes += static_cast<std::uint64_t>(r);
      total_bytes_ += static_cast<std::uint64_t>(r);
    }
    ::close(fd_);
    fd_ = -1;
    return fail(Error::io_error);
  }
  current->bytes += n;
  total_bytes_ += n;
  ++counters_.records;
  counters_.bytes += n;
  return ok();
}

Status RecordWriter::flush() noexcept {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0) return fail(Error::io_error);
  return ok();
}

// ---------------------------------------------------------------- reader

std::string_view to_string(SegmentFault f) noexcept {
  switch (f) {
    case SegmentFault::none: return "none";
    case SegmentFault::not_regular: return "not_regular";
    case SegmentFault::unreadable: return "unreadable";
    case SegmentFault::short_header: return "short_header";
    case SegmentFault::bad_magic: return "bad_magic";
    case SegmentFault::bad_version: return "bad_version";
  }
  return "unknown";
}

namespace {

// Classifies a segment's header as it is on disk: the fault, or none.
SegmentFault check_header(const fs::path& path, std::uint64_t file_bytes, std::uint16_t& version) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return SegmentFault::unreadable;
  std::byte h[RecordWriter::kHeaderBytes];
  std::size_t got = 0;
  while (got < sizeof h) {
    const ssize_t n = ::read(fd, h + got, sizeof h - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      return n < 0 ? SegmentFault::unreadable : SegmentFault::short_header;
    }
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (std::memcmp(h, kMagic, sizeof kMagic) != 0) return SegmentFault::bad_magic;
  version = get_u16(h + 8);
  if (version != kVersion) return SegmentFault::bad_version;
  if (get_u16(h + 10) > file_bytes) return SegmentFault::short_header;  // a longer header that is not there
  return SegmentFault::none;
}

}  // namespace

void RecordReader::count_fault(SegmentReport& r, SegmentFault f) noexcept {
  r.fault = f;
  ++counters_.bad_segments;
  switch (f) {
    case SegmentFault::not_regular: ++counters_.not_regular; break;
    case SegmentFault::unreadable: ++counters_.unreadable; break;
    case SegmentFault::short_header: ++counters_.short_header; break;
    case SegmentFault::bad_magic: ++counters_.bad_magic; break;
    case SegmentFault::bad_version: ++counters_.bad_version; break;
    case SegmentFault::none: break;
  }
}

Result<std::unique_ptr<RecordReader>> RecordReader::open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return fail(Error::io_error);
  std::unique_ptr<RecordReader> r(new RecordReader());
  std::uint64_t largest = 0;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::uint64_t index = segment_index(entry.path().filename().string());
    if (index == 0) continue;
    SegmentReport rep;
    rep.path = entry.path();
    rep.index = index;
    std::error_code fec;
    if (entry.is_regular_file(fec)) {
      rep.file_bytes = entry.file_size(fec);
      if (fec) rep.file_bytes = 0;
      largest = std::max(largest, rep.file_bytes);
    } else {
      rep.fault = SegmentFault::not_regular;
    }
    r->reports_.push_back(std::move(rep));
  }
  if (ec) return fail(Error::io_error);
  std::sort(r->reports_.begin(), r->reports_.end(),
            [](const SegmentReport& a, const SegmentReport& b) { return a.index < b.index; });
  for (SegmentReport& rep : r->reports_) {
    const SegmentFault f =
        rep.fault != SegmentFault::none ? rep.fault : check_header(rep.path, rep.file_bytes, rep.version);
    if (f != SegmentFault::none) r->count_fault(rep, f);
  }
  // The buffer holds the largest possible record contiguously, plus a read chunk.
  const std::uint64_t record_max = std::min<std::uint64_t>(largest, RecordWriter::kMaxPayload + RecordWriter::kRecordOverhead);
  r->buf_.resize(static_cast<std::size_t>(record_max) + kReadChunk);
  return r;
}

RecordReader::~RecordReader() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t RecordReader::readable_segment_count() const noexcept {
  return static_cast<std::size_t>(std::count_if(reports_.begin(), reports_.end(), [](const SegmentReport& r) {
    return r.fault == SegmentFault::none;
  }));
}

const SegmentReport* RecordReader::segment(std::uint64_t index) const noexcept {
  for (const SegmentReport& r : reports_) {
    if (r.index == index) return &r;
  }
  return nullptr;
}

bool RecordReader::ensure(std::size_t n) noexcept {
  if (end_ - pos_ >= n) return true;
  if (n > buf_.size()) return false;
  if (pos_ + n > buf_.size()) {
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    end_ -= pos_;
    pos_ = 0;
  }
  while (end_ - pos_ < n) {
    const ssize_t got = ::read(fd_, buf_.data() + end_, buf_.size() - end_);
    if (got < 0) {
      if (errno == EINTR) continue;
      read_error_ = true;
      return false;
    }
    if (got == 0) return false;
    end_ += static_cast<std::size_t>(got);
  }
  return true;
}

bool RecordReader::open_next_segment() noexcept {
  while (next_segment_ < reports_.size()) {
    SegmentReport& rep = reports_[next_segment_++];
    if (rep.fault != SegmentFault::none) continue;  // refused at open(), counted there
    fd_ = ::open(rep.path.c_str(), O_RDONLY | O_CLOEXEC);
    pos_ = end_ = 0;
    if (fd_ < 0) {
      count_fault(rep, SegmentFault::unreadable);
      continue;
    }
    // Checked again: the file may have changed since open().
    SegmentFault f = SegmentFault::none;
    if (!ensure(RecordWriter::kHeaderBytes)) {
      f = read_error_ ? SegmentFault::unreadable : SegmentFault::short_header;
    } else if (std::memcmp(buf_.data() + pos_, kMagic, sizeof kMagic) != 0) {
      f = SegmentFault::bad_magic;
    } else if (get_u16(buf_.data() + pos_ + 8) != kVersion) {
      f = SegmentFault::bad_version;
    } else {
      // A longer header (a later minor revision) is skipped, but it must be there:
      // otherwise pos_ would pass end_.
      const std::size_t header =
          std::max<std::size_t>(get_u16(buf_.data() + pos_ + 10), RecordWriter::kHeaderBytes);
      if (!ensure(header)) {
        f = read_error_ ? SegmentFault::unreadable : SegmentFault::short_header;
      } else {
        pos_ += header;
      }
    }
    if (f != SegmentFault::none) {
      count_fault(rep, f);
      ::close(fd_);
      fd_ = -1;
      continue;
    }
    current_ = &rep;
    return true;
  }
  return false;
}

Result<bool> RecordReader::next(Record& out) noexcept {
  for (;;) {
    if (read_error_) return fail(Error::io_error);
    if (fd_ < 0 && !open_next_segment()) return false;
    SegmentReport& seg = *current_;
    if (!ensure(kRecordHeader)) {
      if (read_error_) return fail(Error::io_error);
      if (end_ > pos_) {
        ++counters_.truncated;
        ++seg.truncated;
      }
      ::close(fd_);
      fd_ = -1;
      continue;
    }
    const std::byte* h = buf_.data() + pos_;
    if (get_u32(h) != kSync) {
      // Lost sync: search forward, byte by byte, for the next sync word.
      ++counters_.resyncs;
      ++seg.resyncs;
      bool found = false;
      while (ensure(4)) {
        if (get_u32(buf_.data() + pos_) == kSync) {
          found = true;
          break;
        }
        ++pos_;
        ++counters_.skipped_bytes;
        ++seg.skipped_bytes;
      }
      if (!found) {
        counters_.skipped_bytes += end_ - pos_;
        seg.skipped_bytes += end_ - pos_;
        if (read_error_) return fail(Error::io_error);
        ::close(fd_);
        fd_ = -1;
      }
      continue;
    }
    const std::uint32_t len = get_u32(h + 8);
    if (len > RecordWriter::kMaxPayload) {
      ++counters_.corrupt;
      ++counters_.oversize;
      ++seg.oversize;
      ++pos_;  // the next pass resynchronises
      continue;
    }
    const std::size_t total = kRecordHeader + len + 4;
    if (!ensure(total)) {
      if (read_error_) return fail(Error::io_error);
      ++counters_.truncated;
      ++seg.truncated;
      ::close(fd_);
      fd_ = -1;
      continue;
    }
    h = buf_.data() + pos_;
    const std::span<const std::byte> payload(h + kRecordHeader, len);
    const std::uint32_t stored = get_u32(h + kRecordHeader + len);
    if (record_crc32(std::span<const std::byte>(h + 4, kRecordHeader - 4), payload) != stored) {
      ++counters_.corrupt;
      ++counters_.crc_mismatch;
      ++seg.crc_mismatch;
      pos_ += total;  // trust the length once; a wrong one shows up as lost sync next
      continue;
    }
    const auto stamp_ns = static_cast<Nanoseconds>(get_u64(h + 12));
    if (!stamp_in_range(stamp_ns)) {
      // A good CRC over an impossible stamp (a writer bug or a crafted file): the replay
      // adds periods to stamps, so it gets none outside +-kMaxStampNs (core/time_math.hpp).
      ++counters_.corrupt;
      ++counters_.bad_stamp;
      ++seg.bad_stamp;
      pos_ += total;
      continue;
    }
    out.stream = static_cast<StreamId>(get_u16(h + 4));
    out.flags = get_u16(h + 6);
    out.stamp_ns = stamp_ns;
    out.payload = payload;
    out.segment = seg.index;
    pos_ += total;
    ++counters_.records;
    ++seg.records;
    return true;
  }
}

}  // namespace footing::platform
