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
#include "footing/tool/run_tool.hpp"

using namespace footing;
using namespace footing::hal::sim;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

struct Options {
  std::string pty, port_file;
  std::optional<long> tcp;
  long duration_s = 0, fault_every = 0;
  std::optional<long> stamp_start_ms;
  bool no_tm = false;
};

void define_options(CLI::App& app, Options& o) {
  tool::set_usage(app,
                  "usage: footing-sim-hokuyo (--pty LINK | --tcp PORT) [--port-file FILE] [--duration-s S]\n"
                  "                          [--stamp-start MS] [--no-tm] [--fault-every K]");
  app.add_option("--pty", o.pty,
                 "create a pseudo-terminal and a symlink LINK to it (use it as footing-scan --device LINK)")
      ->type_name("LINK");
  app.add_option("--tcp", o.tcp, "listen on 127.0.0.1:PORT (0: any free port)")
      ->type_name("PORT")
      ->check(CLI::Range(0, 65535));
  app.add_option("--port-file", o.port_file, "write the TCP port number to FILE once listening")
      ->type_name("FILE");
  app.add_option("--duration-s", o.duration_s, "stop after S seconds")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stamp-start", o.stamp_start_ms,
                 "sensor clock at start (16777000 shows the 24-bit wrap soon)")
      ->type_name("MS")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-tm", o.no_tm, "refuse TM (time sync) with 0E, like older firmware");
  app.add_option("--fault-every", o.fault_every,
                 "corrupt every K-th scan: a flipped bit, a bad checksum, a truncated line, in turn")
      ->type_name("K")
      ->check(CLI::NonNegativeNumber);
}

int serve(const Options& o) {
  const std::string& pty = o.pty;
  const std::string& port_file = o.port_file;
  const std::optional<long>& tcp = o.tcp;
  const long duration_s = o.duration_s, fault_every = o.fault_every;
  SimSensorModel model;
  if (o.stamp_start_ms) model.initial_stamp_ms = static_cast<std::uint32_t>(*o.stamp_start_ms & 0xFFFFFF);
  if (o.no_tm) model.has_tm = false;
  if (pty.empty() == !tcp.has_value()) throw tool::UsageError("give exactly one of --pty or --tcp");

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  PatternRangeSource source;
  SimScipSensor sensor(model, source);
  auto server = tcp ? SimScipServer::serve_tcp(sensor, static_cast<std::uint16_t>(*tcp))
                    : SimScipServer::serve_pty(sensor, pty);
  if (!server) {
    std::fprintf(stderr, "footing-sim-hokuyo: cannot serve: %s (%s)\n",
                 std::string(to_string(server.error())).c_str(), std::strerror(errno));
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
  std::fprintf(
      stderr,
      "footing-sim-hokuyo: %llu commands, %llu scans sent, %llu faults injected, %llu unknown commands\n",
      static_cast<unsigned long long>(c.commands), static_cast<unsigned long long>(c.scans_sent),
      static_cast<unsigned long long>(c.faults_injected),
      static_cast<unsigned long long>(c.unknown_commands));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, "footing-sim-hokuyo",
      "Serves a simulated UTM-30LX speaking SCIP 2.0 until Ctrl-C (or --duration-s), on a pty (--pty) or a "
      "loopback TCP port (--tcp): give exactly one. On exit it prints what it sent and injected on stderr.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return serve(o); });
}
