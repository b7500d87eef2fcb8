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

using namespace footing;
using namespace footing::hal::hokuyo;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: footing-scan (--device PATH | --host HOST[:PORT]) [--info] [--count N]\n"
    "                    [--distance-only] [--first STEP --last STEP] [--cluster N]\n"
    "                    [--out FILE.csv|FILE.pcd] [--timeout-s S]\n"
    "\n"
    "Reads scans from a Hokuyo laser scanner speaking SCIP 2.0 (UTM-30LX and kin).\n"
    "  --device PATH      USB serial device, e.g. /dev/ttyACM0\n"
    "  --host HOST[:PORT] Ethernet model (default port 10940), e.g. 192.168.0.10\n"
    "  --info             print the VV, PP and II fields; exits after that unless\n"
    "                     --count or --out is given too\n"
    "  --count N          exit 0 once N good scans are written (default: until Ctrl-C)\n"
    "  --distance-only    MD instead of ME (no intensity)\n"
    "  --first/--last     angular window in sensor steps (default AMIN..AMAX)\n"
    "  --cluster N        merge N adjacent steps into one value (default 1)\n"
    "  --out FILE         .csv: one row per step of every scan; .pcd: the last scan as a\n"
    "                     PCL point cloud (x y z intensity in the scan plane). Default:\n"
    "                     CSV on stdout\n"
    "  --timeout-s S      give up (exit 1) after S seconds without reaching --count\n"
    "On exit it reports scans written, dropped lines and reconnects on stderr.\n"
    "Exit status: 0 done, 1 sensor or I/O failure, 2 bad usage.\n";

int usage_error(const char* msg) {
  std::fprintf(stderr, "footing-scan: %s\n(see footing-scan --help)\n", msg);
  return 2;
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
  std::printf("LASR: %s\nSCSP: %s\nMESM: %s\nSBPS: %s\nTIME: %s\nSTAT: %s\n", i.laser.c_str(), i.speed.c_str(),
              i.mode.c_str(), i.bitrate.c_str(), i.time.c_str(), i.state.c_str());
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

}  // namespace

int main(int argc, char** argv) {
  std::string device, host, out;
  std::uint16_t port = TcpTransport::kDefaultPort;
  bool info = false;
  long count = 0;
  long timeout_s = 0;
  HokuyoConfig cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "footing-scan: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--device") {
      device = value("--device");
    } else if (a == "--host") {
      host = value("--host");
      if (const auto colon = host.rfind(':'); colon != std::string::npos) {
        const auto p = to_long(host.c_str() + colon + 1);
        if (!p || *p <= 0 || *p > 65535) return usage_error("bad port in --host");
        port = static_cast<std::uint16_t>(*p);
        host.resize(colon);
      }
    } else if (a == "--info") {
      info = true;
    } else if (a == "--count") {
      const auto v = to_long(value("--count"));
      if (!v || *v <= 0) return usage_error("--count needs a positive number");
      count = *v;
    } else if (a == "--distance-only") {
      cfg.with_intensity = false;
    } else if (a == "--first" || a == "--last" || a == "--cluster") {
      const auto v = to_long(value(argv[i]));
      if (!v || *v < 0 || *v > 65535) return usage_error("bad step number");
      if (a == "--first") cfg.first_step = static_cast<std::uint16_t>(*v);
      if (a == "--last") cfg.last_step = static_cast<std::uint16_t>(*v);
      if (a == "--cluster") {
        if (*v < 1 || *v > 99) return usage_error("--cluster must be 1..99");
        cfg.cluster = static_cast<std::uint16_t>(*v);
      }
    } else if (a == "--out") {
      out = value("--out");
    } else if (a == "--timeout-s") {
      const auto v = to_long(value("--timeout-s"));
      if (!v || *v <= 0) return usage_error("--timeout-s needs a positive number");
      timeout_s = *v;
    } else {
      std::fprintf(stderr, "footing-scan: unknown argument '%s'\n(see footing-scan --help)\n", argv[i]);
      return 2;
    }
  }
  if (device.empty() == host.empty()) return usage_error("give exactly one of --device or --host");
  if (cfg.first_step.has_value() != cfg.last_step.has_value()) return usage_error("--first and --last go together");
  const bool pcd = out.size() > 4 && out.compare(out.size() - 4, 4, ".pcd") == 0;
  const bool csv = !pcd;
  if (!out.empty() && !pcd && !(out.size() > 4 && out.compare(out.size() - 4, 4, ".csv") == 0)) {
    return usage_error("--out must end in .csv or .pcd");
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
    std::fprintf(stderr, "footing-scan: cannot start %s: %s", where.c_str(), std::string(to_string(s.error())).c_str());
    if (st.code[0] != 0) {
      std::fprintf(stderr, " (sensor answered %c%c to %c%c: %s)", st.code[0], st.code[1], st.cmd[0], st.cmd[1],
                   std::string(st.name).c_str());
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
      std::fprintf(stderr, "footing-scan: timed out after %ld s with %ld of %ld scans\n", timeout_s, written, count);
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
  std::fprintf(stderr,
               "footing-scan: %ld scans written; dropped scans %llu, bad checksums %llu, truncated lines %llu, "
               "status errors %llu, reconnects %llu, timeouts %llu, frozen stamps %llu\n",
               written, static_cast<unsigned long long>(c.scans_dropped),
               static_cast<unsigned long long>(c.bad_checksums), static_cast<unsigned long long>(c.truncated_lines),
               static_cast<unsigned long long>(c.status_errors), static_cast<unsigned long long>(c.reconnects),
               static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.frozen_stamps));
  return rc;
}
