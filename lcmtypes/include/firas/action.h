/**
 * @file action.h
 * @brief The ACTION message (firas_action_t): one codec for its sender
 *        (decision) and its receiver (strategic).
 *
 * An action carries one plan operation (firas_plan_op_t, scenario.h):
 * firas_action_from_op() writes it for a sender, firas_action_to_op() reads
 * it back for a receiver and judges it, one line naming the message path
 * and what was expected on error (e.g. "path_tolerance[2] = 0, expected
 * finite > 0"), the text strategic reports as BAD_ACTION.
 *
 * Nothing here allocates; every function is pure (thread-safe on distinct
 * arguments).
 */
#ifndef FIRAS_ACTION_H
#define FIRAS_ACTION_H

#include <stddef.h>
#include <stdint.h>

#include "firas/scenario.h"
#include "firas/status.h"
#include "firas_action_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What an action's arrays point into (fixed size: static or heap). */
typedef struct {
  double path[FIRAS_MAX_PATH][3];
  double path_tolerance[FIRAS_MAX_PATH];
  double via[FIRAS_MAX_VIA][3];
  int8_t via_has_posture[FIRAS_MAX_VIA];
  double via_posture[FIRAS_MAX_VIA][FIRAS_MAX_JOINTS];
} firas_action_storage_t;

/**
 * Fills `msg` (everything but utime) from plan operation `op`.
 * @param action_id   > 0
 * @param num_joints  the arm's joint count (the postures' length), 1..FIRAS_MAX_JOINTS
 * @param storage     caller-owned; msg's arrays point into it (must outlive msg)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL, action_id <= 0, a count
 *         out of range: msg is then unchanged).
 */
firas_status_t firas_action_from_op(const firas_plan_op_t *op, int64_t action_id,
                                    int num_joints,
                                    firas_action_storage_t *storage,
                                    firas_action_t *msg);

/**
 * Reads and judges an action for an arm of `num_joints` joints with
 * limits lower/upper (the postures must lie strictly inside): action_id >
 * 0, a known op with its own fields (MOVE: no path, hold_s 0; PATH: 1..
 * FIRAS_MAX_PATH points, goal == the last; HOLD: hold_s > 0), every value
 * finite and in the range action_t.lcm gives, unit vectors of unit length
 * (within 1e-6), counts in range and arrays non-NULL when counted,
 * num_joints == the arm's when a posture is given.
 * @param out  receives the operation (zeroed first; on error, partial)
 * @param why  one line on error; may be NULL (len 0)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a structural or range fault);
 *         FIRAS_ERR_NONFINITE (a non-finite value).
 */
firas_status_t firas_action_to_op(const firas_action_t *msg, int num_joints,
                                  const double *lower, const double *upper,
                                  firas_plan_op_t *out, char *why, size_t len);

#ifdef __cplusplus
}
#endif
#endif
