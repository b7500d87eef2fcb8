// footing-scan: read scans from a Hokuyo (USB serial or TCP) and write them as CSV or PCD,
// like the vendor's sample programs. See --help and docs/file-formats.md.
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/platform/monotonic_clock.hpp"
#include "footing/tool/run_tool.hpp"

using namespace footing;
using namespace footing::hal::hokuyo;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

struct Options {
  std::string device, host, out;
  bool info = false;
  bool distance_only = false;
  long count = 0;
  long timeout_s = 0;
  HokuyoConfig cfg;
};

void define_options(CLI::App& app, Options& o) {
  tool::set_usage(app,
                  "usage: footing-scan (--device PATH | --host HOST[:PORT]) [--info] [--count N]\n"
                  "                    [--distance-only] [--first STEP --last STEP] [--cluster N]\n"
                  "                    [--out FILE.csv|FILE.pcd] [--timeout-s S]");
  app.add_option("--device", o.device, "USB serial device, e.g. /dev/ttyACM0")->type_name("PATH");
  app.add_option("--host", o.host, "Ethernet model (default port 10940), e.g. 192.168.0.10")
      ->type_name("HOST[:PORT]");
  app.add_flag("--info", o.info,
               "print the VV, PP and II fields; exits after that unless --count or --out is given too");
  app.add_option("--count", o.count, "exit 0 once N good scans are written (default: until Ctrl-C)")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  app.add_flag("--distance-only", o.distance_only, "MD instead of ME (no intensity)");
  app.add_option("--first", o.cfg.first_step, "first step of the angular window (default AMIN; with --last)")
      ->type_name("STEP");
  app.add_option("--last", o.cfg.last_step, "last step of the angular window (default AMAX; with --first)")
      ->type_name("STEP");
  app.add_option("--cluster", o.cfg.cluster, "merge N adjacent steps into one value")
      ->type_name("N")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  app.add_option("--out", o.out,
                 ".csv: one row per step of every scan; .pcd: the last scan as a PCL point cloud (x y z "
                 "intensity in the scan plane). Default: CSV on stdout")
      ->type_name("FILE.csv|FILE.pcd");
  app.add_option("--timeout-s", o.timeout_s, "give up (exit 1) after S seconds without reaching --count")
      ->type_name("S")
      ->check(CLI::PositiveNumber);
}

std::optional<long> to_long(const char* s) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0') return std::nullopt;
  return v;
}

void print_info(const SensorInfo& i) {
  std::printf("VEND: %s\nPROD: %s\nFIRM: %s\nPROT: %s\nSERI: %s\n", i.vendor.c_str(), i.product.c_str(),
              i.firmware.c_str(), i.protocol.c_str(), i.serial.c_str());
  std::printf("MODL: %s\nDMIN: %u\nDMAX: %u\nARES: %u\nAMIN: %u\nAMAX: %u\nAFRT: %u\nSCAN: %u\n",
              i.model.c_str(), i.dmin_mm, i.dmax_mm, i.ares, i.amin, i.amax, i.afrt, i.scan_rpm);
  std::printf("LASR: %s\nSCSP: %s\nMESM: %s\nSBPS: %s\nTIME: %s\nSTAT: %s\n", i.laser.c_str(),
              i.speed.c_str(), i.mode.c_str(), i.bitrate.c_str(), i.time.c_str(), i.state.c_str());
}

void write_csv_rows(std::FILE* f, const LaserScan& s) {
  for (std::size_t i = 0; i < s.steps.size(); ++i) {
    const LaserStep& st = s.steps[i];
    std::fprintf(f, "%llu,%u,%.6f,", static_cast<unsigned long long>(s.scan_index), st.step,
                 static_cast<double>(st.angle_rad));
    if (st.valid()) {
      std::fprintf(f, "%.3f,,", static_cast<double>(st.range_m));
    } else {
      std::fprintf(f, ",%u,", range_code(st));
    }
    if (!std::isnan(st.intensity)) std::fprintf(f, "%.0f", static_cast<double>(st.intensity));
    std::fprintf(f, ",%lld,%lld\n", static_cast<long long>(s.sensor_stamp_ms),
                 static_cast<long long>(s.step_stamp_ns(i)));
  }
}

bool write_pcd(const std::string& path, const LaserScan& s) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const std::size_t n = s.steps.size();
  std::fprintf(f,
               "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
               "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH %zu\nHEIGHT 1\n"
               "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA ascii\n",
               n, n);
  for (const LaserStep& st : s.steps) {
    if (!st.valid()) {
      std::fprintf(f, "nan nan nan nan\n");
      continue;
    }
    const double r = static_cast<double>(st.range_m);
    const double a = static_cast<double>(st.angle_rad);
    const double in = std::isnan(st.intensity) ? 0.0 : static_cast<double>(st.intensity);
    std::fprintf(f, "%.4f %.4f 0 %.0f\n", r * std::cos(a), r * std::sin(a), in);
  }
  return std::fclose(f) == 0;
}

