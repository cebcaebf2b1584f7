/*
 * The evolutive procedure (paper II.3: "fixing, for a given operation, the
 * objects that may collide with the manipulator, and defining the number
 * and location of the corresponding PSPs"): which objects and which links'
 * PSPs the execution level gets now. Internal to strategic/.
 *
 * An object enters when some link capsule comes within its influence +
 * margin, or when the tool's route (from the tool through the remaining
 * targets) passes within influence + margin of its bounding ball; it
 * leaves only beyond influence + 1.5 margin of every link and of the route
 * (hysteresis: the task does not flap). A link's PSPs are in when an
 * active object is within influence + margin of its capsule (1.5 margin to
 * stay); the tool's link always is when an object is active by the route.
 * Re-selected often (strategic_options_t.reselect_s of sim time), the
 * margin covers how far a link can travel between two selections and the
 * task's set-up: an object enters the set while still outside its
 * influence, where its force is zero, so the change never makes the
 * torques jump. In an evolving world (WORLD, strat_world_move) an absent
 * object is never active, and a moving one's influence counts what it can
 * travel before the next selection (strat_world_t.travel).
 */
#ifndef FIRAS_STRATEGIC_ACTIVE_SET_H
#define FIRAS_STRATEGIC_ACTIVE_SET_H

#include "geometry.h"

typedef struct {
  int object[FIRAS_MAX_OBJECTS]; /* 1: in the task */
  int link[FIRAS_MAX_JOINTS];    /* 1: its PSPs are in the task */
  int num_objects, num_links;
} strat_active_t;

/* The route the tool is to follow from its position: up to this many points. */
#define STRAT_MAX_ROUTE (FIRAS_MAX_PATH + FIRAS_MAX_VIA + 4)

/*
 * Updates `a` for the arm's capsules `caps` (sc->num_joints of them), the
 * tool at `tool` and its route (num_route points, may be 0). use_voids[i]
 * says which form of object i the task carries (with its voids or solid).
 * full: every object and every link (no selection). Returns 1 when the
 * selection changed.
 */
int strat_active_update(const strat_world_t *w, const firas_scenario_t *sc,
                        const firas_capsule_t *caps, const double tool[3],
                        const double (*route)[3], int num_route,
                        const int *use_voids, double margin, int full,
                        strat_active_t *a);

#endif
