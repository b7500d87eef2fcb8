// The MCAP writer: records are built little-endian into a byte vector and handed to the
// sink; the running CRCs (data section, summary section) see every byte as it goes out.
#include "footing/foxglove/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace footing::foxglove {
namespace {

void put_u8(std::vector<std::byte>& b, std::uint8_t v) {
  b.push_back(static_cast<std::byte>(v));
}
template <typename T>
void put_le(std::vector<std::byte>& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    b.push_back(static_cast<std::byte>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}
void put_bytes(std::vector<std::byte>& b, std::span<const std::byte> s) {
  b.insert(b.end(), s.begin(), s.end());
}
void put_string(std::vector<std::byte>& b, std::string_view s) {  // u32 length + bytes
  put_le<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  put_bytes(b, std::as_bytes(std::span<const char>(s.data(), s.size())));
}

}  // namespace

// ---- sinks ----------------------------------------------------------------------------

Result<std::unique_ptr<FileSink>> FileSink::create(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return std::unexpected(Error::io_error);
  return std::unique_ptr<FileSink>(new FileSink(fd));
}

FileSink::~FileSink() {
  (void)close();
}

Status FileSink::write(std::span<const std::byte> bytes) noexcept {
  if (fd_ < 0) return std::unexpected(Error::io_error);
  const std::byte* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::unexpected(Error::io_error);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return {};
}

Status FileSink::close() noexcept {
  if (fd_ < 0) return {};
  const bool synced = ::fdatasync(fd_) == 0;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  if (!synced || !closed) return std::unexpected(Error::io_error);
  return {};
}

Status MemorySink::write(std::span<const std::byte> b) noexcept {
  try {
    bytes.insert(bytes.end(), b.begin(), b.end());
  } catch (...) {
    return std::unexpected(Error::capacity_exceeded);
  }
  return {};
}

// ---- writer ---------------------------------------------------------------------------

McapWriter::McapWriter(ByteSink& sink, McapWriterOptions options)
    : sink_(sink), options_(std::move(options)) {
  chunk_.reserve(options_.chunk_bytes + 64);
  index_.resize(1);
}

Result<std::unique_ptr<McapWriter>> McapWriter::start(ByteSink& sink, McapWriterOptions options) {
  std::unique_ptr<McapWriter> w(new McapWriter(sink, std::move(options)));
  if (auto s = w->emit(std::as_bytes(std::span(kMcapMagic))); !s) return std::unexpected(s.error());
  std::vector<std::byte> header;
  put_string(header, w->options_.profile);
  put_string(header, w->options_.library);
  if (auto s = w->emit_record(McapOp::header, header); !s) return std::unexpected(s.error());
  return w;
}

Status McapWriter::fail() noexcept {
  failed_ = true;
  ++counters_.write_errors;
  return std::unexpected(Error::io_error);
}

Status McapWriter::emit(std::span<const std::byte> bytes) noexcept {
  if (failed_) return std::unexpected(Error::io_error);
  if (auto s = sink_.write(bytes); !s) return fail();
  (in_summary_ ? summary_crc_ : data_crc_).process_bytes(bytes.data(), bytes.size());
  position_ += bytes.size();
  counters_.bytes += bytes.size();
  return {};
}

Status McapWriter::emit_record(McapOp op, const std::vector<std::byte>& content) noexcept {
  std::array<std::byte, 9> head{};
  head[0] = static_cast<std::byte>(op);
  const std::uint64_t len = content.size();
  for (std::size_t i = 0; i < 8; ++i) head[1 + i] = static_cast<std::byte>((len >> (8 * i)) & 0xFF);
  if (auto s = emit(head); !s) return s;
  return emit(content);
}

Result<std::uint16_t> McapWriter::add_channel(const ChannelSpec& spec) {
  if (finished_ || failed_) return std::unexpected(failed_ ? Error::io_error : Error::invalid_argument);
  if (channels_.size() >= 0xFFFE) return std::unexpected(Error::capacity_exceeded);
  // Schema and Channel records go in the data section before any message of theirs;
  // outside chunks, so a chunk holds only messages.
  if (auto s = flush_chunk(); !s) return std::unexpected(s.error());
  const auto found = std::find_if(schemas_.begin(), schemas_.end(), [&](const SchemaRecord& r) {
    return r.name == spec.schema.name && r.encoding == spec.schema.encoding && r.data == spec.schema.data;
  });
  std::uint16_t schema_id = 0;
  if (found != schemas_.end()) {
    schema_id = found->id;
  } else {
    schema_id = static_cast<std::uint16_t>(schemas_.size() + 1);
    schemas_.push_back({schema_id, std::string(spec.schema.name), std::string(spec.schema.encoding),
                        std::string(spec.schema.data)});
    std::vector<std::byte> c;
    put_le<std::uint16_t>(c, schema_id);
    put_string(c, spec.schema.name);
    put_string(c, spec.schema.encoding);
    put_string(c, spec.schema.data);  // Bytes: u32 length + bytes, as a String
    if (auto s = emit_record(McapOp::schema, c); !s) return std::unexpected(s.error());
  }
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, std::string(spec.topic), std::string(spec.message_encoding)});
  per_channel_.push_back(0);
  index_.emplace_back();
  std::vector<std::byte> c;
  put_le<std::uint16_t>(c, id);
  put_le<std::uint16_t>(c, schema_id);
  put_string(c, spec.topic);
  put_string(c, spec.message_encoding);
  put_le<std::uint32_t>(c, 0);  // metadata: an empty map
  if (auto s = emit_record(McapOp::channel, c); !s) return std::unexpected(s.error());
  return id;
}

