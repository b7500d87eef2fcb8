// ReplaySource on its own, on simulated host time (no threads, no sleeps): a recording
// fills the same queues the acquisition threads fill, one record at a time, in recorded
// order, each record no earlier than it is due at the replay's speed; the index edges
// come out of its index line; impossible contents are refused by reason and reach no
// queue.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "footing/core/laser_scan.hpp"
#include "footing/daemon/replay_source.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"
#include "footing/platform/config.hpp"

namespace fs = std::filesystem;
using namespace footing;
using footing::daemon::AcquisitionQueues;
using footing::daemon::ReplayRefusal;
using footing::daemon::ReplaySource;
using platform::StreamId;

namespace {

constexpr Nanoseconds kT0 = 5 * kNsPerS;  // the recording's first stamp
constexpr int kWidth = 16, kHeight = 16;  // the configured camera (YUYV: 2 bytes a pixel)

platform::DaemonConfig small_config() {
  platform::DaemonConfig cfg;
  cfg.camera.width = kWidth;
  cfg.camera.height = kHeight;
  return cfg;
}

// The driver's window for what the simulated sensor streams: ME, steps 0..1080, cluster 1.
hal::hokuyo::HokuyoConfig me_window() {
  hal::hokuyo::HokuyoConfig c;
  c.first_step = 0;
  c.last_step = footing::kUtm30lxLastStep;
  c.cluster = 1;
  c.with_intensity = true;
  return c;
}

// A logger writing to /dev/null (the lines are the program tests' business).
struct NullLog {
  int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  SimClock clock{0};
  platform::Logger log{clock, {.level = platform::LogLevel::debug, .stderr_fd = fd}};
  ~NullLog() { ::close(fd); }
};

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("footing-replay-source-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::span<const std::byte> bytes_of(const void* p, std::size_t n) {
  return {static_cast<const std::byte*>(p), n};
}

std::vector<std::byte> yuyv_frame(std::uint32_t sequence, int width = kWidth, int height = kHeight) {
  platform::CameraFramePayloadHeader h;
  h.width = static_cast<std::uint16_t>(width);
  h.height = static_cast<std::uint16_t>(height);
  std::memcpy(&h.fourcc, "YUYV", 4);
  h.bytes_per_line = static_cast<std::uint32_t>(width * 2);
  h.sequence = sequence;
  std::vector<std::byte> p(sizeof h + static_cast<std::size_t>(width * height * 2), std::byte{0x80});
  std::memcpy(p.data(), &h, sizeof h);
  return p;
}

struct Written {
  std::size_t records = 0;
  std::uint64_t scans_sent = 0;
  Nanoseconds last_stamp_ns = 0;
};

// 400 ms of the simulated sensor streaming ME (a record every 5 ms of its bytes), a frame
// at 100 ms and 300 ms, an index edge (rising, then falling) at 50 and 60 ms, and an
// annotation first.
Written write_recording(const fs::path& dir) {
  auto w = platform::RecordWriter::open({dir, 1 << 24, 1 << 22});
  REQUIRE(w.has_value());
  Written out;
  const std::string note = "replay source test";
  REQUIRE((*w)->write(StreamId::annotation, kT0, bytes_of(note.data(), note.size())));
  ++out.records;
  hal::sim::PatternRangeSource source;
  hal::sim::SimScipSensor sensor(hal::sim::SimSensorModel{}, source);
  const std::string start = "BM\nME0000108001000\n";
  sensor.receive(std::span(reinterpret_cast<const std::uint8_t*>(start.data()), start.size()));
  std::vector<std::uint8_t> bytes;
  for (int ms = 0; ms <= 400; ms += 5) {
    const Nanoseconds t = kT0 + ms * kNsPerMs;
    sensor.advance_to_ms(ms);
    bytes.clear();
    if (sensor.take_output(bytes) > 0) {
      REQUIRE((*w)->write(StreamId::scip_bytes, t, std::as_bytes(std::span(bytes))));
      ++out.records;
    }
    if (ms == 100 || ms == 300) {
      REQUIRE((*w)->write(StreamId::camera_frame, t, yuyv_frame(static_cast<std::uint32_t>(ms))));
      ++out.records;
    }
    if (ms == 50 || ms == 60) {
      platform::GpioEventPayload g;
      g.line_role = platform::GpioLineRole::tilt_index;
      g.rising = ms == 50 ? 1 : 0;
      g.kernel_stamp_ns = t;
      REQUIRE((*w)->write(StreamId::gpio_event, t, bytes_of(&g, sizeof g)));
      ++out.records;
    }
    out.last_stamp_ns = t;
  }
  out.scans_sent = sensor.counters().scans_sent;
  return out;
}

// What the loop does with the queues after each step, and what it saw.
struct Loop {
  Loop(AcquisitionQueues& q, ReplaySource& r) : queues(q), replay(r) {}
  AcquisitionQueues& queues;
  ReplaySource& replay;
  std::vector<Nanoseconds> scan_stamps_ns, frame_stamps_ns, edge_stamps_ns;
  std::vector<std::uint64_t> frame_sequences;
  std::vector<hal::Edge> edges;
  std::size_t consumes = 0, deliveries = 0, mixed = 0, late = 0, early = 0;
  Nanoseconds last_t = 0;

