// footing-gaitsel: the reference gait selector on live frames or a candump log.
// Decodes every frame of the terrain contract (docs/can-contract.md), prints it with the
// receiver's verdict, and prints every gait decision (when it differs from the previous
// one, or every tick with --every-decision) with its reason. The selector runs on a fixed
// tick of the log's or the host's monotonic time, so a silent bus produces the timeout
// decision even when no frame arrives.
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/receiver.hpp"
#include "footing/platform/candump_log.hpp"
#include "footing/tool/run_tool.hpp"
#if FOOTING_GAITSEL_HAVE_SOCKETCAN
#include "footing/hal/socketcan/socketcan_bus.hpp"
#include "footing/platform/monotonic_clock.hpp"
#endif

namespace {

using namespace footing::loco;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

bool parse_ul(const char* s, unsigned long& out, int base) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoul(s, &end, base);
  return errno == 0 && end != s && *end == '\0';
}

struct Options {
  std::string can_iface;
  std::string log_path;
  uint16_t base_id = kDefaultBaseId;
  uint32_t tick_ms = 50;
  bool every_decision = false;
  bool quiet_frames = false;
  bool shape_required = false;
};

void define_options(CLI::App& app, Options& o, std::string& base_id_hex) {
  footing::tool::set_usage(app, "usage: footing-gaitsel (--can IFACE | --log FILE) [options]");
  app.add_option("--can", o.can_iface, "live frames from a SocketCAN interface (can0, vcan0, ...)")
      ->type_name("IFACE");
  app.add_option("--log", o.log_path,
                 "a candump log: '(seconds.micros) iface ID#DATA' per line, as written by 'candump -l' or "
                 "footing-candump; '-' reads standard input")
      ->type_name("FILE");
  app.add_option("--base-id", base_id_hex,
                 "base identifier of the seven messages (base+0..6, default 120; at most 7F9)")
      ->type_name("HEX");
  app.add_option("--tick-ms", o.tick_ms, "selector period in log/monotonic time")
      ->type_name("MS")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_flag("--every-decision", o.every_decision,
               "print the decision at every tick, not only when it changes");
  app.add_flag("--quiet-frames", o.quiet_frames, "do not print decoded frames");
  app.add_flag("--shape-required", o.shape_required,
               "the sender is known to send the shape messages (footing-terrain-2): absent shape is unknown "
               "shape from the start (default: class-only behaviour until the first shape frame)");
}

const char* message_name(MessageKind k) {
  return kMessages[static_cast<uint8_t>(k)].name;
}

void print_step(const char* name, uint16_t mm) {
  if (mm == kStepUnknown_mm) {
    std::printf("%s=unknown", name);
  } else {
    std::printf("%s=%u.%03um", name, mm / 1000U, mm % 1000U);
  }
}

void print_shape(const TerrainShape& m) {
  const char* side[] = {"left", "right"};
  for (unsigned s = 0; s < kSideCount; ++s) {
    const ZoneShape& z = m.zone[s];
    std::printf(" %s=%s:", side[s], to_string(z.negotiability));
    print_step("up", z.step_up_mm);
    std::printf(",");
    print_step("down", z.step_down_mm);
    if (z.slope_deg == kSlopeUnknown_deg) {
      std::printf(",slope=unknown");
    } else {
      std::printf(",slope=%udeg", z.slope_deg);
    }
  }
}

void print_hazard(const TerrainHazard& h) {
  std::printf(" kind=%s", to_string(h.kind));
  if (h.distance_mm == kHazardNoDistance_mm) {
    std::printf(" distance=n/a");
  } else {
    std::printf(" distance=%u.%03um", h.distance_mm / 1000U, h.distance_mm % 1000U);
  }
  std::printf(" searched=%u.%03um ", h.search_range_mm / 1000U, h.search_range_mm % 1000U);
  print_step("height", h.height_mm);
}

void print_zones(const TerrainZones& z) {
  const char* band[] = {"near", "mid", "far"};
  for (unsigned b = 0; b < kBandCount; ++b) {
    std::printf(" %s=%s:%u/%s:%u", band[b], to_string(z.zone[b][0].terrain_class),
                z.zone[b][0].confidence_pct, to_string(z.zone[b][1].terrain_class),
                z.zone[b][1].confidence_pct);
  }
}

