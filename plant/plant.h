/**
 * @file plant.h
 * @brief The arm as an ODE rigid-body system (private to plant/ and its tests).
 *
 * One ODE body per link, placed at the link's centre of mass with the link's
 * axes; one hinge (revolute) or slider (prismatic) per joint, with end stops
 * at the position limits. Joint coordinates read back from ODE equal the
 * model's q (same zero, same sign: see firas_plant_create).
 *
 * Nothing here allocates after firas_plant_create().
 */
#ifndef FIRAS_PLANT_H
#define FIRAS_PLANT_H

#include <stddef.h>
#include <stdint.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct firas_plant firas_plant_t;

/** |qd| above this many times a joint's velocity limit counts as exploding. */
#define FIRAS_PLANT_VEL_FACTOR 50.0
/** Joint anchor separation (m) above which the constraints have failed. */
#define FIRAS_PLANT_MAX_ANCHOR_ERR 0.005
/** Joint axis misalignment (rad) above which the constraints have failed. */
#define FIRAS_PLANT_MAX_AXIS_ERR 0.05

/**
 * Builds the ODE world for sc's arm at sc->q0, at rest, brakes off.
 * @param err receives one line on failure (may be NULL)
 * @return FIRAS_OK, FIRAS_ERR_INVALID_ARG, FIRAS_ERR_NOMEM
 */
firas_status_t firas_plant_create(const firas_scenario_t *sc,
                                  firas_plant_t **out, char *err,
                                  size_t err_len);
void firas_plant_destroy(firas_plant_t *plant); /**< NULL is a no-op */

int firas_plant_num_joints(const firas_plant_t *plant);

/**
 * Advances one dt.
 * @param tau_cmd  n joint torques/forces (N.m or N); clamped to each joint's
 *                 effort. Ignored (may be NULL) when brake is set.
 * @param brake    0: apply tau_cmd. 1: hold the arm: ODE joint motors at
 *                 zero velocity with force limit = effort (implicit damping,
 *                 stable for any dt) plus the model's gravity torque, clamped.
 * @param err      on FIRAS_ERR_UNSTABLE, one line naming the joint, the value
 *                 and the tick (may be NULL)
 * @return FIRAS_OK; FIRAS_ERR_NONFINITE (tau_cmd not finite, nothing done);
 *         FIRAS_ERR_UNSTABLE (state non-finite or exploding after the step:
 *         the plant must not be stepped or published again).
 */
firas_status_t firas_plant_step(firas_plant_t *plant, const double *tau_cmd,
                                int brake, char *err, size_t err_len);

/** Steps taken since creation. */
int64_t firas_plant_tick(const firas_plant_t *plant);

/** Current joint positions, velocities, and the torques applied during the
 *  last step (zeros before the first). Any pointer may be NULL. */
void firas_plant_state(const firas_plant_t *plant, double *q, double *qd,
                       double *tau);

/** World pose of link `link`'s ODE body: R (3x3 row-major), centre of mass
 *  position p (m). For tests and, later, rendering. */
firas_status_t firas_plant_body_pose(const firas_plant_t *plant, int link,
                                     double R[9], double p[3]);

/** For tests only: moves link `link`'s body by (dx, dy, dz) m in the world,
 *  tearing its joints, so the constraint check can be exercised. */
firas_status_t firas_plant_debug_displace(firas_plant_t *plant, int link,
                                          double dx, double dy, double dz);

/**
 * Health check of a state: non-finite q/qd, |qd_i| > FIRAS_PLANT_VEL_FACTOR *
 * velocity_i, or a joint whose anchors or axes have separated. Called by
 * firas_plant_step after every step; public so tests can probe it.
 * @return FIRAS_OK or FIRAS_ERR_UNSTABLE with one line in err.
 */
firas_status_t firas_plant_check(const firas_plant_t *plant, char *err,
                                 size_t err_len);

#ifdef __cplusplus
}
#endif
#endif
