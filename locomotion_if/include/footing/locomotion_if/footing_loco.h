/* C interface to the receiving side of the terrain contract (docs/can-contract.md), for
 * locomotion controllers written in C. Wraps TerrainReceiver and GaitSelector with their
 * default configuration except the base id. Storage is caller-owned (static or on the
 * stack): nothing allocates, nothing blocks, every call is O(1). Not thread-safe: one
 * owner per object. Freestanding: only stdbool/stddef/stdint. */
#ifndef FOOTING_LOCO_H
#define FOOTING_LOCO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Opaque, suitably aligned storage; sizes are checked against the C++ objects. */
#define FOOTING_LOCO_RECEIVER_BYTES 768
#define FOOTING_LOCO_SELECTOR_BYTES 512
typedef struct { union { uint64_t align; unsigned char bytes[FOOTING_LOCO_RECEIVER_BYTES]; } u; } footing_loco_receiver;
typedef struct { union { uint64_t align; unsigned char bytes[FOOTING_LOCO_SELECTOR_BYTES]; } u; } footing_loco_selector;

/* Frame verdicts: the values of footing::loco::FrameVerdict. */
enum {
  FOOTING_LOCO_ACCEPTED = 0,
  FOOTING_LOCO_ACCEPTED_LOST = 1,
  FOOTING_LOCO_SYNCING = 2,
  FOOTING_LOCO_REPEATED = 3,
  FOOTING_LOCO_OUT_OF_SEQUENCE = 4,
  FOOTING_LOCO_WRONG_LENGTH = 5,
  FOOTING_LOCO_BAD_CRC = 6,
  FOOTING_LOCO_INVALID_VALUE = 7,
  FOOTING_LOCO_NOT_OURS = 8
};

/* Gaits: the values of footing::loco::Gait. */
enum { FOOTING_LOCO_TROT = 0, FOOTING_LOCO_WALK = 1, FOOTING_LOCO_CRAWL = 2, FOOTING_LOCO_HIGH_STEP = 3, FOOTING_LOCO_STAND = 4 };

/* Shape verdicts: the values of footing::loco::ShapeVerdict. */
enum {
  FOOTING_LOCO_SHAPE_NOT_USED = 0,
  FOOTING_LOCO_SHAPE_CLEAR = 1,
  FOOTING_LOCO_SHAPE_UNKNOWN = 2,
  FOOTING_LOCO_SHAPE_HIGH_STEP = 3,
  FOOTING_LOCO_SHAPE_STOP = 4
};

typedef struct {
  uint8_t gait;           /* FOOTING_LOCO_TROT / _WALK / _CRAWL / _HIGH_STEP / _STAND */
  uint8_t active_class;   /* TerrainClass wire value; 0 (unknown) = fallback gait */
  uint8_t reason;         /* footing::loco::DecisionReason value; see footing_loco_reason_name */
  bool fallback;
  bool changed;
  float step_height_m;
  float duty_factor;
  float speed_limit_m_per_s;
  float stance_width_m;
  float stride_length_m;
  uint8_t shape;          /* FOOTING_LOCO_SHAPE_*: what the shape messages did to this decision */
  uint16_t step_mm;       /* the step the high-step gait is sized for */
} footing_loco_decision;

/* Receiver for ids base_id + 0..6 (base_id > 0x7F9: the default 0x120 is used). */
void footing_loco_receiver_init(footing_loco_receiver* rx, uint16_t base_id);
/* One received frame at now_ms (monotonic ms, may wrap). Returns a FOOTING_LOCO_* verdict. */
int footing_loco_receiver_on_frame(footing_loco_receiver* rx, uint32_t id, bool extended, const uint8_t* data,
                                   size_t len, uint32_t now_ms);
/* Sum of every failure counter over all messages. */
uint32_t footing_loco_receiver_failures(const footing_loco_receiver* rx);

/* Selector with the default gait table and hysteresis; shape rules from the first shape
 * frame on (an old, terrain-1 sender keeps the class-only behaviour). */
void footing_loco_selector_init(footing_loco_selector* sel);
/* The same, but the sender is known to send shape: absent shape is unknown shape. */
void footing_loco_selector_init_shape_required(footing_loco_selector* sel);
/* One decision at now_ms from the receiver's fresh messages (polls its timeouts). */
void footing_loco_selector_update(footing_loco_selector* sel, footing_loco_receiver* rx, uint32_t now_ms,
                                  footing_loco_decision* out);
/* Lower-case name of a decision reason ("switched", "no_heartbeat", ...). */
const char* footing_loco_reason_name(uint8_t reason);

#ifdef __cplusplus
}
#endif

#endif /* FOOTING_LOCO_H */
