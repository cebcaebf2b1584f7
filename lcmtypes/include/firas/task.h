/**
 * @file task.h
 * @brief The EXEC_TASK message (firas_exec_task_t) and the field of forces
 *        it carries: one codec for every sender and receiver.
 *
 * A task is a header (task_id, goal, gains, when it counts as reached or
 * stalled) and a field of forces (firas_field_t, model/include/firas/
 * field.h). firas_task_from_field() writes the field part of a message for
 * a sender; firas_task_to_field() reads it back for a receiver, judging the
 * message's structure and then the field with firas_field_check(), the one
 * statement of a valid field; firas_task_check_header() judges the rest.
 * Each reason is one line naming the message path and what was expected
 * (e.g. "psps[2].link 4, expected 0..3"), the text firas-execution logs
 * when it drops a task.
 *
 * Nothing here allocates; every function is pure (thread-safe on distinct
 * arguments).
 */
#ifndef FIRAS_TASK_H
#define FIRAS_TASK_H

#include <stddef.h>

#include "firas/field.h"
#include "firas/status.h"
#include "firas_exec_task_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a message's arrays point into (fixed size, ~30 kB: static or heap). */
typedef struct {
  firas_object_msg_t objects[FIRAS_MAX_OBJECTS];
  firas_primitive_msg_t primitives[FIRAS_MAX_OBJECTS][FIRAS_MAX_OBJECT_PRIMS];
  firas_primitive_msg_t voids[FIRAS_MAX_OBJECTS][FIRAS_MAX_OBJECT_PRIMS];
  firas_psp_t psps[FIRAS_MAX_PSPS];
  double rho_q[FIRAS_MAX_JOINTS];
  int32_t object_ids[FIRAS_MAX_OBJECTS]; /**< the field's object_id */
  /** Room for a sender's joint posture (posture_q, posture_kq point here;
   *  firas_task_from_field() leaves them alone). */
  double posture_q[FIRAS_MAX_JOINTS], posture_kq[FIRAS_MAX_JOINTS];
} firas_task_storage_t;

/**
 * Fills the field part of `msg` (potential, objects with their primitives
 * and voids, psps, approach_speed, eta_q, num_joints and rho_q) from `f`;
 * the rest of msg is left as it was. Values are copied as they are, not
 * judged (a receiver does that); object names and contact modes are not
 * sent.
 * @param f           the field (borrowed)
 * @param num_joints  the model's joint count (rho_q's length), 1..FIRAS_MAX_JOINTS
 * @param storage     caller-owned; msg's arrays point into it, so it must
 *                    outlive every use of msg (and is overwritten by the
 *                    next call with the same storage)
 * @param msg         the message to complete
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL pointer, num_joints or a
 *         count of objects, PSPs, primitives or voids out of range: msg is
 *         then unchanged).
 */
firas_status_t firas_task_from_field(const firas_field_t *f, int num_joints,
                                     firas_task_storage_t *storage,
                                     firas_exec_task_t *msg);

/**
 * Reads the field part of a message for a model of `num_joints` joints.
 * Judges the message first: every array non-NULL when its count is > 0,
 * num_joints == the model's, every rho_q finite > 0 (even when eta_q is 0),
 * approach_speed finite and the joint posture (firas_task_check_posture(),
 * here because it needs the model's joints); then the field it converts
 * to, with firas_field_check(). The posture itself is not part of the
 * field: the receiver copies posture_q and posture_kq from the message. Objects are named "task object <i>", with contact
 * FIRAS_CONTACT_PHYSICAL (the plant's business).
 * @param msg         the message (borrowed; out keeps nothing of it)
 * @param num_joints  the model's joint count, 1..FIRAS_MAX_JOINTS
 * @param out         receives the field (zeroed first; on error, partial)
 * @param why         one line on error, e.g. "objects[1].primitives[0].size[2]
 *                    = -1, expected finite > 0 (box)"; may be NULL (len 0)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL msg/out, a structural fault,
 *         or firas_field_check()'s); FIRAS_ERR_NONFINITE (a NaN
 *         approach_speed or rho_q, or firas_field_check()'s).
 */
firas_status_t firas_task_to_field(const firas_exec_task_t *msg, int num_joints,
                                   firas_field_t *out, char *why, size_t len);

/**
 * The PSPs of a message alone (for a receiver that draws them and needs
 * nothing else): psps non-NULL when num_psps > 0, then converted into
 * `out` and judged by firas_field_check_psps().
 * @param num_joints  highest link + 1 accepted (the model's joint count, or
 *                    FIRAS_MAX_JOINTS when no model is at hand)
 * @param out         receives msg->num_psps PSPs (FIRAS_MAX_PSPS room)
 * @return FIRAS_OK; firas_field_check_psps()'s codes; FIRAS_ERR_INVALID_ARG
 *         (NULL msg/out, NULL psps).
 */
firas_status_t firas_task_psps_to_field(const firas_exec_task_t *msg,
                                        int num_joints, firas_psp_spec_t *out,
                                        char *why, size_t len);

/** How far from 1 the length of a unit vector of a task may be. */
#define FIRAS_TASK_UNIT_TOL 1e-6

/**
 * Judges the task header: task_id > 0; goal finite (m); kp (N/m), xi1,
 * xi2, goal_radius (m) finite >= 0; tolerance (m), rest_speed (m/s), stall_time_s (s)
 * finite > 0; attitude NONE, AXIS or FRAME, and with one: for AXIS
 * tool_axis and attitude_direction unit vectors (length within
 * FIRAS_TASK_UNIT_TOL of 1), for FRAME attitude_rpy finite, and
 * attitude_gain (N.m/rad) finite > 0, attitude_damping (N.m.s/rad) finite
 * >= 0 (without an attitude these fields are not read). Whether the arm
 * can hold the attitude is a question for the model at a configuration
 * (firas_attitude_check(), model.h); the posture needs the model's joints
 * (firas_task_check_posture()).
 * @param why  one line on error, e.g. "kp[1] = -1, expected finite >= 0";
 *             may be NULL (len 0)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL msg, task_id <= 0, a value
 *         out of range); FIRAS_ERR_NONFINITE (a non-finite goal or value).
 */
firas_status_t firas_task_check_header(const firas_exec_task_t *msg, char *why,
                                       size_t len);

/**
 * Judges the joint posture for a model of `num_joints` joints: num_posture
 * 0 (none: the arrays are not read) or num_joints, then posture_q and
 * posture_kq non-NULL, every posture_q finite (rad or m; inside the joint
 * limits is not required) and every posture_kq (N.m/rad or N/m) finite >=
 * 0. firas_task_to_field() calls it.
 * @param why  one line on error, e.g. "num_posture 3, expected 0 or 4 (the
 *             model's joints)"; may be NULL (len 0)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL msg, a wrong count, a
 *         missing array, a negative gain); FIRAS_ERR_NONFINITE (a
 *         non-finite value).
 */
firas_status_t firas_task_check_posture(const firas_exec_task_t *msg, int num_joints,
                                        char *why, size_t len);

#ifdef __cplusplus
}
#endif
#endif
