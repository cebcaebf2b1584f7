/**
 * @file motion.h
 * @brief The evolving world: where a scenario object is at sim time t.
 *
 * A motion (firas_motion_spec_t, scenario.h) is a rigid translation of the
 * object's scenario geometry by a displacement d(t); presence is the
 * interval [appears_at, disappears_at). The plant moves its true geometry
 * by it, decision's tests and the renderer read it, execution moves the
 * objects of its field by what WORLD says of it: one definition here.
 *
 * Everything here is pure, allocation-free and thread-safe.
 */
#ifndef FIRAS_MOTION_H
#define FIRAS_MOTION_H

#include "firas/scenario.h"
#include "firas/status.h"
#include "firas/world.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Every scenario object's presence and pose (index i: the scenario's
 *  objects[i]), as the plant knows them (OBJECTS) and decision keeps them
 *  (WORLD). A pose is a rigid displacement of the scenario geometry; the
 *  motions here translate, so the quaternion is 1 0 0 0 and the angular
 *  velocity 0, but the fields say what a receiver must apply. */
typedef struct {
  int num_objects;                               /**< 0..FIRAS_MAX_OBJECTS */
  int present[FIRAS_MAX_OBJECTS];                /**< 1: in the world */
  double displacement[FIRAS_MAX_OBJECTS][3];     /**< from the scenario pose, m */
  double quaternion[FIRAS_MAX_OBJECTS][4];       /**< rotation from it, w x y z */
  double velocity[FIRAS_MAX_OBJECTS][3];         /**< m/s */
  double angular_velocity[FIRAS_MAX_OBJECTS][3]; /**< rad/s */
} firas_object_poses_t;

/**
 * An object's displacement d (m, world frame, from its scenario geometry),
 * velocity v = dd/dt (m/s) and presence at sim time t_s (s):
 *  - LINEAR: d = velocity * clamp(t - start_s, 0, duration_s); v = velocity
 *    while start_s <= t < start_s + duration_s, else 0.
 *  - PERIODIC: d = amplitude sin(2 pi t / period_s + phase) axis, v its
 *    derivative.
 *  - WAYPOINTS: d interpolated linearly between (waypoint_t[k],
 *    waypoint_d[k]), v the segment's slope; the first displacement before
 *    waypoint_t[0] and the last after the last time, v = 0 there.
 *  - NONE: d = v = 0.
 * *present = appears_at <= t_s < disappears_at (disappears_at 0: never).
 * Any of d, v, present may be
 * NULL.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL ob, unknown kind, a
 *         waypoint count out of range; outputs zeroed, present 0);
 *         FIRAS_ERR_NONFINITE (t_s not finite; outputs zeroed).
 */
firas_status_t firas_object_motion_at(const firas_object_spec_t *ob, double t_s,
                                      double d[3], double v[3], int *present);

/** 1 if the object ever moves, appears or disappears (a kind other than
 *  NONE, appears_at > 0 or disappears_at > 0), else 0 (also NULL): a
 *  zeroed spec is static. */
int firas_object_evolves(const firas_object_spec_t *ob);
/* 1 if any object of the scenario evolves (firas_object_evolves), else 0
 * (sc NULL: 0). In lockstep such a world is observed every tick
 * (docs/lockstep.md). */
int firas_scenario_evolves(const firas_scenario_t *sc);

/**
 * Translates a built object rigidly by delta (m, world frame): every
 * primitive's and void's frame origin moves by delta; the envelopes, f0
 * (pose-invariant: a level of the envelope in the primitive's own frame),
 * eta and influence are kept, so nothing is recomputed. O(primitives),
 * allocation-free: fit for a control tick.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer);
 *         FIRAS_ERR_NONFINITE (delta not finite: obj untouched).
 */
firas_status_t firas_object_translate(firas_object_t *obj, const double delta[3]);

/** The same on a spec (every primitive's and void's pose.xyz moves by
 *  delta): the scenario geometry displaced, for a field or a check.
 *  Return codes as firas_object_translate. */
firas_status_t firas_object_spec_translate(firas_object_spec_t *spec,
                                           const double delta[3]);

#ifdef __cplusplus
}
#endif
#endif
