/**
 * @file planner.h
 * @brief The global planner: a collision-free joint-space path from a
 *        configuration to a tool goal (OMPL behind a C header).
 *
 * The decision level's answer to a lock the strategic level cannot
 * resolve (its plan goes down as via-points), and the randomized suites'
 * certificate that a scene has a solution at all (firas-certify). The
 * planning itself is OMPL's (ompl.kavrakilab.org), not ours:
 *
 *  - space: R^n, n the arm's joints, bounded by each joint's limits pulled
 *    in by `joint_margin` (a state is strictly inside the limits);
 *  - state validity: every link capsule (shape start to tip, its radius:
 *    model/'s firas_capsules_clearance) at least `margin_m` + `sweep_m`
 *    clear of every object's material, sweep_m = step/2 x the arm's lever
 *    bound (below): with motions checked every `step` (OMPL's discrete
 *    motion validator), no point of the arm moves more than sweep_m
 *    between a checked state and any state of the segment, so the whole
 *    continuous path keeps `margin_m`. The lever bound is
 *    sqrt(sum_j r_j^2), r_j the chain length beyond joint j (1 for a
 *    prismatic joint). Links are not checked against each other (nor is
 *    the plant's geometry: it has no self-collision either);
 *  - goal: the configurations whose tool point is within goal_tolerance_m
 *    of the goal: an OMPL GoalSampleableRegion whose samples come from a
 *    damped-least-squares IK (model/'s tool Jacobian) started at random
 *    configurations, kept only when valid;
 *  - planner: RRTConnect (bidirectional: it grows a tree from the start
 *    and one from the sampled goal configurations, the usual choice for
 *    one query in a high-dimensional configuration space with a sampled
 *    goal), then OMPL's PathSimplifier (simplifyMax: shortcutting,
 *    vertex reduction; bounded by iterations, not time, so deterministic).
 *
 * Determinism: the tree's samples and the goal's IK seeds come from
 * generators seeded per call from options.seed; OMPL's own generator
 * (the simplifier's) is seeded once per process, by the first call
 * (ompl::RNG::setSeed(seed)). The same calls in the same order in a
 * fresh process give the same paths, provided each finishes within its
 * time limit (a search cut by the clock depends on the machine's speed).
 *
 * Allocation: create allocates (model, data, OMPL's setup on each plan);
 * nothing here is meant for a control tick. A planner is for one thread.
 * OMPL's console messages are switched off (ompl::msg::LOG_NONE, a
 * process-wide setting) by firas_planner_create.
 */
#ifndef FIRAS_PLANNER_H
#define FIRAS_PLANNER_H

#include <stdint.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Waypoints a path can return (a simplified path has far fewer). */
#define FIRAS_PLANNER_MAX_WAYPOINTS 64

/** Planning options; start from firas_planner_options_default(). */
typedef struct {
  double time_limit_s;     /**< wall time for the search, s, > 0. Default 2
                                (unused when max_iterations > 0) */
  unsigned max_iterations; /**< > 0: the search ends after this many
                                RRTConnect iterations instead (OMPL's
                                IterationTerminationCondition), whatever
                                the wall time: its outcome is then a
                                function of the seed alone (lockstep,
                                docs/lockstep.md). 0: time_limit_s. Default 0 */
  double margin_m;         /**< clearance every link capsule keeps from
                                every object along the path, m, >= 0.
                                Default 0.01 */
  double joint_margin;     /**< distance kept from each joint limit, rad or m,
                                >= 0 and < half of every range. Default 0.01 */
  double goal_tolerance_m; /**< tool within this of the goal, m, > 0.
                                Default 0.002 */
  double step;             /**< motion checking resolution: largest joint-space
                                (Euclidean, rad or m) distance between two
                                checked states of a motion, > 0. Default 0.005 */
  double clearance_spacing_m; /**< firas_capsules_clearance's resolution, m,
                                > 0; half of it is added to the margin (its
                                result may be that much above the truth).
                                Default 0.004 */
  uint32_t seed;           /**< > 0. Default 1 */
} firas_planner_options_t;

/** Default options (values in firas_planner_options_t). */
firas_planner_options_t firas_planner_options_default(void);

/** How a plan ended. */
typedef enum {
  FIRAS_PLAN_FOUND = 0,     /**< a path; out->q[0] is q_start, the last its goal */
  FIRAS_PLAN_START_INVALID, /**< q_start is not valid (within margin_m +
                                 sweep_m of an object, or joint_margin of a
                                 limit) */
  FIRAS_PLAN_NO_GOAL,       /**< no valid goal configuration was found within
                                 the time limit (goal out of reach, or walled in) */
  FIRAS_PLAN_NO_PATH        /**< valid goal configurations, no path to any of
                                 them within the time limit */
} firas_plan_outcome_t;

