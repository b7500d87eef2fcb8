#include "footing/hal/gpio/gpiod_lines.hpp"

#include <gpiod.h>

#include <cerrno>
#include <cstdlib>
#include <ctime>

namespace footing::hal::gpio {
namespace {

// A line by name, or by offset when the configuration gives a number.
gpiod_line* find_line(gpiod_chip* chip, const std::string& line) {
  char* end = nullptr;
  const unsigned long offset = std::strtoul(line.c_str(), &end, 10);
  if (!line.empty() && end != nullptr && *end == '\0') {
    return gpiod_chip_get_line(chip, static_cast<unsigned>(offset));
  }
  return gpiod_chip_find_line(chip, line.c_str());
}

Status open_line(const GpioLineConfig& c, gpiod_chip*& chip, gpiod_line*& line) {
  chip = gpiod_chip_open_lookup(c.chip.c_str());
  if (chip == nullptr) return fail(errno == ENOENT ? Error::not_connected : Error::io_error);
  line = find_line(chip, c.line);
  if (line == nullptr) {
    gpiod_chip_close(chip);
    chip = nullptr;
    return fail(Error::not_connected);
  }
  return ok();
}

}  // namespace

GpiodInput::~GpiodInput() { close(); }

void GpiodInput::close() noexcept {
  if (line_ != nullptr) gpiod_line_release(line_);
  if (chip_ != nullptr) gpiod_chip_close(chip_);
  line_ = nullptr;
  chip_ = nullptr;
}

Status GpiodInput::open() {
  close();
  if (auto s = open_line(config_, chip_, line_); !s) return s;
  const int flags = config_.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  if (gpiod_line_request_both_edges_events_flags(line_, config_.consumer.c_str(), flags) != 0) {
    close();
    return fail(errno == EBUSY ? Error::device_error : Error::io_error);
  }
  return ok();
}

Result<bool> GpiodInput::wait_event(GpioEvent& out, Nanoseconds timeout_ns) {
  if (line_ == nullptr) return fail(Error::not_connected);
  const Nanoseconds t = timeout_ns < 0 ? 0 : timeout_ns;
  const timespec ts{static_cast<time_t>(t / kNsPerS), static_cast<long>(t % kNsPerS)};
  const int r = gpiod_line_event_wait(line_, &ts);
  if (r == 0) return false;
  gpiod_line_event ev{};
  if (r < 0 || gpiod_line_event_read(line_, &ev) != 0) {
    ++counters_.read_errors;
    return fail(Error::io_error);
  }
  ++counters_.events;
  out.edge = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE ? Edge::rising : Edge::falling;
  out.stamp_ns = static_cast<Nanoseconds>(ev.ts.tv_sec) * kNsPerS + ev.ts.tv_nsec;
  return true;
}

Result<bool> GpiodInput::level() const {
  if (line_ == nullptr) return fail(Error::not_connected);
  const int v = gpiod_line_get_value(line_);
  if (v < 0) return fail(Error::io_error);
  return v == 1;
}

GpiodOutput::~GpiodOutput() { close(); }

void GpiodOutput::close() noexcept {
  if (line_ != nullptr) gpiod_line_release(line_);
  if (chip_ != nullptr) gpiod_chip_close(chip_);
  line_ = nullptr;
  chip_ = nullptr;
}

Status GpiodOutput::open(bool initial_high) {
  close();
  if (auto s = open_line(config_, chip_, line_); !s) return s;
  const int flags = config_.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  if (gpiod_line_request_output_flags(line_, config_.consumer.c_str(), flags, initial_high ? 1 : 0) != 0) {
    close();
    return fail(errno == EBUSY ? Error::device_error : Error::io_error);
  }
  return ok();
}

Status GpiodOutput::set(bool high) {
  if (line_ == nullptr) return fail(Error::not_connected);
  if (gpiod_line_set_value(line_, high ? 1 : 0) != 0) return fail(Error::io_error);
  return ok();
}

}  // namespace footing::hal::gpio
