/**
 * @file scn_msg.h
 * @brief SCENARIO messages (scenario_t.lcm) without lcm-gen's
 *        firas_scenario_t in sight: it has the name of scenario.h's struct.
 */
#ifndef FIRAS_RENDER_SCN_MSG_H
#define FIRAS_RENDER_SCN_MSG_H

#include <stdint.h>

/**
 * Decodes a SCENARIO message: *json receives a malloc'd copy of its text
 * (caller frees). Returns 0, or -1 if the bytes are not a scenario_t.
 */
int rnd_scenario_msg_decode(const void *data, int len, int64_t *utime,
                            char **json);

/** Encodes one (malloc'd *buf, caller frees). Returns 0 or -1. */
int rnd_scenario_msg_encode(int64_t utime, const char *name, const char *path,
                            const char *json, void **buf, int *len);

#endif