/** "found", "start_invalid", "no_goal", "no_path" ("unknown" otherwise). */
const char *firas_plan_outcome_name(firas_plan_outcome_t outcome);

/** A plan's result. Plain data (~9 kB). */
typedef struct {
  firas_plan_outcome_t outcome;
  int num_joints;
  int num_waypoints;  /**< FOUND: >= 2, else 0 */
  double q[FIRAS_PLANNER_MAX_WAYPOINTS][FIRAS_MAX_JOINTS]; /**< waypoints, rad or m;
                           straight segments between them in joint space */
  double q_goal[FIRAS_MAX_JOINTS]; /**< FOUND: the last waypoint */
  double length;      /**< joint-space length of the path (sum of the
                           segments' Euclidean lengths), rad or m */
  double planning_time_s; /**< wall time of the call, s (search + simplify) */
  double sweep_m;     /**< added to margin_m at checked states (see the file) */
  int goal_samples;   /**< valid goal configurations the IK produced */
  uint32_t seed;      /**< the seed this call used (options.seed) */
} firas_plan_result_t;

typedef struct firas_planner firas_planner_t;

/**
 * Builds a planner for sc's arm and objects (all of them; inside a void
 * counts as free). sc is read only during the call.
 * @param out  receives the handle (owned by the caller:
 *             firas_planner_destroy), NULL on error
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, an object
 *         firas_object_init refuses); FIRAS_ERR_SIZE (joint or object count
 *         out of range); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_planner_create(const firas_scenario_t *sc,
                                    firas_planner_t **out);

/** Frees a planner (NULL is a no-op). */
void firas_planner_destroy(firas_planner_t *planner);

/**
 * Replaces the planner's objects (e.g. the decision level's world as
 * observed): copies and builds them (firas_object_init: eta and influence
 * must be > 0). On error the planner keeps its previous objects.
 * @param objects  num_objects specs (may be NULL when num_objects is 0)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL planner or objects, an
 *         object firas_object_init refuses); FIRAS_ERR_SIZE (num_objects
 *         outside 0..FIRAS_MAX_OBJECTS).
 */
firas_status_t firas_planner_set_objects(firas_planner_t *planner,
                                         const firas_object_spec_t *objects,
                                         int num_objects);

/**
 * Plans a path from q_start to a configuration that puts the tool point
 * within opt->goal_tolerance_m of goal, within opt->time_limit_s (or
 * opt->max_iterations).
 * Not finding one is not an error: out->outcome says why.
 * @param q_start  n values, rad or m
 * @param goal     tool goal, world frame, m
 * @param opt      NULL for firas_planner_options_default()
 * @param out      the result (zeroed first, then filled)
 * @return FIRAS_OK (see out->outcome); FIRAS_ERR_INVALID_ARG (NULL planner,
 *         q_start, goal or out; an option out of its range);
 *         FIRAS_ERR_NONFINITE (q_start or goal not finite);
 *         FIRAS_ERR_SIZE (the simplified path has more than
 *         FIRAS_PLANNER_MAX_WAYPOINTS waypoints; outcome FOUND, the first
 *         ones kept); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_planner_plan(firas_planner_t *planner,
                                  const double *q_start, const double goal[3],
                                  const firas_planner_options_t *opt,
                                  firas_plan_result_t *out);

/**
 * Whether configuration q is valid for the planner with options opt (NULL:
 * defaults): inside the limits by joint_margin, every capsule at least
 * margin_m clear of every object (without the sweep: the test of one
 * state). *clearance_m (may be NULL) receives the smallest capsule-object
 * clearance (INFINITY without objects).
 * @return FIRAS_OK (*valid 0 or 1); FIRAS_ERR_INVALID_ARG (NULL planner, q
 *         or valid; an option out of range); FIRAS_ERR_NONFINITE (q).
 */
firas_status_t firas_planner_state_valid(firas_planner_t *planner,
                                         const double *q,
                                         const firas_planner_options_t *opt,
                                         int *valid, double *clearance_m);

/**
 * The planner's lever bound (see the file comment), m per rad: no point of
 * the arm moves farther than lever x the joint-space distance; a motion
 * checked every `step` sweeps 0.5 x step x lever between checked states
 * (a caller choosing step for a wanted sweep needs it). 0 for NULL.
 */
double firas_planner_lever(const firas_planner_t *planner);

#ifdef __cplusplus
}
#endif
#endif
