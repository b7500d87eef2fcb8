// Structured, rate-limited logging for footingd.
//
//   FOOTING_LOG(log, LogLevel::warn, "laser.lost", "no scan within the timeout",
//               {"timeout_ms", 500}, {"reconnects", n});
//
// One line per call, key=value fields (logfmt):
//   t=12.345678 level=warn site=laser.lost msg="no scan within the timeout" timeout_ms=500 reconnects=2
//
// Rate limit: each call site (the `site` name, one static LogSite per FOOTING_LOG) has a
// token bucket of `burst` lines refilled at `rate_limit_per_s`. A line over the limit is
// not written but counted; the site's next written line carries `suppressed=N`, and
// Logger::counters().suppressed counts them all.
//
// Sinks:
//   stderr   one write(2) per line (lines up to PIPE_BUF do not interleave).
//   journal  one datagram per line in the journal's native protocol to
//            /run/systemd/journal/socket: MESSAGE (the logfmt text without t=), PRIORITY
//            (syslog: debug 7, info 6, warn 4, error 3), SYSLOG_IDENTIFIER, FOOTING_SITE
//            and one upper-cased field per key (`timeout_ms` -> TIMEOUT_MS). Newlines in
//            values are replaced by spaces (so every field is the simple KEY=value form).
//            When the socket is missing or refuses the datagram, the line goes to stderr
//            instead and counters().journal_fallbacks is incremented. No libsystemd.
//
// Real-time contract: log() allocates nothing and throws nothing: lines are formatted
// into a fixed buffer (longer lines are truncated, ending in "..."). It never blocks on
// a lock: a site being written by another thread at the same instant counts the line as
// suppressed. It does make one write/sendto system call per written line, so rate-limit
// in loops. Thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>

#include "footing/core/clock.hpp"

namespace footing::platform {

enum class LogLevel : std::uint8_t { debug, info, warn, error };

enum class LogSink : std::uint8_t { stderr_sink, journal };  // YAML: stderr | journal

std::string_view to_string(LogLevel l) noexcept;

// One key=value field. Keys are short literals ([a-z0-9_]); string values are views the
// caller keeps alive for the duration of the call.
struct LogField {
  enum class Kind : std::uint8_t { i64, u64, f64, boolean, str };

  template <typename T>
    requires(std::is_integral_v<T> && std::is_signed_v<T> && !std::is_same_v<T, bool>)
  constexpr LogField(std::string_view k, T v) noexcept : key(k), kind(Kind::i64), i(v) {}
  template <typename T>
    requires(std::is_integral_v<T> && std::is_unsigned_v<T> && !std::is_same_v<T, bool>)
  constexpr LogField(std::string_view k, T v) noexcept : key(k), kind(Kind::u64), u(v) {}
  constexpr LogField(std::string_view k, double v) noexcept : key(k), kind(Kind::f64), d(v) {}
  constexpr LogField(std::string_view k, float v) noexcept : key(k), kind(Kind::f64), d(static_cast<double>(v)) {}
  constexpr LogField(std::string_view k, bool v) noexcept : key(k), kind(Kind::boolean), b(v) {}
  constexpr LogField(std::string_view k, std::string_view v) noexcept : key(k), kind(Kind::str), s(v) {}
  constexpr LogField(std::string_view k, const char* v) noexcept : key(k), kind(Kind::str), s(v) {}

  std::string_view key;
  Kind kind;
  union {
    std::int64_t i;
    std::uint64_t u;
    double d;
    bool b;
  };
  std::string_view s;
};

// Per call site state. Constant-initialised, so a function-local static costs nothing.
class LogSite {
 public:
  explicit constexpr LogSite(const char* name) noexcept : name_(name) {}
  [[nodiscard]] const char* name() const noexcept { return name_; }

 private:
  friend class Logger;
  const char* name_;
  std::atomic_flag busy_{};
  bool started_ = false;
  double tokens_ = 0.0;
  Nanoseconds last_refill_ns_ = 0;
  std::uint64_t suppressed_since_last_ = 0;  // guarded by busy_
  std::atomic<std::uint64_t> contended_{0};  // lines dropped while another thread wrote
};

// Sees every line a Logger writes (after its level filter and rate limit), as the
// message and its key=value fields without the time, level or site (given apart). Called
// on the logging thread, from any thread that logs: must be real-time safe (footingd's
// live view copies the line into a bounded queue) and thread-safe.
class LogTap {
 public:
  virtual ~LogTap() = default;
  virtual void on_line(Nanoseconds stamp_ns, LogLevel level, std::string_view site, std::string_view text) noexcept = 0;
};

struct LoggerOptions {
  LogLevel level = LogLevel::info;
  LogSink sink = LogSink::stderr_sink;
  double rate_limit_per_s = 5.0;
  int burst = 10;
  std::string identifier = "footingd";                       // SYSLOG_IDENTIFIER
  std::string journal_socket = "/run/systemd/journal/socket";  // tests point elsewhere
  int stderr_fd = 2;                                         // tests pass a pipe
};

struct LoggerCounters {
  std::uint64_t written = 0;            // lines handed to a sink
  std::uint64_t suppressed = 0;         // lines dropped by a rate limit (or contention)
  std::uint64_t truncated = 0;          // lines cut to the buffer size
  std::uint64_t write_errors = 0;       // write/sendto failures (line lost)
  std::uint64_t journal_fallbacks = 0;  // journal lines written to stderr instead
};

class Logger {
 public:
  static constexpr std::size_t kMaxLine = 2048;  // bytes, including the journal's field names

  // Opens the journal socket when the sink is journal (start-up; allocates).
  Logger(const Clock& clock, LoggerOptions options);
  ~Logger();
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  // Writes one line unless filtered by level or the site's rate limit. See the header.
  void log(LogSite& site, LogLevel level, std::string_view message,
           std::initializer_list<LogField> fields = {}) noexcept;

  [[nodiscard]] bool enabled(LogLevel level) const noexcept {
    return static_cast<int>(level) >= static_cast<int>(level_.load(std::memory_order_relaxed));
  }
  void set_level(LogLevel level) noexcept { level_.store(level, std::memory_order_relaxed); }
  [[nodiscard]] LoggerCounters counters() const noexcept;
  // Every written line also goes to `tap` (null: none). The tap must stay alive until it
  // is replaced and no other thread is logging through it.
  void set_tap(LogTap* tap) noexcept { tap_.store(tap, std::memory_order_release); }

 private:
  bool admit(LogSite& site, std::uint64_t& suppressed_before) noexcept;
  void write_stderr(const char* data, std::size_t n) noexcept;

  const Clock& clock_;
  LoggerOptions options_;
  std::atomic<LogLevel> level_;
  int journal_fd_ = -1;
  std::atomic<LogTap*> tap_{nullptr};
  std::atomic<std::uint64_t> written_{0}, suppressed_{0}, truncated_{0}, write_errors_{0}, journal_fallbacks_{0};
};

}  // namespace footing::platform

// FOOTING_LOG(logger, level, "site.name", "message", {"key", value}...)
#define FOOTING_LOG(logger, level, site_name, message, ...)                              \
  do {                                                                                   \
    static ::footing::platform::LogSite footing_log_site_{site_name};                    \
    if ((logger).enabled(level)) (logger).log(footing_log_site_, level, message, {__VA_ARGS__}); \
  } while (false)