  // host_elapsed_ns: host time since the first delivery; speed: the replay's.
  void consume(Nanoseconds t, Nanoseconds host_elapsed_ns, double speed) {
    ++consumes;
    if (t < last_t) ++late;  // pipeline time went backwards: out of order
    last_t = t;
    // Due: the record's offset in the recording, at `speed`, has passed on the host.
    if (speed > 0.0 && static_cast<double>(t - kT0) / speed > static_cast<double>(host_elapsed_ns)) ++early;
    int kinds = 0;
    hal::GpioEvent ev;
    bool any = false;
    while (*replay.index_line().wait_event(ev, 0)) {
      edges.push_back(ev.edge);
      edge_stamps_ns.push_back(ev.stamp_ns);
      any = true;
    }
    kinds += any ? 1 : 0;
    int scans = 0;
    while (const LaserScan* s = queues.scans.consume()) {
      scan_stamps_ns.push_back(s->host_stamp_ns);
      ++scans;
    }
    queues.scans.release();
    kinds += scans > 0 ? 1 : 0;
    if (scans > 1) ++mixed;  // one scan per step: the loop takes each before the next
    if (const daemon::CameraFrame* f = queues.frames.consume_latest()) {
      frame_stamps_ns.push_back(f->image.stamp_ns);
      frame_sequences.push_back(f->image.sequence);
      CHECK_FALSE(f->segmented);  // replayed frames are segmented by the pipeline
      ++kinds;
    }
    if (kinds > 1) ++mixed;
  }
};

}  // namespace

