// Entry point of the freestanding link check (see ../CMakeLists.txt). It references the
// library's public functions so that the linker must resolve everything they use, and
// supplies the four mem* functions that any microcontroller runtime provides.
#include <stddef.h>
#include <stdint.h>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/crc8.hpp"
#include "footing/locomotion_if/footing_loco.h"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/receiver.hpp"
#include "footing/locomotion_if/transmitter.hpp"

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

// Every public entry point, so the linker must resolve all they use. Volatile inputs
// keep the optimiser from folding the calls away.
volatile uint8_t footing_freestanding_bytes[8];
volatile uint32_t footing_freestanding_now_ms;

void _start() {
  using namespace footing::loco;
  static const uint8_t msg[] = {'1', '2', '3'};
  footing_freestanding_sink = crc8_j1850(msg, sizeof msg);
  uint8_t f[8];
  for (unsigned i = 0; i < 8; ++i) f[i] = footing_freestanding_bytes[i];
  const uint32_t now_ms = footing_freestanding_now_ms;

  TerrainTransmitter tx(kDefaultBaseId);
  TxFrame out;
  TerrainZones z;
  TerrainChange c;
  PerceptionStatus s;
  (void)tx.make(z, out);
  (void)tx.make(c, out);
  (void)tx.make(s, out);
  TerrainShape sh;
  TerrainHazard hz;
  uint8_t sat = 0;
  (void)tx.make(sh, out);
  (void)tx.make(hz, out);
  (void)encode(sh, 4, f, &sat);
  (void)encode(hz, 5, f, &sat);
  (void)decode(f, 8, Band::mid, sh);
  (void)decode(f, 8, hz);
  (void)encode(z, 1, f);
  (void)encode(c, 2, f);
  (void)encode(s, 3, f);
  (void)decode(f, 8, z);
  (void)decode(f, 8, c);
  (void)decode(f, 8, s);

  TerrainReceiver rx;
  const RxResult r = rx.on_frame(out.id, false, f, 8, now_ms);
  rx.poll(now_ms);
  GaitSelector sel;
  const GaitDecision d = sel.update(rx, now_ms);
  footing_freestanding_sink = static_cast<uint8_t>(
      static_cast<uint8_t>(r.verdict) + static_cast<uint8_t>(d.reason) + static_cast<uint8_t>(d.params.gait) +
      (d.params.speed_limit_m_per_s > 0.3F ? 1 : 0));
  footing_freestanding_sink = static_cast<uint8_t>(
      to_string(d.reason)[0] + to_string(r.verdict)[0] + to_string(DecodeStatus::ok)[0] +
      to_string(TerrainClass::sand)[0] + to_string(PerceptionState::ok)[0] + to_string(Health::ok)[0] +
      to_string(Gait::trot)[0] + to_string(Negotiability::gap)[0] + to_string(HazardKind::none)[0] +
      to_string(d.shape)[0] + sat);
  footing_freestanding_sink = static_cast<uint8_t>((rx.shape(Band::near, now_ms) != nullptr ? 1 : 0) +
                                                   (rx.hazard(now_ms) != nullptr ? 1 : 0) +
                                                   (rx.shape_seen() ? 1 : 0) + tx.saturated());
  footing_freestanding_sink =
      static_cast<uint8_t>(rx.total_failures() + rx.monitor(MessageKind::terrain_zones).age_ms(now_ms));

  // The C interface.
  static footing_loco_receiver c_rx;
  static footing_loco_selector c_sel;
  footing_loco_receiver_init(&c_rx, kDefaultBaseId);
  footing_loco_selector_init(&c_sel);
  footing_loco_selector_init_shape_required(&c_sel);
  footing_loco_decision cd;
  const int cv = footing_loco_receiver_on_frame(&c_rx, out.id, false, f, 8, now_ms);
  footing_loco_selector_update(&c_sel, &c_rx, now_ms, &cd);
  footing_freestanding_sink = static_cast<uint8_t>(cv + cd.reason + footing_loco_reason_name(cd.reason)[0] +
                                                   static_cast<int>(footing_loco_receiver_failures(&c_rx)));
  for (;;) {
  }
}
}
