// The composition root's loop on a SimClock: zero allocations per cycle after
// warm-up (the global allocator is replaced), health transitions, the heartbeat always
// sent, and replay of a recording at any speed with the same results. Every case runs
// the path footingd ships: the terrain pipeline is the one producer of what goes on the
// bus, fed here through the acquisition queues or from a recording through the driver.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "alloc_counter.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/terrain_legend.hpp"
#include "footing/core/terrain_palette.hpp"
#include "footing/daemon/command_line.hpp"
#include "footing/daemon/composition_root.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"
#include "footing/hal/sim_can/sim_can_bus.hpp"
#include "footing/locomotion_if/codec.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/image_io.hpp"

namespace fs = std::filesystem;
using namespace footing;
using namespace footing::platform;
using footing::daemon::CompositionRoot;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";

DaemonConfig sim_config() {
  auto cfg = load_config_file(kExamples / "sim.yaml");
  REQUIRE(cfg.has_value());
  cfg->health.camera_timeout_ms = 500;  // the timings below assume 500 ms (sim.yaml is lenient)
  // The smallest training set footingd accepts: every case trains a model at start, and with
  // sim.yaml's 60,000 returns per material that training alone took most of this test's 600 s
  // under the sanitizers on a loaded machine. The cases test the loop, not the model's accuracy.
  cfg->sim.training_per_material = 25'000;
  return *cfg;
}

struct NullFd {
  int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  ~NullFd() { ::close(fd); }
};

// What an acquisition thread does: fill the producer's slot in place, publish.
void produce_scan(CompositionRoot& root, Nanoseconds stamp_ns, std::uint64_t index) {
  LaserScan& s = root.scans().producer_slot();
  s.scan_index = index;
  s.host_stamp_ns = stamp_ns;
  s.steps.resize(footing::kUtm30lxStepCount);  // within the capacity reserved at build
  for (std::size_t i = 0; i < s.steps.size(); ++i) s.steps[i].range_m = 1.0F + static_cast<float>(i) * 0.001F;
  (void)root.scans().publish();
}

// As the camera thread hands frames on: segmented (here into one segment).
void produce_frame(CompositionRoot& root, Nanoseconds stamp_ns) {
  footing::daemon::CameraFrame& slot = root.frames().producer_slot();
  ImageRgb8& f = slot.image;
  f.stamp_ns = stamp_ns;
  f.data[0] = static_cast<std::uint8_t>(stamp_ns);
  slot.segments.segment_count = 1;
  slot.segmented = true;
  (void)root.frames().publish();
}

// The other node on the simulated bus: what the gait controller receives, decoded.
struct GaitControllerNode {
  GaitControllerNode(hal::SimCanWire& wire, std::uint32_t base_id) : bus(wire, 4096), base(base_id) {
    REQUIRE(bus.open());
  }
  // Takes every frame off the bus; the newest of each message is kept.
  void drain() {
    hal::CanFrame f;
    while (*bus.receive(f, 0)) {
      if (f.id == base + 2U) {
        REQUIRE(loco::decode(f.data.data(), f.len, status) == loco::DecodeStatus::ok);
        ++statuses;
      } else if (f.id == base) {
        REQUIRE(loco::decode(f.data.data(), f.len, zones) == loco::DecodeStatus::ok);
        ++zone_frames;
      }
    }
  }
  hal::SimCanBus bus;
  std::uint32_t base;
  loco::PerceptionStatus status{};
  loco::TerrainZones zones{};
  int statuses = 0;
  int zone_frames = 0;
};