Status McapWriter::write(std::uint16_t channel_id, Nanoseconds log_time_ns, Nanoseconds publish_time_ns,
                         std::span<const std::byte> data) noexcept {
  if (failed_) {
    ++counters_.refused;
    return std::unexpected(Error::io_error);
  }
  if (finished_ || channel_id == 0 || channel_id > channels_.size() || log_time_ns < 0 ||
      publish_time_ns < 0) {
    ++counters_.refused;
    return std::unexpected(Error::invalid_argument);
  }
  constexpr std::size_t kMessageHead = 1 + 8 + 2 + 4 + 8 + 8;
  if (!chunk_.empty() && chunk_.size() + kMessageHead + data.size() > options_.chunk_bytes) {
    if (auto s = flush_chunk(); !s) return s;
  }
  const auto t = static_cast<std::uint64_t>(log_time_ns);
  try {
    index_[channel_id].push_back({t, chunk_.size()});
    put_u8(chunk_, static_cast<std::uint8_t>(McapOp::message));
    put_le<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
    put_le<std::uint16_t>(chunk_, channel_id);
    put_le<std::uint32_t>(chunk_, static_cast<std::uint32_t>(per_channel_[channel_id]));  // sequence
    put_le<std::uint64_t>(chunk_, t);
    put_le<std::uint64_t>(chunk_, static_cast<std::uint64_t>(publish_time_ns));
    put_bytes(chunk_, data);
  } catch (...) {
    ++counters_.refused;
    return std::unexpected(Error::capacity_exceeded);
  }
  if (counters_.messages == 0 || t < message_start_ns_) message_start_ns_ = t;
  if (counters_.messages == 0 || t > message_end_ns_) message_end_ns_ = t;
  const bool first_in_chunk = chunk_.size() == kMessageHead + data.size();
  if (first_in_chunk || t < chunk_start_ns_) chunk_start_ns_ = t;
  if (first_in_chunk || t > chunk_end_ns_) chunk_end_ns_ = t;
  ++per_channel_[channel_id];
  ++counters_.messages;
  return {};
}