void print_change(const TerrainChange& c) {
  if (c.distance_mm == kNoChange_mm) {
    std::printf(" distance=none");
  } else {
    std::printf(" distance=%u.%03um sigma=%u.%03um", c.distance_mm / 1000U, c.distance_mm % 1000U,
                c.distance_sigma_mm / 1000U, c.distance_sigma_mm % 1000U);
  }
  std::printf(" current=%s:%u next=%s:%u", to_string(c.current_class), c.current_confidence_pct,
              to_string(c.next_class), c.next_confidence_pct);
}

void print_status(const PerceptionStatus& s) {
  std::printf(" state=%s laser=%s tilt=%s camera=%s can=%s latency=%ums dropped_scans=%u dropped_frames=%u",
              to_string(s.state), to_string(s.laser), to_string(s.tilt), to_string(s.camera),
              to_string(s.can), s.processing_latency_ms, s.dropped_laser_scans_total,
              s.dropped_camera_frames_total);
}

class Runner {
 public:
  explicit Runner(const Options& o) : opt_(o), rx_(make_config(o)), sel_(make_selector(o)) {}

  void frame(const footing::hal::CanFrame& f, footing::Nanoseconds stamp_ns) {
    const uint32_t now_ms = to_ms(stamp_ns);
    tick_until(stamp_ns);
    if (f.error_frame) {
      ++error_frames_;
      return;
    }
    const RxResult r = rx_.on_frame(f.id, f.extended || f.fd, f.data.data(), f.len, now_ms);
    if (!r.ours) return;
    if (!opt_.quiet_frames) {
      std::printf("%s rx %s ctr=%u %s", stamp(stamp_ns).c_str(), message_name(r.kind),
                  f.len >= 2 ? alive_counter(f.data.data()) : 0U, to_string(r.verdict));
      // Print the signals of a frame that decodes, accepted or not: the verdict says
      // whether the selector may act on it.
      switch (r.kind) {
        case MessageKind::terrain_zones: {
          TerrainZones m;
          if (decode(f.data.data(), f.len, m) == DecodeStatus::ok) print_zones(m);
          break;
        }
        case MessageKind::terrain_change: {
          TerrainChange m;
          if (decode(f.data.data(), f.len, m) == DecodeStatus::ok) print_change(m);
          break;
        }
        case MessageKind::perception_status: {
          PerceptionStatus m;
          if (decode(f.data.data(), f.len, m) == DecodeStatus::ok) print_status(m);
          break;
        }
        case MessageKind::terrain_shape_near:
        case MessageKind::terrain_shape_mid:
        case MessageKind::terrain_shape_far: {
          TerrainShape m;
          const auto band = static_cast<Band>(static_cast<uint8_t>(r.kind) -
                                              static_cast<uint8_t>(MessageKind::terrain_shape_near));
          if (decode(f.data.data(), f.len, band, m) == DecodeStatus::ok) print_shape(m);
          break;
        }
        case MessageKind::terrain_hazard: {
          TerrainHazard m;
          if (decode(f.data.data(), f.len, m) == DecodeStatus::ok) print_hazard(m);
          break;
        }
      }
      std::printf("\n");
    }
    decide(stamp_ns);
  }

  // Runs the selector at every tick up to (not including) stamp_ns.
  void tick_until(footing::Nanoseconds stamp_ns) {
    const footing::Nanoseconds tick_ns = static_cast<footing::Nanoseconds>(opt_.tick_ms) * footing::kNsPerMs;
    if (!started_) {
      started_ = true;
      next_tick_ns_ = stamp_ns;
    }
    if (stamp_ns < last_stamp_ns_) ++stamps_backwards_;
    last_stamp_ns_ = stamp_ns;
    while (next_tick_ns_ < stamp_ns) {
      decide(next_tick_ns_);
      next_tick_ns_ += tick_ns;
    }
  }

