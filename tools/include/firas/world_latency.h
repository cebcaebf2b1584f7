/**
 * @file world_latency.h
 * @brief How far behind the world execution's field of forces is, from a
 *        run's log (issue 9: the latency from an object's move in the
 *        plant to the field execution uses).
 *
 * For every EXEC_STATUS (tick k) whose field followed a WORLD (its
 * world_version and world_tick set) while some object moves (the plant's
 * OBJECTS at k, or the last before it, has a velocity or changed presence):
 *  - the age, k - world_tick, in ticks: how old the observation was that
 *    the field of tick k used (OBJECTS of tick w -> decision's WORLD ->
 *    execution);
 *  - the field's pose error: for each present object, |the displacement
 *    execution applied - the true one at k| (m), the applied one rebuilt
 *    from that WORLD as execution does: its displacement + velocity x
 *    min((k - w) dt, ahead_max_s).
 * Reads the log (firas/log.h); allocates its work arrays only.
 */
#ifndef FIRAS_WORLD_LATENCY_H
#define FIRAS_WORLD_LATENCY_H

#include "firas/log.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int samples;           /**< EXEC_STATUS counted (while something moves) */
  int unmatched;         /**< of them, whose WORLD version is not in the log */
  double age_median, age_p95, age_max; /**< ticks */
  double error_median_m, error_max_m; /**< the field's pose error, m */
  int moving_statuses_without_world;  /**< EXEC_STATUS while moving, no WORLD used */
} firas_world_latency_t;

/**
 * The figures above from `log` (dt_s: the plant's step, s; ahead_max_s:
 * execution's extrapolation bound, s, 0 for none).
 * @return FIRAS_OK (samples 0 when nothing moved or no field followed a
 *         WORLD); FIRAS_ERR_INVALID_ARG (NULL, dt_s not > 0);
 *         FIRAS_ERR_NOMEM.
 */
firas_status_t firas_world_latency(const firas_log_t *log, double dt_s, double ahead_max_s,
                                   firas_world_latency_t *out);

#ifdef __cplusplus
}
#endif
#endif
