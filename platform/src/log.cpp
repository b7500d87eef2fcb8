#include "footing/platform/log.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <charconv>
#include <cstring>

namespace footing::platform {

namespace {

// Appends into a fixed buffer; remembers whether anything did not fit.
class Buf {
 public:
  Buf(char* data, std::size_t cap) noexcept : data_(data), cap_(cap) {}
  void put(std::string_view s) noexcept {
    const std::size_t n = std::min(s.size(), cap_ - len_);
    std::memcpy(data_ + len_, s.data(), n);
    len_ += n;
    if (n < s.size()) overflow_ = true;
  }
  void put(char c) noexcept {
    if (len_ < cap_) {
      data_[len_++] = c;
    } else {
      overflow_ = true;
    }
  }
  template <typename T>
  void number(T v) noexcept {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    put(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  void real(double v) noexcept {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::general, 7);
    put(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  // The buffer ends in "..." when it overflowed.
  void seal() noexcept {
    if (overflow_ && cap_ >= 3) std::memcpy(data_ + cap_ - 3, "...", 3);
  }
  [[nodiscard]] std::size_t size() const noexcept { return len_; }
  [[nodiscard]] bool overflowed() const noexcept { return overflow_; }
  [[nodiscard]] std::string_view view() const noexcept { return {data_, len_}; }

 private:
  char* data_;
  std::size_t cap_;
  std::size_t len_ = 0;
  bool overflow_ = false;
};

bool needs_quotes(std::string_view s) noexcept {
  if (s.empty()) return true;
  return std::any_of(s.begin(), s.end(), [](char c) {
    return c == ' ' || c == '=' || c == '"' || c == '\\' || c == '\n' || c == '\t' || c == '\r';
  });
}

// logfmt value: bare when safe, else quoted with \" \\ \n escapes.
void put_value(Buf& b, std::string_view s) noexcept {
  if (!needs_quotes(s)) {
    b.put(s);
    return;
  }
  b.put('"');
  for (char c : s) {
    if (c == '"' || c == '\\') {
      b.put('\\');
      b.put(c);
    } else if (c == '\n' || c == '\r' || c == '\t') {
      b.put(' ');
    } else {
      b.put(c);
    }
  }
  b.put('"');
}

void put_field_value(Buf& b, const LogField& f) noexcept {
  switch (f.kind) {
    case LogField::Kind::i64: b.number(f.i); break;
    case LogField::Kind::u64: b.number(f.u); break;
    case LogField::Kind::f64: b.real(f.d); break;
    case LogField::Kind::boolean: b.put(f.b ? "true" : "false"); break;
    case LogField::Kind::str: put_value(b, f.s); break;
  }
}

// The message and fields in logfmt, without the time stamp.
void put_body(Buf& b, std::string_view level, std::string_view site, std::string_view message,
              std::initializer_list<LogField> fields, std::uint64_t suppressed) noexcept {
  b.put("level=");
  b.put(level);
  b.put(" site=");
  b.put(site);
  b.put(" msg=");
  put_value(b, message);
  for (const LogField& f : fields) {
    b.put(' ');
    b.put(f.key);
    b.put('=');
    put_field_value(b, f);
  }
  if (suppressed > 0) {
    b.put(" suppressed=");
    b.number(suppressed);
  }
}

// The message and fields alone, for a LogTap.
void put_message_fields(Buf& b, std::string_view message, std::initializer_list<LogField> fields) noexcept {
  b.put(message);
  for (const LogField& f : fields) {
    b.put(' ');
    b.put(f.key);
    b.put('=');
    put_field_value(b, f);
  }
}

// A journal field name: upper case, [A-Z0-9_], not starting with '_' or a digit.
void put_journal_key(Buf& b, std::string_view key) noexcept {
  if (key.empty() || key.front() == '_' || (key.front() >= '0' && key.front() <= '9')) b.put("F_");
  for (char c : key) {
    if (c >= 'a' && c <= 'z') {
      b.put(static_cast<char>(c - 'a' + 'A'));
    } else if ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) {
      b.put(c);
    } else {
      b.put('_');
    }
  }
}

// Journal values: the simple KEY=value\n form cannot carry newlines.
void put_journal_value(Buf& b, std::string_view s) noexcept {
  for (char c : s) b.put(c == '\n' ? ' ' : c);
}

int syslog_priority(LogLevel l) noexcept {
  switch (l) {
    case LogLevel::debug: return 7;
    case LogLevel::info: return 6;
    case LogLevel::warn: return 4;
    case LogLevel::error: return 3;
  }
  return 6;
}

}  // namespace

std::string_view to_string(LogLevel l) noexcept {
  switch (l) {
    case LogLevel::debug: return "debug";
    case LogLevel::info: return "info";
    case LogLevel::warn: return "warn";
    case LogLevel::error: return "error";
  }
  return "?";
}

Logger::Logger(const Clock& clock, LoggerOptions options)
    : clock_(clock), options_(std::move(options)), level_(options_.level) {
  if (options_.sink == LogSink::journal) {
    journal_fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  }
  if (options_.burst < 1) options_.burst = 1;
  if (!(options_.rate_limit_per_s > 0.0)) options_.rate_limit_per_s = 1.0;
}

Logger::~Logger() {
  if (journal_fd_ >= 0) ::close(journal_fd_);
}

LoggerCounters Logger::counters() const noexcept {
  return {written_.load(), suppressed_.load(), truncated_.load(), write_errors_.load(), journal_fallbacks_.load()};
}

bool Logger::admit(LogSite& site, std::uint64_t& suppressed_before) noexcept {
  if (site.busy_.test_and_set(std::memory_order_acquire)) {
    site.contended_.fetch_add(1, std::memory_order_relaxed);
    suppressed_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const Nanoseconds now = clock_.now_ns();
  const double burst = static_cast<double>(options_.burst);
  if (!site.started_) {
    site.started_ = true;
    site.tokens_ = burst;
    site.last_refill_ns_ = now;
  } else if (now > site.last_refill_ns_) {
    const double elapsed_s = static_cast<double>(now - site.last_refill_ns_) / static_cast<double>(kNsPerS);
    site.tokens_ = std::min(burst, site.tokens_ + elapsed_s * options_.rate_limit_per_s);
    site.last_refill_ns_ = now;
  }
  bool ok = false;
  if (site.tokens_ >= 1.0) {
    site.tokens_ -= 1.0;
    suppressed_before = site.suppressed_since_last_ + site.contended_.exchange(0, std::memory_order_relaxed);
    site.suppressed_since_last_ = 0;
    ok = true;
  } else {
    ++site.suppressed_since_last_;
    suppressed_.fetch_add(1, std::memory_order_relaxed);
  }
  site.busy_.clear(std::memory_order_release);
  return ok;
}

void Logger::write_stderr(const char* data, std::size_t n) noexcept {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const ssize_t r = ::write(options_.stderr_fd, data, n);
    if (r == static_cast<ssize_t>(n)) {
      written_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (r < 0 && errno == EINTR) continue;
    break;
  }
  write_errors_.fetch_add(1, std::memory_order_relaxed);
}

void Logger::log(LogSite& site, LogLevel level, std::string_view message,
                 std::initializer_list<LogField> fields) noexcept {
  if (!enabled(level)) return;
  std::uint64_t suppressed = 0;
  if (!admit(site, suppressed)) return;

  const std::string_view site_name = site.name();
  if (LogTap* tap = tap_.load(std::memory_order_acquire)) {
    char text[kMaxLine];
    Buf t(text, sizeof text);
    put_message_fields(t, message, fields);
    if (t.overflowed()) t.seal();
    tap->on_line(clock_.now_ns(), level, site_name, t.view());
  }
  if (journal_fd_ >= 0) {
    char data[kMaxLine];
    Buf b(data, sizeof data);
    b.put("PRIORITY=");
    b.number(syslog_priority(level));
    b.put("\nSYSLOG_IDENTIFIER=");
    put_journal_value(b, options_.identifier);
    b.put("\nFOOTING_SITE=");
    put_journal_value(b, site_name);
    b.put("\nMESSAGE=");
    {
      char body[kMaxLine];
      Buf m(body, sizeof body);
      put_body(m, to_string(level), site_name, message, fields, suppressed);
      put_journal_value(b, m.view());
    }
    for (const LogField& f : fields) {
      b.put('\n');
      put_journal_key(b, f.key);
      b.put('=');
      if (f.kind == LogField::Kind::str) {
        put_journal_value(b, f.s);
      } else {
        put_field_value(b, f);
      }
    }
    if (suppressed > 0) {
      b.put("\nSUPPRESSED=");
      b.number(suppressed);
    }
    b.put('\n');
    if (b.overflowed()) {
      truncated_.fetch_add(1, std::memory_order_relaxed);
      b.seal();
      data[sizeof data - 1] = '\n';
    }
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::size_t path_len = std::min(options_.journal_socket.size(), sizeof addr.sun_path - 1);
    std::memcpy(addr.sun_path, options_.journal_socket.data(), path_len);
    const ssize_t r = ::sendto(journal_fd_, data, b.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr),
                               static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path_len));
    if (r == static_cast<ssize_t>(b.size())) {
      written_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    journal_fallbacks_.fetch_add(1, std::memory_order_relaxed);
    // Fall through: the line goes to stderr.
  }

  char line[kMaxLine];
  Buf b(line, sizeof line - 1);  // room for the newline
  const Nanoseconds now = clock_.now_ns();
  b.put("t=");
  b.number(now / kNsPerS);
  b.put('.');
  char frac[6];
  auto us = static_cast<unsigned>((now % kNsPerS) / kNsPerUs);
  for (int i = 5; i >= 0; --i) {
    frac[i] = static_cast<char>('0' + us % 10);
    us /= 10;
  }
  b.put(std::string_view(frac, 6));
  b.put(' ');
  put_body(b, to_string(level), site_name, message, fields, suppressed);
  if (b.overflowed()) {
    truncated_.fetch_add(1, std::memory_order_relaxed);
    b.seal();
  }
  line[b.size()] = '\n';
  write_stderr(line, b.size() + 1);
}

}  // namespace footing::platform
