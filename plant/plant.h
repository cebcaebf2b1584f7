/**
 * @file plant.h
 * @brief The arm as an ODE rigid-body system (private to plant/ and its tests).
 *
 * One ODE body per link, placed at the link's centre of mass with the link's
 * axes; one hinge (revolute) or slider (prismatic) per joint, with end stops
 * at the position limits. Joint coordinates read back from ODE equal the
 * model's q (same zero, same sign: see firas_plant_create).
 *
 * Collision: every object of the scenario is real ODE geometry (box,
 * cylinder and sphere natively; cone, ellipsoid, superquadric as a triangle
 * mesh of the true surface; an object with voids as one mesh of its
 * material surface, voids as cavities), every link a capsule from its
 * shape.start (default: the frame origin) to shape.tip (a sphere when they
 * meet) on its body.
 * Links collide with objects only. Contacts are ODE contact joints (the arm
 * bumps) unless the object's contact mode is FIRAS_CONTACT_SENSED; either
 * way they are counted (firas_plant_ground_truth).
 *
 * Nothing here allocates after firas_plant_create().
 */
#ifndef FIRAS_PLANT_H
#define FIRAS_PLANT_H

#include <stddef.h>
#include <stdint.h>

#include "firas/motion.h"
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

/** Resolution (m) along a link's axis of min_distance: the spacing given to
 *  firas_capsules_clearance (world.h), which finds the minimum to within
 *  half of it. */
#define FIRAS_PLANT_DISTANCE_SPACING 0.005
/** min_distance when the scenario has no objects, m. */
#define FIRAS_PLANT_NO_DISTANCE 1e9

/** Ground truth of the current state (the one firas_plant_state returns). */
typedef struct {
  int num_contacts;       /**< link-object contact points ODE found */
  double max_penetration; /**< deepest of them, m (0: none) */
  double min_distance;    /**< smallest distance between a link surface and
                               an object, m (< 0: penetrating), by
                               firas_capsules_clearance over every link
                               capsule and object;
                               FIRAS_PLANT_NO_DISTANCE without objects */
  int closest_link;       /**< link of min_distance, -1 without objects */
  int closest_object;     /**< object of min_distance, -1 without objects */
} firas_plant_truth_t;

/** What the ground truth costs, summed over the steps since creation (the
 *  update at creation is not counted). */
typedef struct {
  int64_t measures;          /**< ground-truth updates (one per step) */
  double collide_s;          /**< total wall time in collision detection, s */
  double distance_s;         /**< total wall time in min_distance, s */
  double distance_max_s;     /**< worst single min_distance, s (wall time:
                                  includes any preemption) */
  int64_t distance_evals;    /**< firas_object_distance calls in all */
  int64_t distance_evals_max;/**< most calls in one update */
} firas_plant_costs_t;

/**
 * Builds the ODE world for sc's arm at sc->q0, at rest, brakes off, and
 * sc's objects as collision geometry.
 * Allocates everything the plant needs (ODE world, geometry, meshes, step
 * memory); *out is owned by the caller (firas_plant_destroy).
 * @param err receives one line on failure (may be NULL)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (bad scenario: joint count, dt,
 *         inertia ODE refuses, an object the world model refuses);
 *         FIRAS_ERR_NOMEM; or the status of the model's create
 */
firas_status_t firas_plant_create(const firas_scenario_t *sc,
                                  firas_plant_t **out, char *err,
                                  size_t err_len);
void firas_plant_destroy(firas_plant_t *plant); /**< NULL is a no-op */

/**
 * Copies the scenario objects' true poses of the current state into *out (zeros for a
 * NULL plant). An object with a motion or presence events is an ODE
 * kinematic body moved to firas_object_motion_at(tick * dt) after every
 * step (its velocity given to ODE during the step, so contacts see a
 * moving surface); an absent object's geoms are disabled and it counts in
 * neither contacts nor min_distance. Allocation-free.
 * @return 1 when an object moved, appeared or disappeared in the last step,
 *         else 0.
 */
int firas_plant_objects(const firas_plant_t *plant, firas_object_poses_t *out);

/** Number of joints (0 for NULL). */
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

/** Contacts and distances at the current state (computed after every step
 *  and at creation; the physical contacts found act during the next step). */
void firas_plant_ground_truth(const firas_plant_t *plant,
                              firas_plant_truth_t *out);

/** Cost figures of the ground truth; out receives zeros for NULL plant. */
void firas_plant_costs(const firas_plant_t *plant, firas_plant_costs_t *out);

/** Steps taken since creation (0 for NULL). */
int64_t firas_plant_tick(const firas_plant_t *plant);

/** Current joint positions, velocities, and the torques applied during the
 *  last step (zeros before the first). Any pointer may be NULL. */
void firas_plant_state(const firas_plant_t *plant, double *q, double *qd,
                       double *tau);

/** World pose of link `link`'s ODE body: R (3x3 row-major), centre of mass
 *  position p (m). For tests and, later, rendering.
 *  @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, link out of range). */
firas_status_t firas_plant_body_pose(const firas_plant_t *plant, int link,
                                     double R[9], double p[3]);

/** For tests only: moves link `link`'s body by (dx, dy, dz) m in the world,
 *  tearing its joints, so the constraint check can be exercised. The
 *  ground truth is recomputed for the displaced body.
 *  @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL plant, link out of range). */
firas_status_t firas_plant_debug_displace(firas_plant_t *plant, int link,
                                          double dx, double dy, double dz);

/**
 * Health check of a state: non-finite q/qd, |qd_i| > FIRAS_PLANT_VEL_FACTOR *
 * velocity_i, or a joint whose anchors or axes have separated. Called by
 * firas_plant_step after every step; public so tests can probe it.
 * @return FIRAS_OK; FIRAS_ERR_UNSTABLE with one line in err;
 *         FIRAS_ERR_INVALID_ARG (NULL plant).
 */
firas_status_t firas_plant_check(const firas_plant_t *plant, char *err,
                                 size_t err_len);

#ifdef __cplusplus
}
#endif
#endif
