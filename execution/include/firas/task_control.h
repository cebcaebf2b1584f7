/**
 * @file task_control.h
 * @brief An EXEC_TASK's header as the control law's task: the one
 *        conversion, for the execution level and for whoever replays a
 *        logged task through the law (firas-bench).
 */
#ifndef FIRAS_TASK_CONTROL_H
#define FIRAS_TASK_CONTROL_H

#include "firas/control.h"
#include "firas_exec_task_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Fills `out` (zeroed first) from `msg`: goal, gains, damping, the
 * attitude (its fields only when one is set) and the joint posture.
 * Converts, does not judge: `msg` must have passed
 * firas_task_check_header() and firas_task_to_field() (lcmtypes/
 * include/firas/task.h), which judge the values and the posture's length.
 * Pure, no allocation.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL msg or out, num_posture
 *         outside 0..FIRAS_MAX_JOINTS or its arrays NULL).
 */
firas_status_t firas_control_task_from_msg(const firas_exec_task_t *msg,
                                           firas_control_task_t *out);

#ifdef __cplusplus
}
#endif
#endif
