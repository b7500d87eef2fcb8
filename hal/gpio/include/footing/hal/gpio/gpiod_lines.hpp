// GPIO lines through libgpiod 1.6: edge events with kernel timestamps on inputs (tilt
// index switch, the scanner's sync output, the e-stop) and levels on outputs (status LED).
// Chip and line come from configuration, by name ("gpiochip0", "TILT_INDEX") or by
// number ("0", "17"). open() may block briefly (it is start-up); wait_event() waits at most
// its timeout and never allocates; the kernel stamps events with CLOCK_MONOTONIC (the
// same clock as footing::platform::MonotonicClock), so stamps compare with scan stamps.
//
// Debian's kernels lack gpio-sim, so these classes are only compiled and smoke-tested here;
// the logic that consumes GPIO events is tested against ScriptedGpioInput (hal/sim).
#pragma once

#include <cstdint>
#include <string>

#include "footing/core/error.hpp"
#include "footing/hal/gpio.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace footing::hal::gpio {

struct GpioLineConfig {
  std::string chip;     // "gpiochip0", "/dev/gpiochip0", a label, or a number
  std::string line;     // the line's name in the device tree, or its offset
  bool active_low = false;
  std::string consumer = "footing";
};

struct GpioLineCounters {
  std::uint64_t events = 0;
  std::uint64_t read_errors = 0;  // event waits or reads the kernel refused
};

class GpiodInput final : public GpioInput {
 public:
  explicit GpiodInput(GpioLineConfig config) : config_(std::move(config)) {}
  ~GpiodInput() override;
  GpiodInput(const GpiodInput&) = delete;
  GpiodInput& operator=(const GpiodInput&) = delete;

  // Requests the line for both-edge events. not_connected when the chip or line is absent.
  Status open();
  void close() noexcept;
  Result<bool> wait_event(GpioEvent& out, Nanoseconds timeout_ns) override;
  [[nodiscard]] Result<bool> level() const override;
  [[nodiscard]] GpioLineCounters counters() const noexcept { return counters_; }

 private:
  GpioLineConfig config_;
  gpiod_chip* chip_ = nullptr;
  gpiod_line* line_ = nullptr;
  GpioLineCounters counters_{};
};

class GpiodOutput final : public GpioOutput {
 public:
  explicit GpiodOutput(GpioLineConfig config) : config_(std::move(config)) {}
  ~GpiodOutput() override;
  GpiodOutput(const GpiodOutput&) = delete;
  GpiodOutput& operator=(const GpiodOutput&) = delete;

  Status open(bool initial_high = false);
  void close() noexcept;
  Status set(bool high) override;

 private:
  GpioLineConfig config_;
  gpiod_chip* chip_ = nullptr;
  gpiod_line* line_ = nullptr;
};

}  // namespace footing::hal::gpio
