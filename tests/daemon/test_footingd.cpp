// The footingd program as a child process: clean exit 0 on SIGTERM and SIGINT with
// READY=1/STOPPING=1 and the stopping log line, --check-config, --help, --record and
// --replay. Waits are bounded polls on the child's pipes, never sleeps.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "footing/platform/record.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";
constexpr int kTimeoutMs = 30000;  // generous: qemu-user runs the cross build

std::vector<std::string> command(std::vector<std::string> args) {
  std::vector<std::string> cmd;
  const std::string emulator = FOOTINGD_EMULATOR;  // "" or "qemu-aarch64|-L|/usr/..."
  std::size_t start = 0;
  while (start < emulator.size()) {
    const std::size_t end = emulator.find('|', start);
    cmd.push_back(emulator.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  cmd.push_back(FOOTINGD_PATH);
  for (auto& a : args) cmd.push_back(std::move(a));
  return cmd;
}

struct Child {
  pid_t pid = -1;
  int out = -1, err = -1;
  std::string out_text, err_text;
  std::optional<int> status;

  Child(std::vector<std::string> args, const std::string& notify_socket = "") {
    int o[2], e[2];
    REQUIRE(::pipe2(o, O_CLOEXEC) == 0);
    REQUIRE(::pipe2(e, O_CLOEXEC) == 0);
    const auto cmd = command(std::move(args));
    pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::dup2(o[1], 1);
      ::dup2(e[1], 2);
      if (!notify_socket.empty()) ::setenv("NOTIFY_SOCKET", notify_socket.c_str(), 1);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      std::vector<char*> argv;
      for (const auto& c : cmd) argv.push_back(const_cast<char*>(c.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(o[1]);
    ::close(e[1]);
    out = o[0];
    err = e[0];
  }
  ~Child() {
    if (!status && pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
    ::close(out);
    ::close(err);
  }
  // Reads the pipes until `pred` holds or the timeout passes.
  template <typename Pred>
  bool pump_until(Pred pred, int timeout_ms = kTimeoutMs) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!pred()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd fds[2] = {{out, POLLIN, 0}, {err, POLLIN, 0}};
      if (::poll(fds, 2, static_cast<int>(std::min<long long>(left.count(), 100))) < 0) return false;
      bool eof = true;
      for (int i = 0; i < 2; ++i) {
        if (fds[i].revents == 0) {
          eof = false;
          continue;
        }
        char buf[4096];
        const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
        if (n > 0) {
          (i == 0 ? out_text : err_text).append(buf, static_cast<std::size_t>(n));
          eof = false;
        }
      }
      if (eof && reap(false)) return pred();
    }
    return true;
  }
  bool reap(bool block) {
    if (status) return true;
    int s = 0;
    const pid_t r = ::waitpid(pid, &s, block ? 0 : WNOHANG);
    if (r == pid) status = s;
    return status.has_value();
  }
  // Waits (bounded) for the exit; returns the exit status or -1.
  int wait_exit() {
    pump_until([&] { return reap(false); });
    if (!status) return -1;
    pump_until([] { return false; }, 200);  // drain what is left after exit
    return WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
  }
};

struct FakeSystemd {
  int fd = -1;
  std::string name = "@footing-test-notify-" + std::to_string(::getpid());
  FakeSystemd() {
    fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path + 1, name.data() + 1, name.size() - 1);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&addr),
                   static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size())) == 0);
  }
  ~FakeSystemd() { ::close(fd); }
  std::string receive(int timeout_ms = kTimeoutMs) const {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return {};
    char buf[256];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
};

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// sim.yaml with the smallest training set the schema allows (25000: fewer train a model
// footingd refuses as too thin). Training 60000 samples per
// material takes ~18 s under qemu-user (0.5 s natively) and doubles on a loaded machine,
// which is longer than a signal test should wait for "ready"; the model's quality does not
// matter there.
fs::path quick_sim_config() {
  std::ifstream in(kExamples / "sim.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string training = "training_per_material: 60000";
  const std::string calibration = "calibration_file: camera_info_640x480.yaml";
  const auto t = yaml.find(training);
  REQUIRE(t != std::string::npos);  // sim.yaml changed: update this test
  yaml.replace(t, training.size(), "training_per_material: 25000");
  const auto c = yaml.find(calibration);
  REQUIRE(c != std::string::npos);
  yaml.replace(c, calibration.size(),
               "calibration_file: " + (kExamples / "camera_info_640x480.yaml").string());
  const fs::path path = fs::temp_directory_path() / ("footing-quick-sim-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << yaml;
  return path;
}

}  // namespace

TEST_CASE("footingd stops cleanly on SIGTERM and SIGINT", "[footingd]") {
  const fs::path config = quick_sim_config();
  for (int sig : {SIGTERM, SIGINT}) {
    FakeSystemd systemd;
    Child c({"--config", config.string()}, systemd.name);
    REQUIRE(c.pump_until([&] { return contains(c.err_text, "site=daemon.ready"); }));
    CHECK(systemd.receive() == "READY=1");
    REQUIRE(::kill(c.pid, sig) == 0);
    CHECK(c.wait_exit() == 0);
    INFO(c.err_text);
    CHECK(contains(c.err_text, "level=info site=daemon.stopping msg=\"footingd stopping\" signal=" +
                                   std::string(sig == SIGTERM ? "SIGTERM" : "SIGINT")));
    CHECK(systemd.receive() == "STOPPING=1");
  }
  fs::remove(config);
}

TEST_CASE("footingd --check-config prints OK or every error", "[footingd]") {
  Child good({"--check-config", (kExamples / "sim.yaml").string()});
  CHECK(good.wait_exit() == 0);
  CHECK(contains(good.out_text, "sim.yaml: OK"));
  // The robot example names no model file yet: start-up would refuse it, so the check does.
  Child robot({"--check-config", (kExamples / "robot.yaml").string()});
  CHECK(robot.wait_exit() == 1);
  CHECK(contains(robot.err_text, "robot.yaml: perception.model_file is required"));

  const fs::path bad = fs::temp_directory_path() / ("footing-bad-" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream f(bad);
    f << "laser:\n  backend: sim\n  fist_step: 3\ncamera: {backend: sim, width: 9000}\n";
  }
  Child c({"--check-config", bad.string()});
  CHECK(c.wait_exit() == 1);
  INFO(c.err_text);
  CHECK(contains(c.err_text, bad.string() + ":3:3: laser.fist_step: unknown key (did you mean first_step?)"));
  CHECK(contains(c.err_text, bad.string() + ":4:31: camera.width: 9000 is out of range [16, 4096]"));
  CHECK(contains(c.err_text, "can: required section is missing"));
  CHECK(contains(c.err_text, "4 errors"));
  fs::remove(bad);
}

TEST_CASE("footingd --help, --version and bad arguments", "[footingd]") {
  Child help({"--help"});
  CHECK(help.wait_exit() == 0);
  CHECK(contains(help.out_text, "usage: footingd --config FILE"));
  Child version({"--version"});
  CHECK(version.wait_exit() == 0);
  CHECK(contains(version.out_text, "footingd "));
  Child bogus({"--frobnicate"});
  CHECK(bogus.wait_exit() == 2);
  CHECK(contains(bogus.err_text, "footingd: The following argument was not expected: --frobnicate"));
  CHECK(contains(bogus.err_text, "run with --help"));
  Child missing({"--config", "/nonexistent.yaml"});
  CHECK(missing.wait_exit() == 1);
  CHECK(contains(missing.err_text, "/nonexistent.yaml: cannot open"));
}

// The line of `site` in a log, without its time stamp (the rest must match run to run).
std::string log_line(const std::string& log, const std::string& site) {
  const auto at = log.find("site=" + site + " ");
  if (at == std::string::npos) return {};
  return log.substr(at, log.find('\n', at) - at);
}

TEST_CASE("footingd --record writes a recording that --replay plays to its end, the same every time",
          "[footingd][replay]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("footing-rec-cli-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    // Record until the gait selector on the bus has seen a real terrain label: by then
    // scans, tilt index events and camera frames have all gone through the pipeline.
    Child c({"--config", (kExamples / "sim.yaml").string(), "--record", dir.string()});
    const std::regex labelled("site=terrain.zones [^\n]*near=(grass|sand|concrete|metal)");
    REQUIRE(c.pump_until([&] { return std::regex_search(c.err_text, labelled); }, 60'000));
    ::kill(c.pid, SIGTERM);
    CHECK(c.wait_exit() == 0);
    CHECK(contains(c.err_text, "site=record.start"));
  }
  auto r = footing::platform::RecordReader::open(dir);
  REQUIRE(r.has_value());
  footing::platform::Record rec;
  REQUIRE(*(*r)->next(rec));
  CHECK(rec.stream == footing::platform::StreamId::annotation);
  const std::string note(reinterpret_cast<const char*>(rec.payload.data()), rec.payload.size());
  CHECK(contains(note, "footingd "));
  CHECK(contains(note, "sim.yaml"));
  std::map<footing::platform::StreamId, int> streams;
  int records = 1;
  while (*(*r)->next(rec)) {
    ++streams[rec.stream];
    ++records;
  }
  CHECK(streams[footing::platform::StreamId::scip_bytes] > 0);
  CHECK(streams[footing::platform::StreamId::camera_frame] > 0);
  CHECK(streams[footing::platform::StreamId::gpio_event] > 0);
  CHECK((*r)->counters().corrupt == 0);

  // Twice, as fast as possible: the same records, the same labels, the same CAN frames.
  std::string summary[2], digest[2];
  for (int run = 0; run < 2; ++run) {
    Child replay({"--config", (kExamples / "sim.yaml").string(), "--replay", dir.string(), "--speed", "0"});
    CHECK(replay.wait_exit() == 0);
    INFO(replay.err_text);
    CHECK(contains(replay.err_text, "site=replay.end msg=\"end of the recording\" records=" +
                                        std::to_string(records) + " corrupt=0"));
    summary[run] = log_line(replay.err_text, "pipeline.summary");
    digest[run] = log_line(replay.err_text, "can.digest");
    CHECK_FALSE(contains(summary[run], " scans=0 "));
    CHECK_FALSE(contains(summary[run], " labelled=0 "));
    CHECK_FALSE(digest[run].empty());
  }
  CHECK(summary[0] == summary[1]);
  CHECK(digest[0] == digest[1]);
  fs::remove_all(dir);
}

// Issue 18: --check-config said OK and then start-up refused. The check now runs the
// loading code start-up runs (daemon/startup_inputs.hpp); each case exits 1 naming the
// file, and the field or line where there is one.
TEST_CASE("footingd --check-config loads what start-up loads", "[footingd][input]") {
  const fs::path dir = fs::temp_directory_path() / ("footing-check-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  };
  const std::string cal = (kExamples / "camera_info_640x480.yaml").string();
  int configs = 0;
  const auto sim_config = [&](const std::string& extra) {
    return write("sim" + std::to_string(++configs) + ".yaml",
                 "laser: {backend: sim}\ncamera: {backend: sim, calibration_file: " + cal +
                     "}\ncan: {backend: sim}\n" + extra);
  };
  struct Case {
    std::string name, config, expect;
    bool after_config_name = true;  // reported as "CONFIG: reason" (start-up's inputs)
  };
  const std::string garbage = write("garbage.model", std::string("\x01\x02garbage, not a model\xff", 24));
  const std::string period = write("period.yaml", "name: fast\ntilt: {period_s: 1e-300}\n");
  const std::string quote =
      write("quote.yaml", "name: x\nseed: 3\nlighting: {ambient: 0.4}\nname2: \"open\n");
  const std::string two = write("two.yaml", "name: x\n---\n[unclosed\n");
  const std::string utf8 = write("utf8.yaml", "name: \"caf\xC3\"\n");
  const std::string polygon =
      write("polygon.yaml", "patches:\n  - {material: sand, polygon: [[0, 0], [1, 1], [1, 0], [0, 1]]}\n");
  const std::string fx = write("cam.yaml", [&] {
    std::ifstream in(cal);
    std::stringstream s;
    s << in.rdbuf();
    std::string t = s.str();
    const auto at = t.find("data: [");
    REQUIRE(at != std::string::npos);
    return t.replace(at + 7, t.find(',', at) - at - 7, "1e308");
  }());
  const std::vector<Case> cases = {
      {"garbage model", sim_config("perception: {model_file: " + garbage + "}\n"),
       "perception.model_file: " + garbage + ": "},
      {"missing scene", sim_config("sim: {scene: " + (dir / "none.yaml").string() + "}\n"),
       "sim.scene: " + (dir / "none.yaml").string() + ": cannot open"},
      {"unknown scene", sim_config("sim: {scene: nonesuch}\n"), "sim.scene: no built-in scenario 'nonesuch'"},
      {"tiny period", sim_config("sim: {scene: " + period + "}\n"),
       "sim.scene: " + period + ":2:18: tilt.period_s: 1e-300 is out of range [0.2, 60]"},
      {"open quote", sim_config("sim: {scene: " + quote + "}\n"),
       "sim.scene: " + quote + ":4:8: YAML syntax error: unterminated"},
      {"second document", sim_config("sim: {scene: " + two + "}\n"),
       "sim.scene: " + two + ":4:1: YAML syntax error: "},
      {"non-UTF-8 name", sim_config("sim: {scene: " + utf8 + "}\n"),
       "sim.scene: " + utf8 + ":1:11: YAML syntax error: not UTF-8"},
      {"self-intersecting", sim_config("sim: {scene: " + polygon + "}\n"),
       "sim.scene: " + polygon + ":2:31: patches[0].polygon: intersects itself"},
      {"fx 1e308",
       write("robot.yaml",
             "laser: {backend: linux, device: /dev/null}\ncamera: {backend: linux, calibration_file: " + fx +
                 "}\ncan: {backend: linux}\nperception: {model_file: " + garbage + "}\n"),
       // The configuration loader reads the calibration with start-up's camera_info reader, so
       // its error is the configuration's own (file:line:column of the calibration file).
       fx + ":10:10: camera_matrix.data[0]: fx 1e+308 is out of range [32, 32000]", false},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    Child child({"--check-config", c.config});
    CHECK(child.wait_exit() == 1);
    INFO(child.err_text);
    CHECK(contains(child.err_text, (c.after_config_name ? c.config + ": " : std::string()) + c.expect));
    CHECK_FALSE(contains(child.out_text, "OK"));
  }
  fs::remove_all(dir);
}