TEST_CASE("a replay fills the acquisition queues one record at a time, in order, when due",
          "[daemon][replay]") {
  TempDir dir("order");
  const Written written = write_recording(dir.path);
  const double speed = GENERATE(1.0, 4.0);
  NullLog null;
  auto opened = ReplaySource::open(dir.path, speed, null.log);
  REQUIRE(opened.has_value());
  ReplaySource& replay = **opened;
  const platform::DaemonConfig cfg = small_config();
  AcquisitionQueues queues(cfg, footing::kUtm30lxStepCount);
  std::vector<std::string> notes;
  REQUIRE(replay.start(queues, me_window(), [&](std::string_view text) { notes.emplace_back(text); }));
  CHECK(replay.now_ns() == 0);

  Loop loop(queues, replay);
  const Nanoseconds host0 = 1000 * kNsPerS;  // the host's clock has nothing to do with the stamps
  Nanoseconds host = host0;
  int feeds = 0;
  while (!replay.finished() && feeds < 10000) {
    replay.feed(
        host, [&](Nanoseconds t) { loop.consume(t, host - host0, speed); },
        [&](Nanoseconds) { ++loop.deliveries; });
    host += 5 * kNsPerMs;
    ++feeds;
  }
  REQUIRE(replay.finished());
  CHECK(loop.late == 0);
  CHECK(loop.early == 0);
  CHECK(loop.mixed == 0);
  // The whole recording, at the recorded pace: 400 ms of stamps in 400/speed ms of host time.
  CHECK(loop.deliveries == written.records);
  CHECK(replay.counters().records == written.records);
  CHECK(replay.counters().by_stream[static_cast<std::size_t>(StreamId::camera_frame)] == 2);
  CHECK(replay.counters().by_stream[static_cast<std::size_t>(StreamId::gpio_event)] == 2);
  CHECK(replay.counters().by_stream[0] == 1);  // the annotation (index 0: streams above 5)
  CHECK(feeds >= static_cast<int>(400 / speed / 5));
  CHECK(feeds <= static_cast<int>(400 / speed / 5) + 2);
  CHECK(replay.now_ns() == written.last_stamp_ns);
  // Every scan the sensor sent, decoded by the driver, in order.
  CHECK(loop.scan_stamps_ns.size() == written.scans_sent);
  CHECK(std::is_sorted(loop.scan_stamps_ns.begin(), loop.scan_stamps_ns.end()));
  CHECK(replay.scans_dropped() == 0);
  CHECK(queues.scans.overruns() == 0);
  // The frames decoded into the frame queue with their recorded stamps and sequence.
  CHECK(loop.frame_stamps_ns == std::vector<Nanoseconds>{kT0 + 100 * kNsPerMs, kT0 + 300 * kNsPerMs});
  CHECK(loop.frame_sequences == std::vector<std::uint64_t>{100, 300});
  CHECK(queues.frames.overruns() == 0);
  CHECK(queues.frames.discarded() == 0);
  // Both index edges, through the index line, as recorded.
  CHECK(loop.edges == std::vector<hal::Edge>{hal::Edge::rising, hal::Edge::falling});
  CHECK(loop.edge_stamps_ns == std::vector<Nanoseconds>{kT0 + 50 * kNsPerMs, kT0 + 60 * kNsPerMs});
  CHECK(notes == std::vector<std::string>{"replay source test"});
  CHECK_FALSE(replay.damaged());
  CHECK(replay.report_outcome());
  // Finished: nothing more, whatever the host time.
  CHECK(replay.step(host + 1000 * kNsPerS) == ReplaySource::Step::idle);
}

TEST_CASE("a replay at speed 0 delivers the whole recording in one feed, bounded per feed",
          "[daemon][replay]") {
  TempDir dir("flat");
  const Written written = write_recording(dir.path);
  NullLog null;
  auto opened = ReplaySource::open(dir.path, 0.0, null.log);
  REQUIRE(opened.has_value());
  ReplaySource& replay = **opened;
  CHECK(replay.flat_out());
  AcquisitionQueues queues(small_config(), footing::kUtm30lxStepCount);
  REQUIRE(replay.start(queues, me_window(), {}));  // no annotation hook: annotations are skipped
  Loop loop(queues, replay);
  replay.feed(
      7 * kNsPerS, [&](Nanoseconds t) { loop.consume(t, 0, 0.0); }, [&](Nanoseconds) { ++loop.deliveries; });
  CHECK(replay.finished());
  CHECK(loop.deliveries == written.records);
  CHECK(loop.scan_stamps_ns.size() == written.scans_sent);
  CHECK(loop.mixed == 0);
  CHECK(loop.late == 0);
  static_assert(ReplaySource::kMaxRecordsPerFeed >= 100, "a feed delivers this recording whole");
}

