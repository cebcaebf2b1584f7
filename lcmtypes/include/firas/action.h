/**
 * @file action.h
 * @brief The ACTION message (firas_action_t): one codec for its sender
 *        (decision) and its receiver (strategic).
 *
 * An action carries one plan operation (firas_plan_op_t, scenario.h):
 * firas_action_from_op() writes it for a sender, firas_action_to_op() reads
 * it back for a receiver and judges it, one line naming the message path
 * and what was expected on error (e.g. "path_tolerance[2] = 0, expected
 * finite > 0 (m)"), the text strategic reports as BAD_ACTION.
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

/** What an action's arrays point into (fixed size, ~4 kB: static or heap).
 *  lcm-gen gives a two-dimensional array as an array of row pointers
 *  (double **): the *_rows point into the rows above. */
typedef struct {
  double path[FIRAS_MAX_PATH][3];
  double path_tolerance[FIRAS_MAX_PATH];
  double via[FIRAS_MAX_VIA][3];
  int8_t via_has_posture[FIRAS_MAX_VIA];
  double via_posture[FIRAS_MAX_VIA][FIRAS_MAX_JOINTS];
  double *path_rows[FIRAS_MAX_PATH];
  double *via_rows[FIRAS_MAX_VIA];
  double *via_posture_rows[FIRAS_MAX_VIA];
} firas_action_storage_t;

/**
 * Fills `msg` (everything but utime, which is kept) from plan operation
 * `op`: op codes mapped (FIRAS_OP_MOVE -> OP_MOVE, ...), values copied as
 * they are, not judged (the receiver does); msg.num_joints is num_joints
 * if a via gives a posture, else 0.
 * @param op          the operation (borrowed)
 * @param action_id   > 0
 * @param num_joints  the arm's joint count (the postures' length), 1..FIRAS_MAX_JOINTS
 * @param storage     caller-owned; msg's arrays point into it (must outlive
 *                    msg; the next call with it overwrites it)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL, action_id <= 0, an op or
 *         attitude kind or a count out of range: msg is then unchanged).
 */
firas_status_t firas_action_from_op(const firas_plan_op_t *op, int64_t action_id,
                                    int num_joints,
                                    firas_action_storage_t *storage,
                                    firas_action_t *msg);

/**
 * Reads and judges an action for an arm of `num_joints` joints with
 * limits lower/upper (the postures must lie strictly inside): utime >= 0,
 * action_id > 0, a known op with its own fields (MOVE: no path, hold_s 0;
 * PATH: 1..FIRAS_MAX_PATH points, goal == the last, bit for bit; HOLD:
 * 0 < hold_s < timeout_s, no path), every value finite and in the range
 * action_t.lcm gives (attitude_angle in (0, pi]; NONE: angle and gain 0),
 * unit vectors of unit length (within 1e-6), counts in range and arrays
 * (and their rows) non-NULL when counted, num_joints == the arm's when a
 * posture is given and 0 otherwise, posture_gain > 0 with a posture and 0
 * without. Counts are judged before the arrays they count are read.
 * Fields the op does not use come out 0, so that from_op then to_op gives
 * back a loaded operation exactly.
 * @param lower, upper  the arm's joint limits (num_joints each); may be
 *                      NULL when no posture is given
 * @param out  receives the operation (zeroed first; on error, partial)
 * @param why  one line on error, naming the field (e.g. "path_tolerance[2]
 *             = 0, expected finite > 0 (m)"); may be NULL (len 0)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL msg/out, num_joints out
 *         of 1..FIRAS_MAX_JOINTS, a structural or range fault);
 *         FIRAS_ERR_NONFINITE (a non-finite value).
 */
firas_status_t firas_action_to_op(const firas_action_t *msg, int num_joints,
                                  const double *lower, const double *upper,
                                  firas_plan_op_t *out, char *why, size_t len);

#ifdef __cplusplus
}
#endif
#endif
