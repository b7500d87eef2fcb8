// Entry point of the freestanding link check (see ../CMakeLists.txt). It references the
// library's public functions so that the linker must resolve everything they use, and
// supplies the four mem* functions that any microcontroller runtime provides.
#include <stddef.h>
#include <stdint.h>

#include "footing/locomotion_if/crc8.hpp"

extern "C" {
void* memcpy(void* d, const void* s, size_t n) {
  auto* dp = static_cast<unsigned char*>(d);
  const auto* sp = static_cast<const unsigned char*>(s);
  for (size_t i = 0; i < n; ++i) dp[i] = sp[i];
  return d;
}
void* memmove(void* d, const void* s, size_t n) {
  auto* dp = static_cast<unsigned char*>(d);
  const auto* sp = static_cast<const unsigned char*>(s);
  if (dp < sp) {
    for (size_t i = 0; i < n; ++i) dp[i] = sp[i];
  } else {
    for (size_t i = n; i > 0; --i) dp[i - 1] = sp[i - 1];
  }
  return d;
}
void* memset(void* d, int c, size_t n) {
  auto* dp = static_cast<unsigned char*>(d);
  for (size_t i = 0; i < n; ++i) dp[i] = static_cast<unsigned char>(c);
  return d;
}
int memcmp(const void* a, const void* b, size_t n) {
  const auto* ap = static_cast<const unsigned char*>(a);
  const auto* bp = static_cast<const unsigned char*>(b);
  for (size_t i = 0; i < n; ++i) {
    if (ap[i] != bp[i]) return ap[i] < bp[i] ? -1 : 1;
  }
  return 0;
}

volatile uint8_t footing_freestanding_sink;

void _start() {
  static const uint8_t msg[] = {'1', '2', '3'};
  footing_freestanding_sink = footing::loco::crc8_j1850(msg, sizeof msg);
  for (;;) {
  }
}
}
