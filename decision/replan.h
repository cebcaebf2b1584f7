/*
 * The decision level's global replanning (docs/decision.md): a lock the
 * strategic level could not resolve, planned around with firas_planner
 * (OMPL RRTConnect, firas/planner.h) from where the arm is held to the
 * op's goal, and the plan turned into ACTION via-points: for each
 * waypoint the tool point (forward kinematics) and the joint posture, so
 * the field of forces still drives the arm between them.
 *
 * The objects are an argument of every call (today the scenario's; the
 * world as observed once decision keeps one). Internal to decision/ and
 * its tests. Allocates in replan_create and in each replan_plan (OMPL).
 */
#ifndef FIRAS_DECISION_REPLAN_H
#define FIRAS_DECISION_REPLAN_H

#include <stdint.h>

#include "firas/scenario.h"
#include "firas/status.h"

/* How a replan ended. */
typedef enum {
  REPLAN_FOUND = 0,     /* via-points below */
  REPLAN_NO_PATH,       /* no path (or no goal configuration) in the budget */
  REPLAN_START_INVALID  /* the start touches an object (clearance <= 0) or
                           lies outside the joint limits */
} replan_outcome_t;

/* A replan's result: plain data. */
typedef struct {
  replan_outcome_t outcome;
  int num_via;                                   /* 0..FIRAS_MAX_VIA */
  double via[FIRAS_MAX_VIA][3];                  /* tool points, world, m */
  double posture[FIRAS_MAX_VIA][FIRAS_MAX_JOINTS]; /* q at each, rad or m */
  int num_waypoints;      /* the simplified plan's waypoints (start and goal included) */
  double planning_time_s; /* wall time of the search, s */
  double margin_m;        /* the clearance the plan kept, m (may be less than
                             asked: see replan_plan) */
  double start_clearance_m; /* the start's capsule-object clearance, m */
  char detail[200];       /* one line: what was planned, or why not */
} replan_result_t;

/* Replanning options; start from replan_options_default(). */
typedef struct {
  double time_limit_s;   /* planner budget per search, s of wall time, > 0
                            (default 2; at most two searches, below) */
  unsigned max_iterations; /* > 0: the budget in RRTConnect iterations
                            instead of time (lockstep; default 0) */
  double margin_m;       /* clearance kept from every object, m (default
                            0.05: the field's repulsion lets the arm follow
                            a plan that keeps clear of its strongest part) */
  double min_margin_m;   /* no path at margin_m: a second search at this
                            one, m (default 0.01: a goal or passage closer
                            to objects) */
  double via_spacing_m;  /* densify: consecutive via tool points at most
                            this far apart, m, > 0 (default 0.08) */
  uint32_t seed;         /* > 0 (default 1); each call uses seed + call count */
} replan_options_t;

replan_options_t replan_options_default(void);

typedef struct replan replan_t;

/* For sc's arm (sc read only during the call). Returns FIRAS_OK,
 * FIRAS_ERR_INVALID_ARG, FIRAS_ERR_SIZE or FIRAS_ERR_NOMEM (planner.h's
 * firas_planner_create). *out: replan_destroy frees. */
firas_status_t replan_create(const firas_scenario_t *sc, replan_t **out);
void replan_destroy(replan_t *r); /* NULL is a no-op */

/*
 * A plan from q_start to a configuration with the tool within 2 mm of
 * goal, among `objects` (num_objects; the current world), with opt (NULL:
 * defaults). A start within the margin of an object (a locked arm sits
 * where the field balances the attraction, often closer than the margin
 * + the planner's sweep) is not refused: first an escape, a configuration
 * near it (random samples within 0.05, 0.1, 0.2 then 0.4 rad of it in
 * every joint) valid with the whole margin, reached by a straight segment
 * that keeps half the start's clearance, becomes the plan's start (and
 * the first via-point); if there is none, the margin is loosened to half
 * the start's clearance and the motion check made finer so that its sweep
 * stays under a quarter of it (out->margin_m says what was kept). Only a
 * start touching an object, or outside the joint limits, is
 * REPLAN_START_INVALID. No path at margin_m: a second search at
 * min_margin_m (planning_time_s counts both). The via-points are the plan's waypoints after the
 * start, the goal configuration last, each segment cut so that the tool
 * points lie at most via_spacing_m apart; beyond FIRAS_MAX_VIA the spacing
 * grows.
 * Returns FIRAS_OK (out->outcome says how it ended), FIRAS_ERR_INVALID_ARG
 * (NULL, a bad option or object), FIRAS_ERR_NONFINITE, FIRAS_ERR_NOMEM.
 */
firas_status_t replan_plan(replan_t *r, const firas_object_spec_t *objects,
                           int num_objects, const double *q_start,
                           const double goal[3], const replan_options_t *opt,
                           replan_result_t *out);

const char *replan_outcome_name(replan_outcome_t outcome); /* "found", ... */

#endif
