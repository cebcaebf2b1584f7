/**
 * @file stall.h
 * @brief Why the arm stalled, in words, from what a run logged.
 *
 * The cause of a stall as the paper names them: an object's repulsion (a
 * PSP inside its influence pushes back), a joint-limit barrier, the
 * torques at their effort limits. Judged at the last EXEC_STATUS saying
 * STALLED (its per-object clearance and closest PSP, against the task's
 * objects, PSPs and barrier reaches) and the ARM_STATE of the same tick
 * (its q against the limits, its applied tau against the efforts).
 */
#ifndef FIRAS_STALL_H
#define FIRAS_STALL_H

#include <stddef.h>
#include <stdint.h>

#include "firas/log.h"
#include "firas/scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * What holds the arm at the last stall of tasks first_task_id..last_task_id
 * (the task ids of an op's segment; 0, 0: any task) up to until_utime (us;
 * INT64_MAX: the log's end): the last EXEC_STATUS saying STALLED, else (the
 * strategic level judged the lock on its own) the last status of those
 * tasks up to until_utime. One line into out, e.g.
 *   object "wall" pushes back on PSP 12 (link "l3"), clearance 8.2 mm;
 *   joint "j2" in its upper limit barrier (0.0031 rad from the limit)
 *   torque at its effort limit on joint "j1", joint "j3"
 * causes joined by "; ", or "nothing pushes back (...)" when none acts.
 * *stalled: 1 from a STALLED status, 2 from the last status, 0 if the
 * tasks have no status (out empty). Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL pointer, out_len 0).
 */
firas_status_t firas_stall_cause(const firas_scenario_t *sc, const firas_log_t *log,
                                 int64_t first_task_id, int64_t last_task_id,
                                 int64_t until_utime, int *stalled, char *out,
                                 size_t out_len);

#ifdef __cplusplus
}
#endif
#endif