bool all_unknown(const loco::TerrainZones& z) {
  for (const auto& band : z.zone) {
    for (const auto& side : band) {
      if (side.terrain_class != loco::TerrainClass::unknown) return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("after warm-up the loop allocates nothing per cycle", "[daemon][alloc]") {
  const DaemonConfig cfg = sim_config();
  SimClock clock(kNsPerS);
  NullFd null;
  Logger log(clock, {.level = LogLevel::debug, .stderr_fd = null.fd});
  auto root = CompositionRoot::build(cfg, clock, log, {.devices = footing::daemon::Devices::pipeline});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  REQUIRE(r.pipeline() != nullptr);
  const Nanoseconds period = r.period_ns();
  CHECK(period == 50 * kNsPerMs);  // terrain_hz 20

  std::uint64_t index = 0;
  auto cycle = [&](bool laser, bool camera) {
    clock.advance_ns(period);
    if (laser) produce_scan(r, clock.now_ns(), index++);
    if (camera) produce_frame(r, clock.now_ns());
    r.run_cycle(clock.now_ns());
  };
  for (int i = 0; i < 20; ++i) cycle(true, true);  // warm-up

  footing::test::AllocationCounter counter;
  std::uint64_t worst = 0;
  for (int i = 0; i < 2000; ++i) {
    // Sensors come and go: camera lost and back, laser lost and back (log lines, mode
    // changes and heartbeats all happen inside the measured cycles).
    const bool camera = !(i >= 300 && i < 400);
    const bool laser = !(i >= 700 && i < 800);
    counter.mark();
    cycle(laser, camera);
    worst = std::max(worst, counter.allocations());
  }
  CHECK(worst == 0);
  CHECK(r.counters().cycles == 2020);
  CHECK(r.health().mode == PerceptionMode::normal);
  CHECK(r.health().camera_losses == 1);
  CHECK(r.health().laser_losses == 1);
  CHECK(r.health().laser_recoveries == 1);
}

namespace {

// A recording put together from the simulated HAL's parts: the simulated sensor's SCIP
// bytes while it streams ME (a deterministic pattern of ranges), YUYV frames at 4 fps
// and a tilt index event every 2 s, as footingd --record would have stored them. A
// sensor is silent during its gap [from_ms, to_ms) (the laser's bytes are not stored, as
// when the cable is pulled: the driver has to find the next scan).
struct Gap {
  int from_ms = 0, to_ms = 0;
  [[nodiscard]] bool covers(int ms) const { return ms >= from_ms && ms < to_ms; }
};
void write_sim_recording(const fs::path& dir, int seconds, int index_until_ms = 1 << 30, Gap laser_gap = {},
                         Gap camera_gap = {}) {
  auto w = RecordWriter::open({dir, 64ULL << 20, 16ULL << 20});
  REQUIRE(w.has_value());
  footing::hal::sim::PatternRangeSource source;
  footing::hal::sim::SimScipSensor sensor(footing::hal::sim::SimSensorModel{}, source);
  const std::string start = "BM\nME0000108001000\n";  // sim.yaml's window: steps 0..1080, cluster 1
  sensor.receive(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(start.data()), start.size()));
  const Nanoseconds t0 = 5 * kNsPerS;
  std::vector<std::uint8_t> bytes, frame(sizeof(CameraFramePayloadHeader) + 640U * 480U * 2U);
  CameraFramePayloadHeader h;
  h.width = 640;
  h.height = 480;
  h.fourcc = 0x56595559U;  // 'YUYV'
  h.bytes_per_line = 1280;
  for (int ms = 0; ms <= seconds * 1000; ms += 5) {
    const Nanoseconds t = t0 + ms * kNsPerMs;
    sensor.advance_to_ms(ms);
    bytes.clear();
    if (sensor.take_output(bytes) > 0 && !laser_gap.covers(ms))
      REQUIRE((*w)->write(StreamId::scip_bytes, t, std::as_bytes(std::span(bytes))));
    if (ms % 250 == 0 && !camera_gap.covers(ms)) {
      h.sequence = static_cast<std::uint32_t>(ms / 250);
      std::memcpy(frame.data(), &h, sizeof h);
      for (std::size_t i = sizeof h; i < frame.size(); ++i) {
        const std::size_t p = (i - sizeof h) / 2;  // a few blocks of colour that drift per frame
        frame[i] = static_cast<std::uint8_t>(((p % 640) / 80 * 37 + (p / 640) / 60 * 23 + h.sequence * 3) % 200 + 30);
      }
      REQUIRE((*w)->write(StreamId::camera_frame, t, std::as_bytes(std::span(frame))));
    }
    if (ms % 2000 == 100 && ms < index_until_ms) {
      GpioEventPayload g;
      g.line_role = GpioLineRole::tilt_index;
      g.rising = 1;
      g.kernel_stamp_ns = t;
      REQUIRE((*w)->write(StreamId::gpio_event, t, std::as_bytes(std::span(&g, 1))));
    }
  }
}

}  // namespace

TEST_CASE("replaying through the whole pipeline (driver, decode, segmentation, classifier, CAN) allocates "
          "nothing per cycle after warm-up",
          "[daemon][alloc][replay]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-alloc-replay-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_sim_recording(dir, 12);
  DaemonConfig cfg = sim_config();
  SimClock clock(kNsPerS);
  NullFd null;
  Logger log(clock, {.level = LogLevel::debug, .stderr_fd = null.fd});
  auto root = CompositionRoot::build(cfg, clock, log, {.replay_dir = dir, .replay_speed = 1.0});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  REQUIRE(r.pipeline() != nullptr);
  auto cycle = [&] {
    clock.advance_ns(r.period_ns());
    r.run_cycle(clock.now_ns());
  };
  for (int i = 0; i < 60; ++i) cycle();  // warm-up: 3 s, a tilt cycle and several frames
  CHECK(r.pipeline()->last_status().tilt == loco::Health::ok);

  footing::test::AllocationCounter counter;
  std::uint64_t worst = 0, allocating_cycles = 0;
  int cycles = 0;
  while (!r.replay_finished() && cycles < 400) {
    counter.mark();
    cycle();
    worst = std::max(worst, counter.allocations());
    allocating_cycles += counter.allocations() > 0 ? 1U : 0U;
    ++cycles;
  }
  CHECK(r.replay_finished());
  CHECK(worst == 0);
  CHECK(allocating_cycles == 0);
  const auto& pc = r.pipeline()->counters();
  CHECK(pc.scans > 400);          // 12 s at 40 Hz, decoded by the real driver
  CHECK(pc.images >= 40);         // 4 fps
  INFO("scans " << pc.scans << " without tilt " << pc.scans_without_tilt << " points " << pc.points << " dropped " << pc.points_dropped << " laser_only " << pc.laser_only_lines);
  CHECK(pc.points_labelled > 0);  // placed by the tilt model, projected, classified
  CHECK(pc.frames_sent > 400);    // TerrainZones after every scan, and the heartbeat
  fs::remove_all(dir);
}

TEST_CASE("the overlay tints the last image with the terrain palette's colours",
          "[daemon][replay][palette]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-overlay-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_sim_recording(dir, 3);
  SimClock clock(kNsPerS);
  NullFd null;
  Logger log(clock, {.stderr_fd = null.fd});
  auto root = CompositionRoot::build(sim_config(), clock, log, {.replay_dir = dir, .replay_speed = 1.0});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  CHECK_FALSE(r.overlay_image().has_value());  // no image yet
  // To 2.9 s: the frame of 2.75 s has had 150 ms of scans on it.
  while (!r.replay_finished() && r.pipeline_now_ns(clock.now_ns()) < 5 * kNsPerS + 2900 * kNsPerMs) {
    clock.advance_ns(r.period_ns());
    r.run_cycle(clock.now_ns());
  }
  const ImageRgb8* last = r.last_image();
  REQUIRE(last != nullptr);
  const auto overlay = r.overlay_image();
  REQUIRE(overlay.has_value());
  std::vector<TerrainClass> labels(static_cast<std::size_t>(last->width) *
                                   static_cast<std::size_t>(last->height));
  r.pipeline()->streaming().render(labels);
  std::size_t labelled = 0, as_palette = 0;
  for (int y = 0; y < last->height; ++y) {
    for (int x = 0; x < last->width; ++x) {
      const TerrainClass c = labels[static_cast<std::size_t>(y * last->width + x)];
      const std::uint8_t* src = last->pixel(x, y);
      const std::uint8_t* out = overlay->pixel(x, y);
      if (c == TerrainClass::unknown) {
        as_palette += out[0] == src[0] / 3 && out[1] == src[1] / 3 && out[2] == src[2] / 3 ? 1U : 0U;
        continue;
      }
      ++labelled;
      const Rgb8 p = kTerrainPalette[static_cast<std::size_t>(c)];
      as_palette +=
          out[0] == (src[0] + p.r) / 2 && out[1] == (src[1] + p.g) / 2 && out[2] == (src[2] + p.b) / 2;
    }
  }
  CHECK(labelled > 1000);  // the palette's colours are in the picture, not only darkening
  CHECK(as_palette == labels.size());

  // The PNG a person reads: a title line above the overlay and the palette's legend below.
  const fs::path png = dir / "overlay.png";
  REQUIRE(r.write_overlay(png).has_value());
  const auto file = platform::read_image(png.string());
  REQUIRE(file.has_value());
  const int title_h = legend_title_height(last->width);
  CHECK(file->width == last->width);
  REQUIRE(file->height > title_h + last->height);
  bool same = true;
  for (int y = 0; y < last->height; ++y) {
    same = same && std::equal(overlay->row(y), overlay->row(y) + 3 * last->width, file->row(title_h + y));
  }
  CHECK(same);
  std::size_t swatches = 0;
  for (const TerrainClass c : kMaterials) {
    const Rgb8 p = terrain_colour(c);
    bool found = false;
    for (int y = title_h + last->height; y < file->height && !found; ++y) {
      for (int x = 0; x < file->width && !found; ++x) {
        const std::uint8_t* q = file->pixel(x, y);
        found = q[0] == p.r && q[1] == p.g && q[2] == p.b;
      }
    }
    swatches += found ? 1U : 0U;
  }
  CHECK(swatches == kMaterials.size());  // every class's colour in the legend strip
  fs::remove_all(dir);
}

TEST_CASE("a tilt switch that stops firing makes the tilt unit a fault in the heartbeat", "[daemon][replay]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-tilt-stale-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_sim_recording(dir, 10, /*index_until_ms=*/3000);  // index events at 0.1 s and 2.1 s only
  SimClock clock(kNsPerS);
  NullFd null;
  Logger log(clock, {.level = LogLevel::debug, .stderr_fd = null.fd});
  auto root = CompositionRoot::build(sim_config(), clock, log, {.replay_dir = dir, .replay_speed = 1.0});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  auto run_until_s = [&](double s) {
    while (!r.replay_finished() && r.pipeline_now_ns(clock.now_ns()) < 5 * kNsPerS + static_cast<Nanoseconds>(s * 1e9)) {
      clock.advance_ns(r.period_ns());
      r.run_cycle(clock.now_ns());
    }
  };
  run_until_s(3.0);
  CHECK(r.pipeline()->last_status().tilt == loco::Health::ok);
  const auto without_tilt = r.pipeline()->counters().scans_without_tilt;
  run_until_s(9.5);  // more than two nods (2 s each) after the last index event
  CHECK(r.pipeline()->last_status().tilt == loco::Health::fault);
  CHECK(r.pipeline()->last_status().state == loco::PerceptionState::fault);
  CHECK(r.pipeline()->counters().scans_without_tilt > without_tilt + 40);  // scans are not placed blind
  fs::remove_all(dir);
}

TEST_CASE(
    "replayed through the driver: starting, ok, camera lost -> degraded, laser lost -> fault with unknown "
    "zones, and ok again, on the bus as the pipeline says",
    "[daemon][replay][can]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-degraded-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_sim_recording(dir, 12, 1 << 30, /*laser_gap=*/{7000, 9000}, /*camera_gap=*/{3000, 5000});
  const DaemonConfig cfg = sim_config();  // laser and camera timeouts 500 ms
  SimClock clock(kNsPerS);
  NullFd null;
  Logger log(clock, {.stderr_fd = null.fd});
  auto root = CompositionRoot::build(cfg, clock, log, {.replay_dir = dir, .replay_speed = 1.0});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  REQUIRE(r.sim_can_wire() != nullptr);
  GaitControllerNode gait(*r.sim_can_wire(), static_cast<std::uint32_t>(cfg.can.base_id));
  const auto& st = r.pipeline()->last_status();
  auto run_until_s = [&](double s) {
    while (!r.replay_finished() &&
           r.pipeline_now_ns(clock.now_ns()) < 5 * kNsPerS + static_cast<Nanoseconds>(s * 1e9)) {
      clock.advance_ns(r.period_ns());
      r.run_cycle(clock.now_ns());
      gait.drain();
    }
    // What the gait controller got is what the pipeline built.
    CHECK(gait.status.state == st.state);
    CHECK(gait.status.laser == st.laser);
    CHECK(gait.status.camera == st.camera);
    CHECK(gait.status.tilt == st.tilt);
    CHECK(gait.status.can == st.can);
  };

  run_until_s(0.05);  // before the first index event: nothing labelled yet
  CHECK(gait.statuses >= 1);
  CHECK(gait.status.state == loco::PerceptionState::starting);
  CHECK(gait.status.tilt == loco::Health::fault);
  run_until_s(2.9);
  CHECK(gait.status.state == loco::PerceptionState::ok);
  CHECK(gait.status.laser == loco::Health::ok);
  CHECK(gait.status.camera == loco::Health::ok);
  CHECK(gait.status.tilt == loco::Health::ok);
  CHECK(gait.status.can == loco::Health::ok);
  CHECK(r.health().mode == PerceptionMode::normal);

  run_until_s(4.9);  // camera silent since 3.0 s
  CHECK(gait.status.state == loco::PerceptionState::degraded);
  CHECK(gait.status.camera == loco::Health::fault);
  CHECK(gait.status.laser == loco::Health::ok);
  CHECK(r.health().mode == PerceptionMode::laser_only);
  CHECK(r.pipeline()->counters().laser_only_lines > 0);
  CHECK_FALSE(all_unknown(gait.zones));  // laser-only labels still go out

  run_until_s(6.9);
  CHECK(gait.status.state == loco::PerceptionState::ok);
  CHECK(r.health().camera_losses == 1);
  CHECK(r.health().camera_recoveries == 1);

  // Laser silent since 7.0 s. Pipeline time is the recorded stamps, which now come only
  // every 250 ms (camera frames): 8.6 s stops at the frame of 8.75 s, before the laser's
  // bytes return at 9.0 s.
  run_until_s(8.6);
  CHECK(r.health().laser_age_ns > 1500 * kNsPerMs);
  CHECK(gait.status.state == loco::PerceptionState::fault);
  CHECK(gait.status.laser == loco::Health::fault);
  CHECK(r.health().mode == PerceptionMode::no_laser);
  // Blind: the zones built now are all unknown. (The periodic TerrainZones are not
  // checked on the bus here: after a run of scans at 40 Hz the pipeline's zone schedule
  // is ahead of time and the periodic zones pause; see docs/daemon.md, "Not done".)
  CHECK(all_unknown(r.pipeline()->last_zones()));

  run_until_s(11.9);  // the driver found the stream again
  CHECK(gait.status.state == loco::PerceptionState::ok);
  CHECK(gait.status.laser == loco::Health::ok);
  CHECK(r.health().laser_losses == 1);
  CHECK(r.health().laser_recoveries == 1);
  CHECK_FALSE(all_unknown(gait.zones));
  CHECK(r.pipeline()->counters().frames_failed == 0);
  fs::remove_all(dir);
}

TEST_CASE("a recording replays completely, in order, with identical results at any speed", "[daemon][replay]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-replay-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    auto w = RecordWriter::open({dir, 1 << 20, 64 << 10});
    REQUIRE(w.has_value());
    const char scip[] = "MD0000108001000\n";
    for (int i = 0; i < 300; ++i) {
      const Nanoseconds t = kNsPerS + i * 25 * kNsPerMs;  // 7.5 s of recording
      REQUIRE((*w)->write(StreamId::scip_bytes, t, std::as_bytes(std::span<const char>(scip, sizeof scip - 1))));
      if (i % 3 == 0) REQUIRE((*w)->write(StreamId::camera_frame, t + 1, {}));
    }
  }
  const DaemonConfig cfg = sim_config();
  auto replay = [&](double speed, Nanoseconds step_ns) {
    SimClock clock(500 * kNsPerS);
    NullFd null;
    Logger log(clock, {.stderr_fd = null.fd});
    auto root = CompositionRoot::build(cfg, clock, log, {.replay_dir = dir, .replay_speed = speed});
    REQUIRE(root.has_value());
    CompositionRoot& r = **root;
    REQUIRE(r.replaying());
    int cycles = 0;
    while (!r.replay_finished() && cycles < 100000) {
      r.run_cycle(clock.now_ns());
      clock.advance_ns(step_ns);
      ++cycles;
    }
    CHECK(r.replay_finished());
    return std::tuple(r.replay()->counters().records, r.replay()->counters().by_stream, r.pipeline_now_ns(0),
                      cycles);
  };
  const auto [n1, by1, end1, cycles1] = replay(1.0, 50 * kNsPerMs);
  const auto [n4, by4, end4, cycles4] = replay(4.0, 50 * kNsPerMs);
  const auto [n0, by0, end0, cycles0] = replay(0.0, 0);
  CHECK(n1 == 400);
  CHECK(by1[static_cast<std::size_t>(StreamId::scip_bytes)] == 300);
  CHECK(by1[static_cast<std::size_t>(StreamId::camera_frame)] == 100);
  CHECK(n4 == n1);
  CHECK(n0 == n1);
  CHECK(by4 == by1);
  CHECK(by0 == by1);
  CHECK(end1 == kNsPerS + 299 * 25 * kNsPerMs);  // pipeline time = the last stamp
  CHECK(end4 == end1);
  CHECK(end0 == end1);
  // Recorded timing takes ~7.5 s of (simulated) time, 4x about a quarter, 0 one cycle.
  CHECK(cycles1 >= 150);
  CHECK(cycles4 < cycles1 / 3);
  CHECK(cycles0 <= 2);
  fs::remove_all(dir);
}

TEST_CASE("command line: modes, values and refusals", "[daemon][cli]") {
  using footing::daemon::CommandLine;
  using footing::daemon::parse_command_line;
  auto parse = [](std::initializer_list<std::string_view> a) {
    std::vector<std::string_view> v(a);
    return parse_command_line(v);
  };
  auto run = parse({"--config", "robot.yaml", "--record", "/var/lib/footing/rec"});
  REQUIRE(run.has_value());
  CHECK(run->mode == CommandLine::Mode::run);
  CHECK(run->config == "robot.yaml");
  CHECK(run->record_dir == "/var/lib/footing/rec");
  auto rep = parse({"--config", "sim.yaml", "--replay", "rec", "--speed", "0"});
  REQUIRE(rep.has_value());
  CHECK(rep->replay_speed == 0.0);
  CHECK(parse({"--check-config", "x.yaml"})->mode == CommandLine::Mode::check_config);
  CHECK(parse({"--help"})->mode == CommandLine::Mode::help);
  CHECK(parse({"--version"})->mode == CommandLine::Mode::version);
  CHECK(parse({}).error() == "--config FILE is required");
  CHECK(parse({"--config"}).error() == "--config: 1 required FILE missing");
  CHECK(parse({"--config", "a", "--replay", "r", "--record", "d"}).error() == "--record and --replay exclude each other");
  CHECK(parse({"--config", "a", "--speed", "2"}).error() == "--speed applies to --replay only");
  CHECK(parse({"--config", "a", "--replay", "r", "--speed", "fast"}).error() ==
        "--speed: Value fast not in range 0.000000 to 1000.000000");
  CHECK(parse({"--config", "a", "--replay", "r", "--speed", "1001"}).has_value() == false);
  CHECK(parse({"--config", "a", "--check-config", "b"}).error() ==
        "only one of --config and --check-config, once");
  CHECK(parse({"--frobnicate"}).error() == "The following argument was not expected: --frobnicate");
}

TEST_CASE(
    "the heartbeat goes out on CAN at heartbeat_hz whatever the sensors do, and a bus-off is counted "
    "and reported",
    "[daemon][can]") {
  const DaemonConfig cfg = sim_config();
  SimClock clock(kNsPerS);
  NullFd null;
  Logger log(clock, {.stderr_fd = null.fd});
  auto root = CompositionRoot::build(cfg, clock, log, {.devices = footing::daemon::Devices::pipeline});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  REQUIRE(r.sim_can_wire() != nullptr);
  GaitControllerNode gait(*r.sim_can_wire(), static_cast<std::uint32_t>(cfg.can.base_id));

  std::uint64_t index = 0;
  Nanoseconds next_index_ns = 0;  // the tilt switch fires from the first cycle that has it
  auto run = [&](bool laser, bool camera, bool tilt, int cycles) {
    gait.statuses = 0;
    for (int i = 0; i < cycles; ++i) {
      clock.advance_ns(r.period_ns());
      if (laser) produce_scan(r, clock.now_ns(), index++);
      if (camera) produce_frame(r, clock.now_ns());
      if (tilt && clock.now_ns() >= next_index_ns) {
        r.on_index_edge({hal::Edge::rising, clock.now_ns()});
        next_index_ns = clock.now_ns() + 2 * kNsPerS;  // the scene's nod
      }
      r.run_cycle(clock.now_ns());
      gait.drain();
    }
  };
  run(false, false, false, 2);   // the first heartbeats
  run(false, false, false, 20);  // 1 s, no sensors at all
  CHECK(gait.statuses == 10);    // 10 Hz regardless
  CHECK(gait.status.state == loco::PerceptionState::starting);
  CHECK(gait.status.laser == loco::Health::fault);  // configured and silent
  CHECK(gait.status.camera == loco::Health::fault);
  CHECK(gait.status.tilt == loco::Health::fault);
  CHECK(gait.status.can == loco::Health::ok);
  CHECK(r.health().labels_unknown);
  CHECK(all_unknown(gait.zones));

  run(true, true, true, 20);
  CHECK(gait.statuses == 10);
  CHECK(gait.status.laser == loco::Health::ok);
  CHECK(gait.status.camera == loco::Health::ok);
  CHECK(gait.status.tilt == loco::Health::ok);
  CHECK(r.health().mode == PerceptionMode::normal);
  CHECK_FALSE(r.health().degraded);

  run(true, false, true, 20);  // camera lost: 1 s without frames, timeout 500 ms
  CHECK(gait.statuses == 10);
  CHECK(gait.status.camera == loco::Health::fault);
  CHECK(r.health().mode == PerceptionMode::laser_only);
  CHECK(r.health().degraded);
  CHECK_FALSE(r.health().labels_unknown);

  run(false, false, true, 20);  // laser lost
  CHECK(gait.statuses == 10);
  CHECK(gait.status.laser == loco::Health::fault);
  CHECK(r.health().mode == PerceptionMode::no_laser);
  CHECK(r.health().labels_unknown);
  CHECK(all_unknown(gait.zones));

  // Bus-off for 300 ms: every frame refused in between is counted, none goes silently;
  // the heartbeat says fault at once, degraded for a second after, then ok.
  r.sim_can_wire()->inject_bus_off(300 * kNsPerMs);
  const auto& pc = r.pipeline()->counters();
  const std::uint64_t failed_before = pc.frames_failed;
  run(true, true, true, 4);
  CHECK(gait.statuses == 0);  // nothing gets through
  CHECK(r.pipeline()->last_status().can == loco::Health::fault);
  CHECK(pc.frames_failed > failed_before);
  CHECK(r.can_bus().counters().tx_dropped == pc.frames_failed);
  run(true, true, true, 6);
  CHECK(gait.statuses >= 1);
  CHECK(gait.status.can == loco::Health::degraded);  // the first heartbeats after it
  run(true, true, true, 24);                         // 1.2 s without trouble
  CHECK(gait.statuses == 12);
  CHECK(gait.status.can == loco::Health::ok);
  CHECK(r.health().mode == PerceptionMode::normal);
  CHECK(pc.messages_rejected == 0);
}