Status McapWriter::flush_chunk() noexcept {
  if (chunk_.empty()) return {};
  try {
    boost::crc_32_type crc;
    crc.process_bytes(chunk_.data(), chunk_.size());
    ChunkIndexRecord ci{chunk_start_ns_, chunk_end_ns_, position_, 0, 0, chunk_.size(), {}};
    scratch_.clear();
    put_le<std::uint64_t>(scratch_, chunk_start_ns_);
    put_le<std::uint64_t>(scratch_, chunk_end_ns_);
    put_le<std::uint64_t>(scratch_, chunk_.size());   // uncompressed_size
    put_le<std::uint32_t>(scratch_, crc.checksum());  // uncompressed_crc
    put_string(scratch_, "");                         // compression: none
    put_le<std::uint64_t>(scratch_, chunk_.size());   // records: u64 length + bytes
    std::array<std::byte, 9> head{};
    head[0] = static_cast<std::byte>(McapOp::chunk);
    const std::uint64_t len = scratch_.size() + chunk_.size();
    for (std::size_t i = 0; i < 8; ++i) head[1 + i] = static_cast<std::byte>((len >> (8 * i)) & 0xFF);
    if (auto s = emit(head); !s) return s;
    if (auto s = emit(scratch_); !s) return s;
    if (auto s = emit(chunk_); !s) return s;
    ci.chunk_length = position_ - ci.chunk_offset;
    // One MessageIndex per channel with messages in the chunk, in channel order, each
    // sorted by log time (stable: equal stamps keep their order in the chunk).
    const std::uint64_t index_start = position_;
    for (std::size_t id = 1; id < index_.size(); ++id) {
      auto& entries = index_[id];
      if (entries.empty()) continue;
      std::stable_sort(entries.begin(), entries.end(), [](const IndexEntry& a, const IndexEntry& b) {
        return a.log_time_ns < b.log_time_ns;
      });
      ci.index_offsets.emplace_back(static_cast<std::uint16_t>(id), position_);
      scratch_.clear();
      put_le<std::uint16_t>(scratch_, static_cast<std::uint16_t>(id));
      put_le<std::uint32_t>(scratch_, static_cast<std::uint32_t>(entries.size() * 16));
      for (const IndexEntry& e : entries) {
        put_le<std::uint64_t>(scratch_, e.log_time_ns);
        put_le<std::uint64_t>(scratch_, e.offset);
      }
      if (auto s = emit_record(McapOp::message_index, scratch_); !s) return s;
      entries.clear();
    }
    ci.index_length = position_ - index_start;
    counters_.largest_chunk_bytes = std::max(counters_.largest_chunk_bytes, chunk_.size());
    chunk_indexes_.push_back(std::move(ci));
  } catch (...) {
    return fail();  // out of memory for the index: the file cannot be finished right
  }
  chunk_.clear();
  ++counters_.chunks;
  return {};
}

