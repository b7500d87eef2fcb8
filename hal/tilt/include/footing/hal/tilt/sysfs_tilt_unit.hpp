// The tilt unit on Linux: a hobby servo on a PWM channel of the sysfs interface
// (/sys/class/pwm/pwmchipN/pwmM/{period,duty_cycle,enable}) following the commanded
// triangle profile, and the index switch on a GPIO input. poll() (from the loop, never
// blocks) feeds index events into the TiltModel and updates the servo's pulse width;
// angle_at() answers from the model. start() exports and enables the channel.
#pragma once

#include <cstdint>
#include <string>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/hal/gpio.hpp"
#include "footing/hal/tilt_unit.hpp"
#include "footing/tilt/tilt_model.hpp"

namespace footing::hal::tilt {

// Linear servo calibration: pulse width at two known angles.
struct ServoCalibration {
  double angle_a_rad = 0.0;
  Nanoseconds pulse_a_ns = 1'500'000;
  double angle_b_rad = 0.5236;
  Nanoseconds pulse_b_ns = 1'833'000;
  [[nodiscard]] Nanoseconds pulse_for(double angle_rad) const noexcept;
};

struct TiltConfig {
  footing::tilt::TiltWave profile;
  ServoCalibration servo;
  std::string pwm_root = "/sys/class/pwm";  // tests point this at a scratch directory
  unsigned pwm_chip = 0;
  unsigned pwm_channel = 0;
  Nanoseconds pwm_period_ns = 20'000'000;  // 50 Hz servo frame
  Edge index_edge = Edge::rising;
};

struct TiltCounters {
  std::uint64_t pwm_writes = 0;
  std::uint64_t pwm_write_errors = 0;
  std::uint64_t gpio_errors = 0;
};

class SysfsTiltUnit final : public TiltUnit {
 public:
  // `index` and `clock` must outlive the unit.
  SysfsTiltUnit(TiltConfig config, GpioInput& index, const Clock& clock);
  ~SysfsTiltUnit() override;
  SysfsTiltUnit(const SysfsTiltUnit&) = delete;
  SysfsTiltUnit& operator=(const SysfsTiltUnit&) = delete;

  Status start() override;
  [[nodiscard]] Result<float> angle_at(Nanoseconds t_ns) const override;
  Status poll() override;
  void stop() override;

  // The angle the servo is being told to hold now (the profile from start()).
  [[nodiscard]] double commanded_angle_rad(Nanoseconds t_ns) const noexcept;
  [[nodiscard]] const footing::tilt::TiltModel& model() const noexcept { return model_; }
  [[nodiscard]] TiltCounters counters() const noexcept { return counters_; }

 private:
  Status write_attr(const char* name, long long value);
  Status write_duty(Nanoseconds duty_ns);

  TiltConfig config_;
  GpioInput& index_;
  const Clock& clock_;
  footing::tilt::TiltModel model_;
  std::string channel_dir_;
  int duty_fd_ = -1;
  Nanoseconds last_duty_ns_ = -1;
  Nanoseconds start_ns_ = 0;
  TiltCounters counters_{};
};

}  // namespace footing::hal::tilt