  void summary() const {
    std::fprintf(
        stderr,
        "footing-gaitsel: %llu frames not ours, %llu error frames, %llu stamps going back, %u switches\n",
        static_cast<unsigned long long>(rx_.not_ours()), error_frames_, stamps_backwards_, sel_.switches());
    for (uint8_t k = 0; k < kMessageCount; ++k) {
      const ChannelCounters& c = rx_.monitor(static_cast<MessageKind>(k)).counters();
      std::fprintf(stderr,
                   "footing-gaitsel: %s accepted=%u syncing=%u lost=%u repeated=%u out_of_sequence=%u "
                   "wrong_length=%u bad_crc=%u invalid_value=%u timeouts=%u\n",
                   kMessages[k].name, c.accepted, c.syncing, c.lost, c.repeated, c.out_of_sequence,
                   c.wrong_length, c.bad_crc, c.invalid_value, c.timeouts);
    }
  }

 private:
  static ReceiverConfig make_config(const Options& o) {
    ReceiverConfig c;
    c.base_id = o.base_id;
    return c;
  }
  static SelectorConfig make_selector(const Options& o) {
    SelectorConfig c;
    if (o.shape_required) c.shape_mode = ShapeMode::required;
    return c;
  }
  static uint32_t to_ms(footing::Nanoseconds ns) {
    return static_cast<uint32_t>(static_cast<uint64_t>(ns / footing::kNsPerMs) & 0xFFFFFFFFULL);
  }
  static std::string stamp(footing::Nanoseconds ns) {
    char b[32];
    std::snprintf(b, sizeof b, "%lld.%03lld", static_cast<long long>(ns / footing::kNsPerS),
                  static_cast<long long>((ns % footing::kNsPerS) / footing::kNsPerMs));
    return b;
  }

  void decide(footing::Nanoseconds t_ns) {
    const GaitDecision d = sel_.update(rx_, to_ms(t_ns));
    const bool differs = !printed_ || d.active_class != last_.active_class || d.reason != last_.reason ||
                         d.shape != last_.shape || d.params.gait != last_.params.gait;
    if (differs || opt_.every_decision) {
      // " shape=<verdict>" only once the shape rule is in use, so a terrain-1 log reads as before.
      char shape[48] = "";
      if (d.shape != ShapeVerdict::not_used)
        std::snprintf(shape, sizeof shape, " shape=%s", to_string(d.shape));
      std::printf("%s gait %s class=%s reason=%s desired=%s/%u%% step=%.3fm duty=%.2f speed<=%.2fm/s%s%s\n",
                  stamp(t_ns).c_str(), to_string(d.params.gait),
                  d.fallback ? "fallback" : to_string(d.active_class), to_string(d.reason),
                  to_string(d.desired_class), d.desired_confidence_pct,
                  static_cast<double>(d.params.step_height_m), static_cast<double>(d.params.duty_factor),
                  static_cast<double>(d.params.speed_limit_m_per_s), shape, d.changed ? " CHANGED" : "");
      printed_ = true;
      last_ = d;
    }
  }

  Options opt_;
  TerrainReceiver rx_;
  GaitSelector sel_;
  bool started_ = false;
  footing::Nanoseconds next_tick_ns_ = 0;
  footing::Nanoseconds last_stamp_ns_ = 0;
  unsigned long long stamps_backwards_ = 0;
  unsigned long long error_frames_ = 0;
  bool printed_ = false;
  GaitDecision last_{};
};

int run_log(const Options& o) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (o.log_path != "-") {
    file.open(o.log_path);
    if (!file) {
      std::fprintf(stderr, "footing-gaitsel: cannot read %s: %s\n", o.log_path.c_str(), std::strerror(errno));
      return 1;
    }
    in = &file;
  }
  Runner run(o);
  std::string line;
  unsigned long line_no = 0;
  unsigned long malformed = 0;
  unsigned long remote = 0;
  while (std::getline(*in, line)) {
    ++line_no;
    if (line.empty() || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto rec = footing::platform::parse_candump_line(line);
    if (!rec) {
      ++malformed;
      std::fprintf(stderr, "footing-gaitsel: %s:%lu: not a candump log line (%s), skipped: %s\n",
                   o.log_path.c_str(), line_no, std::string(footing::to_string(rec.error())).c_str(),
                   line.c_str());
      continue;
    }
    if (rec->remote) {
      ++remote;
      continue;
    }
    run.frame(rec->frame, rec->stamp_ns);
  }
  run.summary();
  std::fprintf(stderr, "footing-gaitsel: %lu lines, %lu malformed (skipped), %lu remote requests (skipped)\n",
               line_no, malformed, remote);
  std::fflush(stdout);
  return malformed != 0 ? 1 : 0;
}