int scan(Options& o) {
  std::string& device = o.device;
  std::string& host = o.host;
  const std::string& out = o.out;
  const bool info = o.info;
  const long count = o.count;
  const long timeout_s = o.timeout_s;
  HokuyoConfig& cfg = o.cfg;
  cfg.with_intensity = !o.distance_only;
  std::uint16_t port = TcpTransport::kDefaultPort;
  if (const auto colon = host.rfind(':'); colon != std::string::npos) {
    const auto p = to_long(host.c_str() + colon + 1);
    if (!p || *p <= 0 || *p > 65535) throw tool::UsageError("bad port in --host");
    port = static_cast<std::uint16_t>(*p);
    host.resize(colon);
  }
  if (device.empty() == host.empty()) throw tool::UsageError("give exactly one of --device or --host");
  if (cfg.first_step.has_value() != cfg.last_step.has_value())
    throw tool::UsageError("--first and --last go together");
  const bool pcd = out.size() > 4 && out.compare(out.size() - 4, 4, ".pcd") == 0;
  const bool csv = !pcd;
  if (!out.empty() && !pcd && !(out.size() > 4 && out.compare(out.size() - 4, 4, ".csv") == 0)) {
    throw tool::UsageError("--out must end in .csv or .pcd");
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::unique_ptr<ByteTransport> transport;
  if (!device.empty()) {
    transport = std::make_unique<SerialTransport>(device);
  } else {
    transport = std::make_unique<TcpTransport>(host, port);
  }
  const std::string where = transport->describe();
  platform::MonotonicClock clock;
  HokuyoScanner scanner(std::move(transport), clock, cfg);
  if (auto s = scanner.start(); !s) {
    const auto st = scanner.last_status_error();
    std::fprintf(stderr, "footing-scan: cannot start %s: %s", where.c_str(),
                 std::string(to_string(s.error())).c_str());
    if (st.code[0] != 0) {
      std::fprintf(stderr, " (sensor answered %c%c to %c%c: %s)", st.code[0], st.code[1], st.cmd[0],
                   st.cmd[1], std::string(st.name).c_str());
    }
    std::fprintf(stderr, "\n");
    return 1;
  }
  if (info) {
    print_info(scanner.info());
    if (count == 0 && out.empty()) {
      scanner.stop();
      return 0;
    }
  }

  std::FILE* f = stdout;
  if (csv && !out.empty()) {
    f = std::fopen(out.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "footing-scan: cannot write %s: %s\n", out.c_str(), std::strerror(errno));
      return 1;
    }
  }
  if (csv) std::fprintf(f, "scan,step,angle_rad,range_m,error_code,intensity,sensor_time_ms,host_time_ns\n");

  LaserScan scan;
  scan.steps.reserve(cfg.max_steps);
  LaserScan last;
  last.steps.reserve(cfg.max_steps);
  long written = 0;
  const Nanoseconds give_up = timeout_s > 0 ? clock.now_ns() + timeout_s * kNsPerS : 0;
  int rc = 0;
  while (g_stop == 0 && (count == 0 || written < count)) {
    if (give_up != 0 && clock.now_ns() > give_up) {
      std::fprintf(stderr, "footing-scan: timed out after %ld s with %ld of %ld scans\n", timeout_s, written,
                   count);
      rc = 1;
      break;
    }
    auto r = scanner.read_scan(scan, 200 * kNsPerMs);
    if (!r) continue;  // reconnecting; counted by the driver
    if (!*r) continue;
    if (csv) write_csv_rows(f, scan);
    if (pcd) std::swap(last, scan);
    ++written;
  }
  scanner.stop();
  if (csv && f != stdout && std::fclose(f) != 0) rc = 1;
  if (csv && f == stdout) std::fflush(f);
  if (pcd && written > 0 && !write_pcd(out, last)) {
    std::fprintf(stderr, "footing-scan: cannot write %s\n", out.c_str());
    rc = 1;
  }
  const auto c = scanner.counters();
  std::fprintf(
      stderr,
      "footing-scan: %ld scans written; dropped scans %llu, bad checksums %llu, truncated lines %llu, "
      "status errors %llu, reconnects %llu, timeouts %llu, frozen stamps %llu\n",
      written, static_cast<unsigned long long>(c.scans_dropped),
      static_cast<unsigned long long>(c.bad_checksums), static_cast<unsigned long long>(c.truncated_lines),
      static_cast<unsigned long long>(c.status_errors), static_cast<unsigned long long>(c.reconnects),
      static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.frozen_stamps));
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, "footing-scan",
      "Reads scans from a Hokuyo laser scanner speaking SCIP 2.0 (UTM-30LX and kin): give exactly one of "
      "--device or --host. On exit it reports scans written, dropped lines and reconnects on stderr.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return scan(o); });
}
