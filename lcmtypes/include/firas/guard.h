/**
 * @file guard.h
 * @brief The one guard in front of lcm-gen's decoders: a bounded check of a
 *        message's raw bytes before lcm-gen allocates anything.
 *
 * lcm-gen's firas_<type>_t_decode trusts the counts a message carries: it
 * mallocs count * size (a count of 2^31-1 fails the allocation and the
 * decoder writes through NULL; a count of 2^29+1 overflows its int
 * `total_size`, the length check passes and it reads past the buffer), and
 * on a failed decode it leaves its allocations to a decode_cleanup the
 * caller must remember. firas_<type>_guard walks the bytes first, in the
 * field order of the .lcm file (LCM's layout: the 8-byte fingerprint, then
 * every field big-endian, arrays by their declared dimensions, a string as
 * an int32 length that counts its NUL and the bytes, nested structs inline
 * without a fingerprint), with 64-bit arithmetic:
 *  - the fingerprint is the type's;
 *  - every count is within 0..its bound below (the receivers' storage);
 *  - every array, string and scalar lies within the len bytes;
 *  - every string's length is 1..its bound, its last byte is its only NUL.
 * Bytes after the message are ignored, as lcm-gen does. A message that
 * passes is one lcm-gen decodes completely, with allocations bounded by the
 * bounds below (an EXEC_TASK: ~60 kB at most).
 *
 * firas_<type>_decode_guarded is the guard, then lcm-gen's decoder, with
 * decode_cleanup on every failure path: on error `out` is zeroed and owns
 * nothing; on FIRAS_OK the caller owns its arrays and frees them with
 * firas_<type>_t_decode_cleanup(out). Every receiver of these messages
 * decodes with them (execution, strategic, decision, the tools and the log
 * reader); ARM_STATE and ARM_COMMAND on a tick use the no-allocation
 * decoders of bus.h instead.
 *
 * Reasons are one line naming the message field and what was expected,
 * e.g. "exec_task_t.num_objects 2147483647, expected 0..32" or
 * "exec_task_t.psps[3]: 36 bytes at byte 175, 6 left (truncated)".
 *
 * Codes (every function): FIRAS_OK; FIRAS_ERR_INVALID_ARG (buf NULL, len <
 * 0, out NULL, or not this type's fingerprint); FIRAS_ERR_SIZE (truncated,
 * a count or string length out of its bound, a string without its NUL or
 * with one before its end).
 * Guards never allocate; all are thread-safe on distinct arguments.
 * tests/lcmtypes/test_guard.c and the fuzzers of tests/fuzz/ check them.
 */
#ifndef FIRAS_GUARD_H
#define FIRAS_GUARD_H

#include <stddef.h>

#include "firas/scenario.h" /* FIRAS_MAX_* */
#include "firas/status.h"
#include "firas_action_status_t.h"
#include "firas_action_t.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"
#include "firas_objects_t.h"
#include "firas_mission_status_t.h"
#include "firas_scenario_msg_t.h"
#include "firas_scenario_request_t.h"
#include "firas_world_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * The bounds of counts that have no FIRAS_MAX_* of their own. Counts that
 * have one use it: joints FIRAS_MAX_JOINTS; objects (exec_task_t,
 * exec_status_t, action_status_t active and holding) FIRAS_MAX_OBJECTS;
 * an object's primitives and voids FIRAS_MAX_OBJECT_PRIMS; PSPs
 * FIRAS_MAX_PSPS; a path FIRAS_MAX_PATH; via-points FIRAS_MAX_VIA.
 * Values that count nothing in the message (action_status_t
 * num_active_psps, action_t unlock_attempts) are not the guard's business.
 */
/** Unlocking attempts one ACTION_STATUS may report (strategic keeps 16). */
#define FIRAS_MSG_MAX_ATTEMPTS 64
/** Longest action_status_t.detail, its NUL included (strategic writes 240). */
#define FIRAS_MSG_MAX_DETAIL 4096
/** Longest scenario_msg_t.name and .path, NUL included (PATH_MAX). */
#define FIRAS_MSG_MAX_NAME 4096
/** Longest scenario_msg_t.json, NUL included: 16 MiB (shipped scenarios
 *  are under 10 kB). */
#define FIRAS_MSG_MAX_TEXT (16 << 20)

/** Checks len bytes at buf as one message of the type (see the file
 *  comment). why: one line on error (may be NULL, whylen 0). */
firas_status_t firas_arm_state_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_arm_command_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_exec_task_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_exec_status_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_action_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_action_status_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_scenario_msg_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_objects_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_world_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_mission_status_guard(const void *buf, int len, char *why, size_t whylen);
firas_status_t firas_scenario_request_guard(const void *buf, int len, char *why, size_t whylen);

/** The guard, then lcm-gen's decoder into out (see the file comment:
 *  out zeroed on error; on FIRAS_OK free with its decode_cleanup).
 *  Allocates the message's arrays (bounded as above). */
firas_status_t firas_arm_state_decode_guarded(const void *buf, int len, firas_arm_state_t *out,
                                              char *why, size_t whylen);
firas_status_t firas_arm_command_decode_guarded(const void *buf, int len,
                                                firas_arm_command_t *out, char *why,
                                                size_t whylen);
firas_status_t firas_exec_task_decode_guarded(const void *buf, int len, firas_exec_task_t *out,
                                              char *why, size_t whylen);
firas_status_t firas_exec_status_decode_guarded(const void *buf, int len,
                                                firas_exec_status_t *out, char *why,
                                                size_t whylen);
firas_status_t firas_action_decode_guarded(const void *buf, int len, firas_action_t *out,
                                           char *why, size_t whylen);
firas_status_t firas_action_status_decode_guarded(const void *buf, int len,
                                                  firas_action_status_t *out, char *why,
                                                  size_t whylen);
firas_status_t firas_scenario_msg_decode_guarded(const void *buf, int len,
                                                 firas_scenario_msg_t *out, char *why,
                                                 size_t whylen);
firas_status_t firas_objects_decode_guarded(const void *buf, int len, firas_objects_t *out,
                                            char *why, size_t whylen);
firas_status_t firas_world_decode_guarded(const void *buf, int len, firas_world_t *out,
                                          char *why, size_t whylen);
firas_status_t firas_mission_status_decode_guarded(const void *buf, int len,
                                                   firas_mission_status_t *out, char *why,
                                                   size_t whylen);
firas_status_t firas_scenario_request_decode_guarded(const void *buf, int len,
                                                     firas_scenario_request_t *out, char *why,
                                                     size_t whylen);

#ifdef __cplusplus
}
#endif
#endif
