#include "footing/hal/tilt/sysfs_tilt_unit.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace footing::hal::tilt {
namespace {

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

bool write_file(const std::string& path, long long value) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%lld\n", value);
  const bool done = ::write(fd, buf, static_cast<std::size_t>(n)) == n;
  return ::close(fd) == 0 && done;
}

}  // namespace

Nanoseconds ServoCalibration::pulse_for(double angle_rad) const noexcept {
  const double span = angle_b_rad - angle_a_rad;
  if (span == 0.0) return pulse_a_ns;
  const double f = (angle_rad - angle_a_rad) / span;
  return pulse_a_ns + static_cast<Nanoseconds>(std::llround(f * static_cast<double>(pulse_b_ns - pulse_a_ns)));
}

SysfsTiltUnit::SysfsTiltUnit(TiltConfig config, GpioInput& index, const Clock& clock)
    : config_(std::move(config)), index_(index), clock_(clock), model_(config_.profile) {
  channel_dir_ = config_.pwm_root + "/pwmchip" + std::to_string(config_.pwm_chip) + "/pwm" +
                 std::to_string(config_.pwm_channel);
}

SysfsTiltUnit::~SysfsTiltUnit() { stop(); }

Status SysfsTiltUnit::write_attr(const char* name, long long value) {
  if (!write_file(channel_dir_ + "/" + name, value)) {
    ++counters_.pwm_write_errors;
    return fail(Error::io_error);
  }
  ++counters_.pwm_writes;
  return ok();
}

Status SysfsTiltUnit::write_duty(Nanoseconds duty_ns) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%lld\n", static_cast<long long>(duty_ns));
  // pwrite at 0 on the kept-open attribute: no open/close in the loop. ftruncate only
  // matters for the plain files tests use; sysfs ignores it.
  if (::pwrite(duty_fd_, buf, static_cast<std::size_t>(n), 0) != n) {
    ++counters_.pwm_write_errors;
    return fail(Error::io_error);
  }
  if (::ftruncate(duty_fd_, n) != 0) {
  }
  ++counters_.pwm_writes;
  last_duty_ns_ = duty_ns;
  return ok();
}

Status SysfsTiltUnit::start() {
  if (!exists(channel_dir_)) {
    // Exporting creates pwmM/ (udev may take a moment to fix its permissions).
    const std::string chip = config_.pwm_root + "/pwmchip" + std::to_string(config_.pwm_chip);
    if (!exists(chip)) return fail(Error::not_connected);
    if (!write_file(chip + "/export", config_.pwm_channel) || !exists(channel_dir_)) return fail(Error::io_error);
  }
  // Order matters to the kernel: the period first (duty must never exceed it).
  if (auto s = write_attr("period", config_.pwm_period_ns); !s) return s;
  start_ns_ = clock_.now_ns();
  const Nanoseconds duty = config_.servo.pulse_for(commanded_angle_rad(start_ns_));
  if (auto s = write_attr("duty_cycle", duty); !s) return s;
  if (auto s = write_attr("enable", 1); !s) return s;
  duty_fd_ = ::open((channel_dir_ + "/duty_cycle").c_str(), O_WRONLY | O_CLOEXEC);
  if (duty_fd_ < 0) return fail(Error::io_error);
  last_duty_ns_ = duty;
  model_.reset();
  return ok();
}

double SysfsTiltUnit::commanded_angle_rad(Nanoseconds t_ns) const noexcept {
  const double cycles = static_cast<double>(t_ns - start_ns_) / static_cast<double>(config_.profile.period_ns);
  return config_.profile.angle_at_phase(cycles);
}

Status SysfsTiltUnit::poll() {
  GpioEvent ev{};
  for (int i = 0; i < 16; ++i) {  // bounded: a chattering switch cannot hold the loop
    auto r = index_.wait_event(ev, 0);
    if (!r) {
      ++counters_.gpio_errors;
      break;
    }
    if (!*r) break;
    if (ev.edge == config_.index_edge) model_.add_index(ev.stamp_ns);
  }
  if (duty_fd_ < 0) return fail(Error::not_connected);
  const Nanoseconds duty = config_.servo.pulse_for(commanded_angle_rad(clock_.now_ns()));
  // The servo resolves about 1 us; writing less often spares the loop a syscall.
  if (std::llabs(duty - last_duty_ns_) >= 1000) return write_duty(duty);
  return ok();
}

Result<float> SysfsTiltUnit::angle_at(Nanoseconds t_ns) const { return model_.angle_at(t_ns); }

void SysfsTiltUnit::stop() {
  if (duty_fd_ >= 0) {
    ::close(duty_fd_);
    duty_fd_ = -1;
    (void)write_attr("enable", 0);
  }
}

}  // namespace footing::hal::tilt
