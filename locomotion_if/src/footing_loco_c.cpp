// The C interface (footing_loco.h): placement-new into caller-owned storage.
#include "footing/locomotion_if/footing_loco.h"

#include <new>

#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/receiver.hpp"

using footing::loco::GaitSelector;
using footing::loco::TerrainReceiver;

static_assert(sizeof(TerrainReceiver) <= FOOTING_LOCO_RECEIVER_BYTES, "grow FOOTING_LOCO_RECEIVER_BYTES");
static_assert(sizeof(GaitSelector) <= FOOTING_LOCO_SELECTOR_BYTES, "grow FOOTING_LOCO_SELECTOR_BYTES");
static_assert(alignof(TerrainReceiver) <= alignof(uint64_t) && alignof(GaitSelector) <= alignof(uint64_t),
              "storage alignment");
static_assert(static_cast<int>(footing::loco::FrameVerdict::not_ours) == FOOTING_LOCO_NOT_OURS,
              "verdict values");
static_assert(static_cast<int>(footing::loco::Gait::crawl) == FOOTING_LOCO_CRAWL, "gait values");
static_assert(static_cast<int>(footing::loco::Gait::stand) == FOOTING_LOCO_STAND, "gait values");
static_assert(static_cast<int>(footing::loco::ShapeVerdict::stop) == FOOTING_LOCO_SHAPE_STOP, "shape values");

namespace {
TerrainReceiver* rx_of(footing_loco_receiver* r) {
  return std::launder(reinterpret_cast<TerrainReceiver*>(r->u.bytes));
}
const TerrainReceiver* rx_of(const footing_loco_receiver* r) {
  return std::launder(reinterpret_cast<const TerrainReceiver*>(r->u.bytes));
}
GaitSelector* sel_of(footing_loco_selector* s) {
  return std::launder(reinterpret_cast<GaitSelector*>(s->u.bytes));
}
}  // namespace

extern "C" {

void footing_loco_receiver_init(footing_loco_receiver* rx, uint16_t base_id) {
  footing::loco::ReceiverConfig cfg;
  cfg.base_id = base_id;
  new (rx->u.bytes) TerrainReceiver(cfg);  // trivially destructible: no deinit needed
}

int footing_loco_receiver_on_frame(footing_loco_receiver* rx, uint32_t id, bool extended, const uint8_t* data,
                                   size_t len, uint32_t now_ms) {
  return static_cast<int>(rx_of(rx)->on_frame(id, extended, data, len, now_ms).verdict);
}

uint32_t footing_loco_receiver_failures(const footing_loco_receiver* rx) {
  return rx_of(rx)->total_failures();
}

void footing_loco_selector_init(footing_loco_selector* sel) {
  new (sel->u.bytes) GaitSelector();
}

void footing_loco_selector_init_shape_required(footing_loco_selector* sel) {
  footing::loco::SelectorConfig cfg;
  cfg.shape_mode = footing::loco::ShapeMode::required;
  new (sel->u.bytes) GaitSelector(cfg);
}

void footing_loco_selector_update(footing_loco_selector* sel, footing_loco_receiver* rx, uint32_t now_ms,
                                  footing_loco_decision* out) {
  const footing::loco::GaitDecision d = sel_of(sel)->update(*rx_of(rx), now_ms);
  out->gait = static_cast<uint8_t>(d.params.gait);
  out->active_class = static_cast<uint8_t>(d.active_class);
  out->reason = static_cast<uint8_t>(d.reason);
  out->fallback = d.fallback;
  out->changed = d.changed;
  out->step_height_m = d.params.step_height_m;
  out->duty_factor = d.params.duty_factor;
  out->speed_limit_m_per_s = d.params.speed_limit_m_per_s;
  out->stance_width_m = d.params.stance_width_m;
  out->stride_length_m = d.params.stride_length_m;
  out->shape = static_cast<uint8_t>(d.shape);
  out->step_mm = d.step_mm;
}

const char* footing_loco_reason_name(uint8_t reason) {
  return footing::loco::to_string(static_cast<footing::loco::DecisionReason>(reason));
}

}  // extern "C"
