// footingd refuses bad input files with a clear error naming the file and exit 1 (issue
// 18): an empty recording directory, one whose every segment is bad, replayed records
// with impossible contents (valid CRC), a model file with no fitted bin, a training size
// the schema refuses. Every input is written here.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "footing/intensity/model_codec.hpp"
#include "footing/platform/record.hpp"

namespace fs = std::filesystem;
using namespace footing;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";

struct Run {
  int status = -1;
  std::string log;
};

// Runs footingd to its end with stdout and stderr in a file (it exits by itself in every
// case here).
Run footingd(const std::vector<std::string>& args, const fs::path& work) {
  std::vector<std::string> cmd;
  const std::string emulator = FOOTINGD_EMULATOR;  // "" or "qemu-aarch64|-L|/usr/..."
  for (std::size_t start = 0; start < emulator.size();) {
    const std::size_t end = emulator.find('|', start);
    cmd.push_back(emulator.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  cmd.push_back(FOOTINGD_PATH);
  cmd.insert(cmd.end(), args.begin(), args.end());
  const fs::path out = work / "footingd.log";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    for (auto& c : cmd) argv.push_back(c.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int st = 0;
  REQUIRE(::waitpid(pid, &st, 0) == pid);
  Run r;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  r.log = s.str();
  return r;
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

struct Work {
  fs::path dir;
  explicit Work(const std::string& name)
      : dir(fs::temp_directory_path() / ("footingd-inputs-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Work() { fs::remove_all(dir); }
};

// sim.yaml with the calibration file found from anywhere, and `edit` applied.
fs::path sim_config(const Work& w, const std::string& from, const std::string& to) {
  std::ifstream in(kExamples / "sim.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = yaml.find(a);
    REQUIRE(at != std::string::npos);  // sim.yaml changed: update this test
    yaml.replace(at, a.size(), b);
  };
  replace("calibration_file: camera_info_640x480.yaml",
          "calibration_file: " + (kExamples / "camera_info_640x480.yaml").string());
  if (!from.empty()) replace(from, to);
  const fs::path path = w.dir / "sim.yaml";
  std::ofstream(path) << yaml;
  return path;
}

fs::path segment_path(const fs::path& dir, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "footing-%012d.frec", index);
  return dir / name;
}

std::span<const std::byte> bytes_of(const void* p, std::size_t n) {
  return {static_cast<const std::byte*>(p), n};
}

}  // namespace

TEST_CASE("footingd --replay of an empty directory or of only bad segments exits 1 naming them",
          "[footingd][inputs]") {
  Work w("bad-recording");
  const fs::path config = sim_config(w, "", "");
  const fs::path rec = w.dir / "rec";
  fs::create_directories(rec);
  Run empty = footingd({"--config", config.string(), "--replay", rec.string(), "--speed", "0"}, w.dir);
  INFO(empty.log);
  CHECK(empty.status == 1);
  CHECK(
      contains(empty.log,
               "site=replay.open msg=\"no segment file (footing-NNNNNNNNNNNN.frec) in the recording\" dir=" +
                   rec.string()));

  std::ofstream(segment_path(rec, 1), std::ios::binary)
      << std::string("FTGREC\r\n\x02\x00\x10\x00\0\0\0\0", 16);
  std::ofstream(segment_path(rec, 2), std::ios::binary) << std::string("FTGREC\r\n\x01\x00", 10);
  std::ofstream(segment_path(rec, 3), std::ios::binary) << "";
  fs::create_directory(segment_path(rec, 4));
  std::ofstream(segment_path(rec, 5), std::ios::binary) << std::string(200, '\x5a');
  Run bad = footingd({"--config", config.string(), "--replay", rec.string(), "--speed", "0"}, w.dir);
  INFO(bad.log);
  CHECK(bad.status == 1);
  const std::pair<int, const char*> faults[] = {
      {1, "bad_version"}, {2, "short_header"}, {3, "short_header"}, {4, "not_regular"}, {5, "bad_magic"}};
  for (const auto& [index, fault] : faults) {
    CHECK(contains(bad.log, "site=replay.segment msg=\"segment file skipped whole\" file=" +
                                segment_path(rec, index).string() + " fault=" + fault));
  }
  CHECK(
      contains(bad.log, "site=replay.open msg=\"no readable segment in the recording\" dir=" + rec.string()));
  CHECK_FALSE(contains(bad.log, "site=model.train"));  // refused before the seconds of set-up
}

TEST_CASE("footingd --replay counts records with impossible contents and exits 1", "[footingd][inputs]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: footingd's replay trains a model (slow) and starts threads");
    return;
  }
  Work w("bad-records");
  const fs::path config = sim_config(w, "training_per_material: 60000", "training_per_material: 25000");
  const fs::path rec = w.dir / "rec";
  {
    auto wr = platform::RecordWriter::open({rec, 1 << 22, 1 << 21});
    REQUIRE(wr.has_value());
    auto& writer = **wr;
    const std::string note = "footingd test";
    REQUIRE(writer.write(platform::StreamId::annotation, 1, bytes_of(note.data(), note.size())));
    const auto frame = [&](std::uint16_t width, std::uint16_t height, const char* fourcc,
                           std::uint32_t stride, std::size_t data_bytes) {
      platform::CameraFramePayloadHeader h;
      h.width = width;
      h.height = height;
      std::memcpy(&h.fourcc, fourcc, 4);
      h.bytes_per_line = stride;
      std::vector<std::byte> p(sizeof h + data_bytes, std::byte{0x40});
      std::memcpy(p.data(), &h, sizeof h);
      REQUIRE(writer.write(platform::StreamId::camera_frame, 2, p));
    };
    frame(65535, 65535, "YUYV", 0, 64);         // not the configured 640x480
    frame(640, 480, "ABCD", 0, 64);             // no such pixel format
    frame(640, 480, "YUYV", 3, 640 * 480 * 2);  // 3 bytes a line for 640 pixels
    frame(640, 480, "YUYV", 0, 1000);           // far too few bytes
    frame(640, 480, "MJPG", 0, 5000);           // not a JPEG
    REQUIRE(writer.write(platform::StreamId::camera_frame, 3, bytes_of("short", 5)));
    const char gpio10[10] = {1, 1};
    REQUIRE(writer.write(platform::StreamId::gpio_event, 4, bytes_of(gpio10, sizeof gpio10)));
    platform::GpioEventPayload g;
    g.line_role = static_cast<platform::GpioLineRole>(9);  // no such role
    REQUIRE(writer.write(platform::StreamId::gpio_event, 5, bytes_of(&g, sizeof g)));
    REQUIRE(writer.write(static_cast<platform::StreamId>(77), 6, bytes_of("?", 1)));
  }
  Run r = footingd({"--config", config.string(), "--replay", rec.string(), "--speed", "0"}, w.dir);
  INFO(r.log);
  CHECK(r.status == 1);
  const std::string first = segment_path(rec, 1).string();
  const std::pair<const char*, int> refused[] = {
      {"camera_header", 1}, {"camera_size", 1}, {"camera_format", 1}, {"camera_stride", 1},
      {"camera_data", 2},   {"gpio_size", 1},   {"gpio_content", 1},  {"unknown_stream", 1}};
  for (const auto& [reason, count] : refused) {
    CHECK(contains(r.log,
                   std::string("site=replay.refused msg=\"records with impossible contents not replayed\" "
                               "reason=") +
                       reason + " count=" + std::to_string(count) + " first_file=" + first));
  }
  CHECK(contains(r.log, "site=replay.end msg=\"end of the recording\" records=10 corrupt=0"));
  CHECK(contains(r.log, "site=replay.damaged"));
}

TEST_CASE("footingd refuses a model too thin to classify at start, naming the file", "[footingd][inputs]") {
  Work w("thin-model");
  intensity::IntensityModel m;
  m.range_lo_m = 0.3;
  m.bin_m = 0.01;
  m.bin_count = 470;
  m.max_borrow_bins = 5;
  for (const char* name : {"grass", "sand", "concrete", "metal"}) {
    intensity::MaterialModel mat;
    mat.name = name;
    mat.terrain = intensity::terrain_for_material_name(name);
    mat.bins.assign(m.bin_count, intensity::BinModel{});  // none fitted: what 2000 readings give
    for (auto& b : mat.bins) b.n_own = 4;
    m.materials.push_back(mat);
  }
  const fs::path model = w.dir / "thin.model";
  const auto bytes = intensity::encode_model(m);  // a correct CRC
  std::ofstream(model, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  const fs::path config =
      sim_config(w, "perception:\n", "perception:\n  model_file: " + model.string() + "\n");
  Run r = footingd({"--config", config.string()}, w.dir);
  INFO(r.log);
  CHECK(r.status == 1);
  CHECK(contains(r.log,
                 "site=pipeline.build msg=\"cannot build the terrain pipeline\" why=\"perception.model_file: " +
                     model.string() + ": material grass: no fitted bin, 1880 readings over 470 bins (too thin to classify"));
}

TEST_CASE("footingd refuses a training size that trains nothing, naming the key", "[footingd][inputs]") {
  Work w("thin-training");
  const fs::path config = sim_config(w, "training_per_material: 60000", "training_per_material: 2000");
  Run r = footingd({"--config", config.string()}, w.dir);
  INFO(r.log);
  CHECK(r.status == 1);
  CHECK(contains(r.log, "sim.training_per_material: 2000 is out of range [25000, 5000000]"));
}
