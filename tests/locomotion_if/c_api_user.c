/* A locomotion controller written in C, as far as the tests need one: compiled as C99
 * against footing_loco.h, so the header stays valid C. */
#include "footing/locomotion_if/footing_loco.h"

#include "c_api_user.h"

static footing_loco_receiver g_rx;
static footing_loco_selector g_sel;

void c_user_init(uint16_t base_id) {
  footing_loco_receiver_init(&g_rx, base_id);
  footing_loco_selector_init(&g_sel);
}

void c_user_init_shape_required(uint16_t base_id) {
  footing_loco_receiver_init(&g_rx, base_id);
  footing_loco_selector_init_shape_required(&g_sel);
}

int c_user_frame(uint32_t id, const uint8_t* data, size_t len, uint32_t now_ms) {
  return footing_loco_receiver_on_frame(&g_rx, id, false, data, len, now_ms);
}

footing_loco_decision c_user_decide(uint32_t now_ms) {
  footing_loco_decision d;
  footing_loco_selector_update(&g_sel, &g_rx, now_ms, &d);
  return d;
}

uint32_t c_user_failures(void) {
  return footing_loco_receiver_failures(&g_rx);
}
