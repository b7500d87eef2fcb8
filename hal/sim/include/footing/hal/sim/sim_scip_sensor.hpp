// A simulated Hokuyo that speaks SCIP 2.0 at the byte level: it receives command bytes
// and produces exactly the reply bytes a UTM-30LX would (echo, status, checksummed lines,
// 64-character data lines), so the real parser and driver run against it unchanged.
// Pure: no I/O, no clock; the caller moves sensor time with advance_to_ms() and carries
// bytes (SimScipServer does that over a pty or TCP). Not thread-safe.
//
// The measurements come from a RangeSource (the bench plugs its ray caster in there);
// faults are injected one-shot: flipped bytes, bad checksums, truncated lines, a
// disconnect in the middle of a scan, frozen stamps, and status replies such as 0E, 10, 0L.
#pragma once

#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/laser_scan.hpp"

namespace footing::hal::sim {

// Supplies one scan's measurements. `range_mm` and `intensity` have one slot per value
// (value i covers steps first_step + i*cluster ... + cluster-1). A range below the model's
// DMIN is sent as that error code (0 = no object).
class RangeSource {
 public:
  virtual ~RangeSource() = default;
  virtual void fill_scan(std::uint64_t scan_index, std::uint16_t first_step, std::uint16_t cluster,
                         std::span<std::uint32_t> range_mm, std::span<std::uint32_t> intensity) = 0;
};

// A deterministic pattern that changes with step and scan, with error code 0 every 97th
// step and code 7 every 89th, so tests can tell scans apart.
class PatternRangeSource final : public RangeSource {
 public:
  void fill_scan(std::uint64_t scan_index, std::uint16_t first_step, std::uint16_t cluster,
                 std::span<std::uint32_t> range_mm, std::span<std::uint32_t> intensity) override;
};

struct SimSensorModel {
  std::string vendor = "Hokuyo Automatic Co.,Ltd.";
  std::string product = "SOKUIKI Sensor TOP-URG UTM-30LX";
  std::string firmware = "P.1.05(17/Apr./2009)";
  std::string serial = "SIM00001";
  std::string model = "UTM-30LX(Hokuyo Automatic Co.,Ltd.)";
  std::uint32_t dmin_mm = 23, dmax_mm = 60000, ares = 1440, amin = 0, amax = kUtm30lxLastStep, afrt = 540;
  std::uint32_t scan_rpm = 2400;
  std::uint32_t scan_period_ms = 25;   // emission pace (UTM-30LX: 25)
  std::uint32_t initial_stamp_ms = 0;  // sensor clock at time 0 (set near 2^24 to test the wrap)
  bool has_tm = true;
  bool has_intensity = true;           // false: ME answers 0E (like an URG-04LX)
  // Scans kept in sent() for tests to compare with; older ones are forgotten (a
  // long-running simulation, footingd's, keeps only a few).
  std::size_t sent_history = static_cast<std::size_t>(-1);
};

enum class SimFault : std::uint8_t {
  flip_data_byte,      // one bit of one data character of the next scan
  bad_checksum,        // the checksum character of one data line of the next scan
  truncate_line,       // one data line of the next scan loses its second half
  disconnect_mid_scan, // half of the next scan, then the link drops (see take_disconnect)
  freeze_stamp,        // the next scan repeats the previous stamp
  abnormal,            // the next scan is replaced by status 0L; 0L until RS or RB
  stall,               // streaming stops silently (a hung sensor): no reply, no data
};

// What the sensor sent, for tests to compare with what the driver handed out.
struct SentScan {
  std::uint32_t stamp_ms = 0;  // 24-bit, as sent
  bool corrupted = false;      // a fault was injected into it
  std::vector<std::uint32_t> range_mm;
  std::vector<std::uint32_t> intensity;
};

struct SimCounters {
  std::uint64_t commands = 0;
  std::uint64_t scans_sent = 0;
  std::uint64_t faults_injected = 0;
  std::uint64_t unknown_commands = 0;
};

class SimScipSensor {
 public:
  SimScipSensor(SimSensorModel model, RangeSource& source);

  // Bytes from the host. Complete command lines are answered into the output at once.
  void receive(std::span<const std::uint8_t> bytes);
  // Moves sensor time to `elapsed_ms` since power-on and emits every scan due by then.
  void advance_to_ms(std::int64_t elapsed_ms);
  // Moves pending output into `out` (appends). Returns the number of bytes.
  std::size_t take_output(std::vector<std::uint8_t>& out);
  // true once after a disconnect_mid_scan fault emitted its half scan: drop the link now.
  bool take_disconnect() noexcept;
  // The link went away (unplug, socket closed): stop streaming, forget partial input.
  void on_disconnect() noexcept;

  // One-shot faults, applied to the next scan(s) in order.
  void inject(SimFault fault);
  // Answer the next command starting with `cmd` (two letters) with `status` instead.
  void override_next(std::string_view cmd, std::string_view status);

  // The last model().sent_history scans sent, oldest first (counters().scans_sent counts
  // them all).
  [[nodiscard]] const std::deque<SentScan>& sent() const noexcept { return sent_; }
  [[nodiscard]] const SimCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool streaming() const noexcept { return streaming_; }
  [[nodiscard]] std::uint32_t stamp_ms() const noexcept;
  [[nodiscard]] const SimSensorModel& model() const noexcept { return model_; }

 private:
  void on_command(std::string_view line);
  void reply(std::string_view echo, std::string_view status, std::span<const std::string> lines = {});
  void emit_scan();
  void put_line(std::string_view payload, bool with_checksum);

  SimSensorModel model_;
  RangeSource& source_;
  std::string input_;
  std::vector<std::uint8_t> output_;
  std::int64_t elapsed_ms_ = 0;
  std::int64_t next_scan_ms_ = 0;
  bool laser_on_ = false;
  bool abnormal_ = false;
  bool tm_mode_ = false;
  bool streaming_ = false;
  bool stream_intensity_ = false;
  std::uint16_t first_ = 0, last_ = 0, cluster_ = 1;
  int remaining_ = 0;  // 0: endless
  std::string stream_echo_;
  std::uint64_t scan_index_ = 0;
  std::uint32_t last_stamp_ = 0;
  bool disconnect_ = false;
  bool rb_armed_ = false;
  std::deque<SimFault> faults_;
  std::deque<std::pair<std::string, std::string>> overrides_;
  std::deque<SentScan> sent_;
  SimCounters counters_;
};

}  // namespace footing::hal::sim
