/*
 * What the strategic level knows of the scene's geometry, built once from
 * the scenario: each object built twice (with its voids, theta_p - sum
 * theta_v, and as the solid theta_p alone), its bounding box and ball, and
 * each void's opening; and the arm's capsules at a configuration. Internal
 * to strategic/ and its tests. Allocates only in strat_world_create.
 */
#ifndef FIRAS_STRATEGIC_GEOMETRY_H
#define FIRAS_STRATEGIC_GEOMETRY_H

#include "firas/model.h"
#include "firas/motion.h"
#include "firas/scenario.h"
#include "firas/status.h"
#include "firas/world.h"

typedef struct {
  int found;        /* the void's surface has points outside the material */
  double centre[3]; /* mean of those points, world, m */
  double normal[3]; /* unit, from the void's centre out through the opening */
  double depth;     /* |centre - void centre|, m */
} strat_opening_t;

typedef struct {
  int num_objects;
  firas_object_t with_voids[FIRAS_MAX_OBJECTS]; /* as the scenario gives them */
  firas_object_t solid[FIRAS_MAX_OBJECTS];      /* primitives only */
  double lo[FIRAS_MAX_OBJECTS][3], hi[FIRAS_MAX_OBJECTS][3]; /* world box of the true shapes */
  double centre[FIRAS_MAX_OBJECTS][3];  /* of that box */
  double radius[FIRAS_MAX_OBJECTS];     /* ball around that box, m */
  strat_opening_t opening[FIRAS_MAX_OBJECTS][FIRAS_MAX_OBJECT_PRIMS];
  /* The evolving world (strat_world_move): each object's displacement from
   * the scenario's geometry (everything above is at it), presence, and how
   * far it can travel before the next selection (speed x horizon), m. */
  double displacement[FIRAS_MAX_OBJECTS][3];
  int present[FIRAS_MAX_OBJECTS];
  double travel[FIRAS_MAX_OBJECTS];
} strat_world_t;

/* Builds `w` (caller's storage, ~1 MB: static or heap) from the scenario's
 * objects, each present as the scenario says for t = 0 (until a WORLD). Allocates only while meshing (freed before it returns).
 * FIRAS_OK; FIRAS_ERR_INVALID_ARG (an object the model refuses);
 * FIRAS_ERR_NOMEM. */
firas_status_t strat_world_build(const firas_scenario_t *sc, strat_world_t *w);

/* The world as WORLD says (poses of every scenario object: num_objects
 * must be w's, else nothing is done and 0 returned): each object, its
 * boxes, ball and openings translated rigidly to its displacement (no f0
 * recomputed), its presence, and travel = |velocity| horizon_s. Returns 1
 * when a presence changed, else 0. Allocation-free. */
int strat_world_move(strat_world_t *w, const firas_object_poses_t *poses,
                     double horizon_s);

/* Index of the void of object i whose primitive contains x (its true shape:
 * distance < 0), or -1. */
int strat_void_containing(const strat_world_t *w, int i, const double x[3]);

/* The arm's link capsules at the configuration of the last firas_fk. */
void strat_arm_capsules(const firas_model_t *m, const firas_data_t *d,
                        const firas_scenario_t *sc,
                        firas_capsule_t caps[FIRAS_MAX_JOINTS]);

/* Lower bound of a capsule's clearance from object i's bounding ball, m. */
double strat_capsule_ball_gap(const strat_world_t *w, int i,
                              const firas_capsule_t *cap);

/* Clearance of one capsule from one object, m (firas_capsules_clearance). */
double strat_capsule_clearance(const firas_capsule_t *cap,
                               const firas_object_t *obj);

/* Distance from point x to the segment a-b, m. */
double strat_point_segment(const double x[3], const double a[3],
                           const double b[3]);

#endif
