// The Hokuyo SCIP 2.0 driver (UTM-30LX; URG/UXM models that speak SCIP 2.0 work too):
// a footing::hal::LaserScanner over any ByteTransport.
//
// start(): opens the transport, stops any stream left running (QT), identifies the
// sensor (VV, PP, II; SCIP2.0 first if it answers like SCIP 1.1), synchronises clocks
// (TM0, TM1 x N, TM2; skipped if the sensor refuses TM), turns the laser on (BM; "02",
// already on, is fine) and starts streaming (ME with intensity or MD, endless).
// read_scan(): never allocates once `out.steps` has the capacity of one scan; waits only
// up to its timeout. After an EOF, POLLERR, unplug or a silent stream it closes the link
// and reconnects by itself with exponential backoff, restoring the same configuration;
// meanwhile it returns Error::not_connected. When the sensor reports an abnormal state
// ("0L", 50..97) it sends QT and RS, then RB twice if that was not enough.
// Not thread-safe: one thread calls start/read_scan/stop; counters() may be read from
// another thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/hal/hokuyo/scip_codec.hpp"
#include "footing/hal/hokuyo/scip_parser.hpp"
#include "footing/hal/hokuyo/sensor_info.hpp"
#include "footing/hal/hokuyo/time_sync.hpp"
#include "footing/hal/hokuyo/transport.hpp"
#include "footing/hal/laser_scanner.hpp"

namespace footing::hal::hokuyo {

// LaserStep::error_code is 0 for a valid distance, but SCIP's own range code 0 means
// "no object". The driver stores that code as kRangeCodeZero; range_code() undoes it.
inline constexpr std::uint16_t kRangeCodeZero = 0xFFFF;
[[nodiscard]] constexpr std::uint16_t range_code(const LaserStep& s) noexcept {
  return s.error_code == kRangeCodeZero ? std::uint16_t{0} : s.error_code;
}

struct HokuyoConfig {
  // Angular window in sensor steps (the camera's field of view). nullopt: AMIN / AMAX.
  std::optional<std::uint16_t> first_step;
  std::optional<std::uint16_t> last_step;
  std::uint16_t cluster = 1;     // adjacent steps merged into one value (1..99)
  bool with_intensity = true;    // ME (distance + intensity) or MD (distance only)
  std::uint16_t max_steps = 1441;  // parser capacity (values per scan), fixed at construction
  int tm_exchanges = 10;         // TM1 requests at connect; 0 skips time sync
  Nanoseconds command_timeout_ns = 1 * kNsPerS;   // per handshake command
  Nanoseconds stream_timeout_ns = 500 * kNsPerMs; // silence while streaming => reconnect
  Nanoseconds backoff_initial_ns = 50 * kNsPerMs;
  Nanoseconds backoff_max_ns = 2 * kNsPerS;
};

// Status errors by name, for messages.
struct HokuyoStatusReport {
  std::array<char, 2> code{};
  std::string_view name;  // status_name(code)
  std::array<char, 2> cmd{};
};

class HokuyoScanner final : public LaserScanner {
 public:
  // `clock` must outlive the scanner; tests may pass a SimClock only if they also
  // drive the transport without real waits.
  HokuyoScanner(std::unique_ptr<ByteTransport> transport, const Clock& clock, HokuyoConfig config);

  Status start() override;
  // Replay: decodes a recorded byte stream (the transport serves it) without a word to
  // the sensor: no handshake, no time sync (host stamps from the recorded arrival
  // times), no reconnects. `assumed` stands until a VV/PP/II reply in the stream
  // updates it. read_scan() returns false when the transport has nothing buffered and
  // Error::not_connected once it reports the end.
  Status listen(const SensorInfo& assumed);
  Result<bool> read_scan(LaserScan& out, Nanoseconds timeout_ns) override;
  void stop() override;
  [[nodiscard]] LaserScannerCounters counters() const override;

  // Valid after a successful start().
  [[nodiscard]] const SensorInfo& info() const noexcept { return info_; }
  [[nodiscard]] const SensorClockModel& clock_model() const noexcept { return model_; }
  [[nodiscard]] std::uint16_t first_step() const noexcept { return first_; }
  [[nodiscard]] std::uint16_t last_step() const noexcept { return last_; }
  // The last non-success status the sensor sent (code "00" when none yet).
  [[nodiscard]] HokuyoStatusReport last_status_error() const noexcept { return last_status_; }
  [[nodiscard]] const ByteTransport& transport() const noexcept { return *transport_; }
  [[nodiscard]] bool connected() const noexcept { return connected_; }

 private:
  struct CommandReply {
    std::array<char, 2> status{};
    ScipStatusClass cls = ScipStatusClass::other;
    Nanoseconds arrival_ns = 0;
  };
  // Writes `cmd` + LF and waits for the reply whose echo starts with `cmd` (the two
  // letters and parameters). For a reply, `on_reply` sees the parsed lines.
  template <typename OnReply>
  Result<CommandReply> command(std::string_view cmd, Nanoseconds timeout_ns, OnReply&& on_reply);
  Result<CommandReply> command(std::string_view cmd, Nanoseconds timeout_ns);

  Status connect();
  Status handshake();
  Status identify();
  void sync_time();
  Status recover_abnormal();
  // The window and the ME/MD command of this configuration (start_stream and listen).
  Status prepare_stream_command();
  Status start_stream();
  void lose_connection(bool timed_out);
  // Pulls bytes into rx_, stamping their arrival. 0 when nothing came within timeout.
  Result<std::size_t> fill(Nanoseconds timeout_ns);
  void note_status_error(std::string_view cmd, std::array<char, 2> code);
  static Error error_for(ScipStatusClass cls) noexcept;
  // Converts the parser's scan into `out`. false: it is not ours (stale window).
  bool convert_scan(LaserScan& out);
  void count_fault();

  std::unique_ptr<ByteTransport> transport_;
  const Clock& clock_;
  HokuyoConfig config_;
  ScipParser parser_;
  SensorInfo info_;
  StampUnwrapper unwrapper_;
  SensorClockModel model_;

  std::array<std::uint8_t, 4096> rx_{};
  std::size_t rx_pos_ = 0;
  std::size_t rx_len_ = 0;
  Nanoseconds rx_stamp_ns_ = 0;     // arrival time of the bytes in rx_
  Nanoseconds block_start_ns_ = 0;  // arrival time of the current block's first bytes

  std::array<char, 24> stream_cmd_{};
  std::size_t stream_cmd_len_ = 0;
  std::uint16_t first_ = 0;
  std::uint16_t last_ = 0;
  bool started_ = false;   // start() succeeded and stop() not called
  bool connected_ = false;
  bool streaming_ = false;
  bool passive_ = false;   // listen(): decoding a recording
  Nanoseconds next_attempt_ns_ = 0;
  Nanoseconds backoff_ns_ = 0;
  Nanoseconds last_scan_ns_ = 0;
  bool have_stamp_ = false;
  std::int64_t last_stamp_ms_ = 0;
  HokuyoStatusReport last_status_{};

  struct AtomicCounters {
    std::atomic<std::uint64_t> scans_ok{0}, scans_dropped{0}, bad_checksums{0},
        truncated_lines{0}, status_errors{0}, reconnects{0}, timeouts{0}, frozen_stamps{0};
  } counters_;
  std::uint64_t parser_faults_seen_ = 0;
};

}  // namespace footing::hal::hokuyo
