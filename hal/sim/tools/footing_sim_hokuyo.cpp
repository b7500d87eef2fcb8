// footing-sim-hokuyo: serve the simulated SCIP 2.0 sensor on a pty or a loopback TCP
// port, so footing-scan (or any SCIP client) can be tried without hardware.
#include <poll.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "footing/hal/sim/sim_scip_server.hpp"

using namespace footing;
using namespace footing::hal::sim;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: footing-sim-hokuyo (--pty LINK | --tcp PORT) [--port-file FILE] [--duration-s S]\n"
    "                          [--stamp-start MS] [--no-tm] [--fault-every K]\n"
    "\n"
    "Serves a simulated UTM-30LX speaking SCIP 2.0 until Ctrl-C (or --duration-s).\n"
    "  --pty LINK        create a pseudo-terminal and a symlink LINK to it (use it as\n"
    "                    footing-scan --device LINK)\n"
    "  --tcp PORT        listen on 127.0.0.1:PORT (0: any free port)\n"
    "  --port-file FILE  write the TCP port number to FILE once listening\n"
    "  --duration-s S    stop after S seconds\n"
    "  --stamp-start MS  sensor clock at start (16777000 shows the 24-bit wrap soon)\n"
    "  --no-tm           refuse TM (time sync) with 0E, like older firmware\n"
    "  --fault-every K   corrupt every K-th scan: a flipped bit, a bad checksum, a\n"
    "                    truncated line, in turn\n"
    "On exit it prints what it sent and injected on stderr.\n";

std::optional<long> to_long(const char* s) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0') return std::nullopt;
  return v;
}

int usage_error(const char* msg) {
  std::fprintf(stderr, "footing-sim-hokuyo: %s\n(see footing-sim-hokuyo --help)\n", msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string pty, port_file;
  std::optional<long> tcp;
  long duration_s = 0, fault_every = 0;
  SimSensorModel model;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "footing-sim-hokuyo: %s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    auto number = [&]() -> long {
      const auto v = to_long(value());
      if (!v || *v < 0) {
        std::fprintf(stderr, "footing-sim-hokuyo: %s needs a number >= 0\n", argv[i - 1]);
        std::exit(2);
      }
      return *v;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--pty") {
      pty = value();
    } else if (a == "--tcp") {
      tcp = number();
      if (*tcp > 65535) return usage_error("--tcp port must be 0..65535");
    } else if (a == "--port-file") {
      port_file = value();
    } else if (a == "--duration-s") {
      duration_s = number();
    } else if (a == "--stamp-start") {
      model.initial_stamp_ms = static_cast<std::uint32_t>(number() & 0xFFFFFF);
    } else if (a == "--no-tm") {
      model.has_tm = false;
    } else if (a == "--fault-every") {
      fault_every = number();
    } else {
      std::fprintf(stderr, "footing-sim-hokuyo: unknown argument '%s'\n(see footing-sim-hokuyo --help)\n", argv[i]);
      return 2;
    }
  }
  if (pty.empty() == !tcp.has_value()) return usage_error("give exactly one of --pty or --tcp");

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  PatternRangeSource source;
  SimScipSensor sensor(model, source);
  auto server = tcp ? SimScipServer::serve_tcp(sensor, static_cast<std::uint16_t>(*tcp))
                    : SimScipServer::serve_pty(sensor, pty);
  if (!server) {
    std::fprintf(stderr, "footing-sim-hokuyo: cannot serve: %s (%s)\n", std::string(to_string(server.error())).c_str(),
                 std::strerror(errno));
    return 1;
  }
  if (tcp) {
    std::fprintf(stderr, "footing-sim-hokuyo: listening on 127.0.0.1:%u\n", (*server)->port());
    if (!port_file.empty()) {
      // Written to a temporary name and renamed, so a reader never sees half a number.
      const std::string tmp = port_file + ".tmp";
      std::FILE* f = std::fopen(tmp.c_str(), "w");
      if (f == nullptr || std::fprintf(f, "%u\n", (*server)->port()) < 0 || std::fclose(f) != 0 ||
          std::rename(tmp.c_str(), port_file.c_str()) != 0) {
        std::fprintf(stderr, "footing-sim-hokuyo: cannot write %s\n", port_file.c_str());
        return 1;
      }
    }
  } else {
    std::fprintf(stderr, "footing-sim-hokuyo: serving on %s\n", pty.c_str());
  }
  const SimFault cycle[] = {SimFault::flip_data_byte, SimFault::bad_checksum, SimFault::truncate_line};
  std::uint64_t injected = 0;
  long ticks = 0;
  while (g_stop == 0 && (duration_s == 0 || ticks < duration_s * 50)) {
    pollfd none{};
    ::poll(&none, 0, 20);  // the server thread does the work; this loop only watches
    ++ticks;
    if (fault_every > 0) {
      (*server)->with_sensor([&](SimScipSensor& s) {
        const std::uint64_t due = s.counters().scans_sent / static_cast<std::uint64_t>(fault_every);
        while (injected < due) s.inject(cycle[injected++ % 3]);
      });
    }
  }
  (*server)->stop();
  const auto c = sensor.counters();
  std::fprintf(stderr, "footing-sim-hokuyo: %llu commands, %llu scans sent, %llu faults injected, %llu unknown commands\n",
               static_cast<unsigned long long>(c.commands), static_cast<unsigned long long>(c.scans_sent),
               static_cast<unsigned long long>(c.faults_injected), static_cast<unsigned long long>(c.unknown_commands));
  return 0;
}
