// footing-candump: prints or logs the frames on a SocketCAN interface in candump's log
// format (docs/file-formats.md, "candump logs"), through Footing's SocketCAN driver.

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "footing/hal/socketcan/socketcan_bus.hpp"
#include "footing/platform/candump_log.hpp"
#include "footing/tool/run_tool.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

bool parse_u64(const char* s, unsigned long long& out, int base) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoull(s, &end, base);
  return errno == 0 && end != s && *end == '\0';
}

struct Options {
  footing::hal::SocketCanConfig config;
  std::string log_path;
  unsigned long long count = 0;
  unsigned long long timeout_ms = 0;
  std::vector<std::string> filters;
  bool no_errors = false;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("IFACE", o.config.interface, "the SocketCAN interface (e.g. can0, vcan0)")->required();
  app.add_option("--log", o.log_path, "write the lines to FILE instead of standard output")
      ->type_name("FILE");
  app.add_option("--count", o.count, "exit after N frames (error frames included)")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  app.add_option("--timeout-ms", o.timeout_ms, "exit with status 3 when no frame arrives for MS milliseconds")
      ->type_name("MS")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--filter", o.filters,
         "receive only ids with (id & MASK) == (ID & MASK), hex; an ID of more than 3 digits is a 29-bit "
         "id. Repeatable.")
      ->type_name("ID:MASK")
      ->allow_extra_args(false);  // one ID:MASK per --filter, so IFACE after it stays IFACE
  app.add_flag("--no-errors", o.no_errors, "do not receive controller error frames");
}

int dump(Options& o) {
  footing::hal::SocketCanConfig& config = o.config;
  const std::string& log_path = o.log_path;
  const unsigned long long count = o.count;
  const unsigned long long timeout_ms = o.timeout_ms;
  for (const std::string& spec : o.filters) {
    const auto colon = spec.find(':');
    unsigned long long id = 0;
    unsigned long long mask = 0;
    if (colon == std::string::npos || !parse_u64(spec.substr(0, colon).c_str(), id, 16) ||
        !parse_u64(spec.substr(colon + 1).c_str(), mask, 16) || id > 0x1FFFFFFFULL) {
      throw footing::tool::UsageError("--filter wants ID:MASK in hex, got '" + spec + "'");
    }
    config.filters.push_back(
        {static_cast<std::uint32_t>(id), static_cast<std::uint32_t>(mask), colon > 3, false});
  }
  if (o.no_errors) config.receive_error_frames = false;
  config.enable_fd = true;

  std::FILE* out = stdout;
  if (!log_path.empty()) {
    out = std::fopen(log_path.c_str(), "w");
    if (out == nullptr) {
      std::fprintf(stderr, "footing-candump: cannot write %s: %s\n", log_path.c_str(), std::strerror(errno));
      return 1;
    }
  }
  footing::hal::SocketCanBus bus(config);
  if (auto st = bus.open(); !st) {
    std::fprintf(stderr, "footing-candump: cannot open %s: %s\n", config.interface.c_str(),
                 std::string(footing::to_string(st.error())).c_str());
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  int status = 0;
  unsigned long long frames = 0;
  footing::hal::CanBusState last_state = bus.state();
  footing::Nanoseconds idle_ns = 0;
  constexpr footing::Nanoseconds kSliceNs = 100 * footing::kNsPerMs;
  while (g_stop == 0 && (count == 0 || frames < count)) {
    footing::hal::CanFrame frame;
    auto got = bus.receive(frame, kSliceNs);
    if (!got) {
      std::fprintf(stderr, "footing-candump: %s: %s\n", config.interface.c_str(),
                   std::string(footing::to_string(got.error())).c_str());
      status = 1;
      break;
    }
    if (!*got) {
      idle_ns += kSliceNs;
      if (timeout_ms != 0 && idle_ns >= static_cast<footing::Nanoseconds>(timeout_ms) * footing::kNsPerMs) {
        std::fprintf(stderr, "footing-candump: no frame for %llu ms\n", timeout_ms);
        status = 3;
        break;
      }
      continue;
    }
    idle_ns = 0;
    ++frames;
    const std::string line = footing::platform::format_candump_line(frame, config.interface, frame.stamp_ns);
    std::fprintf(out, "%s\n", line.c_str());
    std::fflush(out);  // a line is complete on disk as soon as it is printed
    if (bus.state() != last_state) {
      std::fprintf(stderr, "footing-candump: %s bus state %s -> %s\n", config.interface.c_str(),
                   footing::hal::to_string(last_state), footing::hal::to_string(bus.state()));
      last_state = bus.state();
    }
  }
  if (out != stdout && std::fclose(out) != 0) {
    std::fprintf(stderr, "footing-candump: writing %s failed: %s\n", log_path.c_str(), std::strerror(errno));
    status = 1;
  }
  const auto c = bus.counters();
  std::fprintf(stderr,
               "footing-candump: %llu frames (%llu data, %llu error), %llu dropped by the kernel, "
               "%llu bus-off, %llu recoveries, state %s\n",
               frames, static_cast<unsigned long long>(c.rx_ok),
               static_cast<unsigned long long>(c.error_frames),
               static_cast<unsigned long long>(c.rx_overflow), static_cast<unsigned long long>(c.bus_off),
               static_cast<unsigned long long>(c.recoveries), footing::hal::to_string(bus.state()));
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-candump",
      "Prints every frame received on the SocketCAN interface IFACE as a candump log line '(seconds.micros) "
      "IFACE ID#DATA' (stamps: the host's monotonic clock). Bus state changes and a summary (frames, error "
      "frames, kernel drops, bus-off entries and recoveries) go to standard error. Exit status 3: timeout "
      "(--timeout-ms).",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return dump(o); });
}
