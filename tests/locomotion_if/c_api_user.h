/* Functions of c_api_user.c, for the C++ test that drives it. */
#ifndef FOOTING_TESTS_C_API_USER_H
#define FOOTING_TESTS_C_API_USER_H
#include "footing/locomotion_if/footing_loco.h"
#ifdef __cplusplus
extern "C" {
#endif
void c_user_init(uint16_t base_id);
void c_user_init_shape_required(uint16_t base_id);
int c_user_frame(uint32_t id, const uint8_t* data, size_t len, uint32_t now_ms);
footing_loco_decision c_user_decide(uint32_t now_ms);
uint32_t c_user_failures(void);
#ifdef __cplusplus
}
#endif
#endif