Status McapWriter::finish() {
  if (finished_) return {};
  if (failed_) return std::unexpected(Error::io_error);
  if (auto s = flush_chunk(); !s) return s;
  finished_ = true;
  {
    std::vector<std::byte> c;
    put_le<std::uint32_t>(c, data_crc_.checksum());  // magic, header and every record up to here
    if (auto s = emit_record(McapOp::data_end, c); !s) return s;
  }
  in_summary_ = true;
  const std::uint64_t summary_start = position_;
  struct Group {
    McapOp op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](McapOp op, auto&& write_records) -> Status {
    const std::uint64_t start = position_;
    if (auto s = write_records(); !s) return s;
    if (position_ > start) groups.push_back({op, start, position_ - start});
    return {};
  };
  std::vector<std::byte> c;
  if (auto s = group(McapOp::schema,
                     [&]() -> Status {
                       for (const SchemaRecord& r : schemas_) {
                         c.clear();
                         put_le<std::uint16_t>(c, r.id);
                         put_string(c, r.name);
                         put_string(c, r.encoding);
                         put_string(c, r.data);
                         if (auto e = emit_record(McapOp::schema, c); !e) return e;
                       }
                       return {};
                     });
      !s) {
    return s;
  }
  if (auto s = group(McapOp::channel,
                     [&]() -> Status {
                       for (const ChannelRecord& r : channels_) {
                         c.clear();
                         put_le<std::uint16_t>(c, r.id);
                         put_le<std::uint16_t>(c, r.schema_id);
                         put_string(c, r.topic);
                         put_string(c, r.message_encoding);
                         put_le<std::uint32_t>(c, 0);
                         if (auto e = emit_record(McapOp::channel, c); !e) return e;
                       }
                       return {};
                     });
      !s) {
    return s;
  }
  if (auto s = group(McapOp::statistics,
                     [&]() -> Status {
                       c.clear();
                       put_le<std::uint64_t>(c, counters_.messages);
                       put_le<std::uint16_t>(c, static_cast<std::uint16_t>(schemas_.size()));
                       put_le<std::uint32_t>(c, static_cast<std::uint32_t>(channels_.size()));
                       put_le<std::uint32_t>(c, 0);  // attachments
                       put_le<std::uint32_t>(c, 0);  // metadata
                       put_le<std::uint32_t>(c, static_cast<std::uint32_t>(chunk_indexes_.size()));
                       put_le<std::uint64_t>(c, message_start_ns_);
                       put_le<std::uint64_t>(c, message_end_ns_);
                       put_le<std::uint32_t>(c, static_cast<std::uint32_t>(channels_.size() * 10));
                       for (const ChannelRecord& r : channels_) {
                         put_le<std::uint16_t>(c, r.id);
                         put_le<std::uint64_t>(c, per_channel_[r.id]);
                       }
                       return emit_record(McapOp::statistics, c);
                     });
      !s) {
    return s;
  }
  if (auto s = group(McapOp::chunk_index,
                     [&]() -> Status {
                       for (const ChunkIndexRecord& r : chunk_indexes_) {
                         c.clear();
                         put_le<std::uint64_t>(c, r.start_ns);
                         put_le<std::uint64_t>(c, r.end_ns);
                         put_le<std::uint64_t>(c, r.chunk_offset);
                         put_le<std::uint64_t>(c, r.chunk_length);
                         put_le<std::uint32_t>(c, static_cast<std::uint32_t>(r.index_offsets.size() * 10));
                         for (const auto& [id, off] : r.index_offsets) {
                           put_le<std::uint16_t>(c, id);
                           put_le<std::uint64_t>(c, off);
                         }
                         put_le<std::uint64_t>(c, r.index_length);
                         put_string(c, "");                          // compression
                         put_le<std::uint64_t>(c, r.records_bytes);  // compressed_size (= uncompressed)
                         put_le<std::uint64_t>(c, r.records_bytes);  // uncompressed_size
                         if (auto e = emit_record(McapOp::chunk_index, c); !e) return e;
                       }
                       return {};
                     });
      !s) {
    return s;
  }
  const std::uint64_t summary_offset_start = position_;
  for (const Group& g : groups) {
    c.clear();
    put_u8(c, static_cast<std::uint8_t>(g.op));
    put_le<std::uint64_t>(c, g.start);
    put_le<std::uint64_t>(c, g.length);
    if (auto s = emit_record(McapOp::summary_offset, c); !s) return s;
  }
  // Footer: the summary CRC covers the summary and summary-offset sections and the
  // footer up to (not including) the CRC field itself.
  std::vector<std::byte> footer;
  put_u8(footer, static_cast<std::uint8_t>(McapOp::footer));
  put_le<std::uint64_t>(footer, 8 + 8 + 4);
  put_le<std::uint64_t>(footer, summary_start);
  put_le<std::uint64_t>(footer, summary_offset_start);
  if (auto s = emit(footer); !s) return s;
  footer.clear();
  put_le<std::uint32_t>(footer, summary_crc_.checksum());
  put_bytes(footer, std::as_bytes(std::span(kMcapMagic)));
  return emit(footer);
}

}  // namespace footing::foxglove
