// Overflow-safe arithmetic on stamps (signed 64-bit nanoseconds, see clock.hpp).
//
// Stamps that come from outside the process (a candump log, a recording, a device's
// counter) are range-checked to [-kMaxStampNs, kMaxStampNs] where they enter
// (stamp_in_range). kMaxStampNs is 4e18 ns, about 126 years of monotonic time (a test's
// simulated clock may start below 0): the sum or the difference of two in-range stamps
// still fits in an int64, so code downstream of an entry check
// may add a period to a stamp without thinking. Code that cannot rely on an entry check
// (a receiver fed by anything on a bus) uses the saturating helpers below, which never
// overflow for any input. Pure and constexpr; no OS headers.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "footing/core/clock.hpp"

namespace footing {

inline constexpr Nanoseconds kMaxStampNs = 4'000'000'000'000'000'000;    // ~126.8 years
inline constexpr std::int64_t kMaxStampSeconds = kMaxStampNs / kNsPerS;  // 4'000'000'000

constexpr bool stamp_in_range(Nanoseconds t_ns) noexcept {
  return t_ns >= -kMaxStampNs && t_ns <= kMaxStampNs;
}

constexpr std::optional<Nanoseconds> checked_add_ns(Nanoseconds a, Nanoseconds b) noexcept {
  Nanoseconds r = 0;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

constexpr std::optional<Nanoseconds> checked_sub_ns(Nanoseconds a, Nanoseconds b) noexcept {
  Nanoseconds r = 0;
  if (__builtin_sub_overflow(a, b, &r)) return std::nullopt;
  return r;
}

constexpr std::optional<Nanoseconds> checked_mul_ns(Nanoseconds a, std::int64_t b) noexcept {
  Nanoseconds r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}

// a + b, clamped to the int64 range instead of overflowing.
constexpr Nanoseconds saturating_add_ns(Nanoseconds a, Nanoseconds b) noexcept {
  Nanoseconds r = 0;
  if (__builtin_add_overflow(a, b, &r)) {
    return b > 0 ? std::numeric_limits<Nanoseconds>::max() : std::numeric_limits<Nanoseconds>::min();
  }
  return r;
}

// a - b, clamped to the int64 range instead of overflowing.
constexpr Nanoseconds saturating_sub_ns(Nanoseconds a, Nanoseconds b) noexcept {
  Nanoseconds r = 0;
  if (__builtin_sub_overflow(a, b, &r)) {
    return b < 0 ? std::numeric_limits<Nanoseconds>::max() : std::numeric_limits<Nanoseconds>::min();
  }
  return r;
}

// seconds + microseconds (candump's "(s.us)", no sign) to nanoseconds. nullopt unless
// 0 <= micros <= 999'999 and 0 <= seconds <= kMaxStampSeconds.
constexpr std::optional<Nanoseconds> stamp_from_seconds_micros(std::int64_t seconds,
                                                               std::int64_t micros) noexcept {
  if (micros < 0 || micros > 999'999 || seconds < 0 || seconds > kMaxStampSeconds) return std::nullopt;
  const Nanoseconds t = seconds * kNsPerS + micros * kNsPerUs;  // <= 4e18 + 1e9: fits
  if (t > kMaxStampNs) return std::nullopt;
  return t;
}

// A double (nanoseconds) to Nanoseconds: rounded, clamped to the int64 range; NaN -> 0.
// (Converting an out-of-range double to an integer directly is undefined behaviour.)
inline Nanoseconds saturating_ns_from_double(double ns) noexcept {
  if (std::isnan(ns)) return 0;
  // 2^63 is exactly representable; anything >= it does not fit.
  constexpr double kTwo63 = 9'223'372'036'854'775'808.0;
  if (ns >= kTwo63) return std::numeric_limits<Nanoseconds>::max();
  if (ns <= -kTwo63) return std::numeric_limits<Nanoseconds>::min();
  return static_cast<Nanoseconds>(std::llround(ns));
}

}  // namespace footing