int run_can(const Options& o) {
#if FOOTING_GAITSEL_HAVE_SOCKETCAN
  footing::hal::SocketCanConfig config;
  config.interface = o.can_iface;
  config.enable_fd = false;
  footing::hal::SocketCanBus bus(config);
  if (auto st = bus.open(); !st) {
    std::fprintf(stderr, "footing-gaitsel: cannot open %s: %s\n", o.can_iface.c_str(),
                 std::string(footing::to_string(st.error())).c_str());
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const footing::platform::MonotonicClock clock;
  Runner run(o);
  const footing::Nanoseconds tick_ns = static_cast<footing::Nanoseconds>(o.tick_ms) * footing::kNsPerMs;
  int status = 0;
  while (g_stop == 0) {
    footing::hal::CanFrame frame;
    auto got = bus.receive(frame, tick_ns);
    if (!got) {
      std::fprintf(stderr, "footing-gaitsel: %s: %s\n", o.can_iface.c_str(),
                   std::string(footing::to_string(got.error())).c_str());
      status = 1;
      break;
    }
    if (*got) {
      run.frame(frame, frame.stamp_ns);
    } else {
      run.tick_until(clock.now_ns());
    }
    std::fflush(stdout);
  }
  run.summary();
  const auto c = bus.counters();
  std::fprintf(stderr, "footing-gaitsel: %s: %llu frames, %llu dropped by the kernel\n", o.can_iface.c_str(),
               static_cast<unsigned long long>(c.rx_ok), static_cast<unsigned long long>(c.rx_overflow));
  return status;
#else
  std::fprintf(stderr,
               "footing-gaitsel: --can %s: built without SocketCAN (hal/socketcan absent); use --log\n",
               o.can_iface.c_str());
  return 1;
#endif
}

int run(Options& o, const std::string& base_id_hex) {
  if (!base_id_hex.empty()) {
    unsigned long v = 0;
    if (!parse_ul(base_id_hex.c_str(), v, 16) || v > kMaxStandardId - (kMessageCount - 1)) {
      throw footing::tool::UsageError("--base-id wants a hex id 0..7F9 (seven ids must fit 11 bits), got '" +
                                      base_id_hex + "'");
    }
    o.base_id = static_cast<uint16_t>(v);
  }
  if (o.can_iface.empty() == o.log_path.empty()) {
    throw footing::tool::UsageError("give exactly one of --can IFACE or --log FILE");
  }
  return o.log_path.empty() ? run_can(o) : run_log(o);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string base_id_hex;
  return footing::tool::run_tool(
      argc, argv, "footing-gaitsel",
      "Decodes the Footing terrain messages (TerrainZones, TerrainChange, PerceptionStatus and the "
      "footing-terrain-2 shape messages TerrainShapeNear/Mid/Far, TerrainHazard; locomotion_if/footing.dbc) "
      "and "
      "runs the reference gait selector on them; give exactly one of --can or --log.\nOutput, one line "
      "each:\n"
      "  <t_s> rx <Message> ctr=<n> <verdict> <signals...>   a frame of ours\n"
      "  <t_s> gait <gait> class=<c> reason=<r> desired=<c>/<pct>% step=<m> duty=<f> speed<=<m/s> "
      "[shape=<verdict>] [CHANGED]\n"
      "Gaits: trot, walk, crawl (the fallback), high_step (before a climbable step or rough ground), stand "
      "(stopped before a gap, an obstacle or a step it cannot climb). shape= appears once the shape rule is "
      "in "
      "use (the first shape frame, or --shape-required): clear, unknown (fallback gait), high_step, stop.\n"
      "Malformed log lines are reported on standard error with their line number and counted (exit status "
      "1). "
      "A summary with every counter goes to standard error at the end.",
      [&](CLI::App& app) { define_options(app, o, base_id_hex); }, [&] { return run(o, base_id_hex); });
}