TEST_CASE("replayed records with impossible contents are refused by reason and reach no queue",
          "[daemon][replay]") {
  TempDir dir("refused");
  {
    auto w = platform::RecordWriter::open({dir.path, 1 << 22, 1 << 21});
    REQUIRE(w.has_value());
    auto frame = [&](std::vector<std::byte> p) { REQUIRE((*w)->write(StreamId::camera_frame, kT0, p)); };
    frame(yuyv_frame(1, kWidth * 2, kHeight));  // not the configured size
    {
      auto p = yuyv_frame(2);
      std::memcpy(p.data() + offsetof(platform::CameraFramePayloadHeader, fourcc), "ABCD", 4);
      frame(p);  // no such pixel format
    }
    {
      auto p = yuyv_frame(3);
      const std::uint32_t stride = 3;  // 3 bytes a line for 16 pixels
      std::memcpy(p.data() + offsetof(platform::CameraFramePayloadHeader, bytes_per_line), &stride, 4);
      frame(p);
    }
    {
      auto p = yuyv_frame(4);
      p.resize(p.size() / 2);  // too few bytes
      frame(p);
    }
    frame(std::vector<std::byte>(5, std::byte{1}));  // shorter than the header
    const char gpio10[10] = {1, 1};
    REQUIRE((*w)->write(StreamId::gpio_event, kT0 + 1, bytes_of(gpio10, sizeof gpio10)));
    platform::GpioEventPayload g;
    g.line_role = static_cast<platform::GpioLineRole>(9);  // no such role
    REQUIRE((*w)->write(StreamId::gpio_event, kT0 + 2, bytes_of(&g, sizeof g)));
    REQUIRE((*w)->write(static_cast<StreamId>(77), kT0 + 3, bytes_of("?", 1)));
  }
  NullLog null;
  auto opened = ReplaySource::open(dir.path, 0.0, null.log);
  REQUIRE(opened.has_value());
  ReplaySource& replay = **opened;
  AcquisitionQueues queues(small_config(), footing::kUtm30lxStepCount);
  REQUIRE(replay.start(queues, me_window(), {}));
  Loop loop(queues, replay);
  replay.feed(
      0, [&](Nanoseconds t) { loop.consume(t, 0, 0.0); }, [&](Nanoseconds) { ++loop.deliveries; });
  REQUIRE(replay.finished());
  CHECK(loop.deliveries == 8);  // delivered, and refused
  CHECK(loop.frame_stamps_ns.empty());
  CHECK(loop.edges.empty());
  const auto& c = replay.counters();
  auto refused = [&](ReplayRefusal r) { return c.refused[static_cast<std::size_t>(r)]; };
  CHECK(refused(ReplayRefusal::camera_size) == 1);
  CHECK(refused(ReplayRefusal::camera_format) == 1);
  CHECK(refused(ReplayRefusal::camera_stride) == 1);
  CHECK(refused(ReplayRefusal::camera_data) == 1);
  CHECK(refused(ReplayRefusal::camera_header) == 1);
  CHECK(refused(ReplayRefusal::gpio_size) == 1);
  CHECK(refused(ReplayRefusal::gpio_content) == 1);
  CHECK(refused(ReplayRefusal::unknown_stream) == 1);
  CHECK(c.frames_refused == 5);  // what the heartbeat counts as dropped frames
  CHECK(c.refused_first_segment[static_cast<std::size_t>(ReplayRefusal::camera_size)] == 1);
  CHECK(replay.damaged());
  CHECK_FALSE(replay.report_outcome());
}

TEST_CASE("a recording that cannot be replayed is refused at open", "[daemon][replay]") {
  TempDir dir("empty");
  NullLog null;
  CHECK_FALSE(ReplaySource::open(dir.path, 1.0, null.log).has_value());  // no directory
  fs::create_directories(dir.path);
  auto empty = ReplaySource::open(dir.path, 1.0, null.log);
  REQUIRE_FALSE(empty.has_value());
  CHECK(empty.error() == Error::invalid_argument);  // no segment file
}
