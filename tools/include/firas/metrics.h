/**
 * @file metrics.h
 * @brief Figures of a run computed from its log with the model alone: the
 *        one implementation behind firas-summary, its --series file (which
 *        the plots draw) and the tests that judge a run.
 *
 * Everything here is derived from what crossed the bus (ARM_STATE,
 * ARM_COMMAND, EXEC_TASK, EXEC_STATUS, ACTION, ACTION_STATUS), never from
 * what a process says about itself, except where a field says it reads
 * EXEC_STATUS or ACTION_STATUS.
 *
 * Two cuts of one run: per task (the states whose command carried one
 * EXEC_TASK) and, when strategic ran (the log has ACTION_STATUS), per
 * operation of the plan (firas_op_metrics_t: the states from the first
 * ACTION_STATUS of an action to the first of the next, over however many
 * tasks strategic sent for it).
 *
 * States: a log's ARM_STATE messages in order, the repeats of one tick
 * (the waiting state 0, republished until control starts) counted once
 * (firas_log_state_repeats()). Times are sim time, s.
 *
 * Model/data: `model` is built from `sc` (firas_model_create), `data` is a
 * workspace of it (firas_data_create) that these functions overwrite.
 * Nothing here allocates.
 */
#ifndef FIRAS_METRICS_H
#define FIRAS_METRICS_H

#include "firas/log.h"
#include "firas/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Task segments of one run (strategic sends a task every 2 cm of a path,
 *  on every change of the active set and per unlocking attempt). More is
 *  an error (FIRAS_ERR_SIZE, firas_run_metrics_t.error names it), never a
 *  silent truncation. */
#define FIRAS_METRICS_MAX_TASKS 8192
/** Action segments of one run (the plan has at most FIRAS_MAX_PLAN ops;
 *  the rest is room for retries). More is an error, as above. */
#define FIRAS_METRICS_MAX_OPS 256

/** One task's segment of the run: the states whose command carried it. */
typedef struct {
  int64_t task_id;
  int64_t first_tick, last_tick; /**< states of the segment, inclusive */
  double goal[3];                /**< m */
  double start[3], end[3];       /**< tool at first and last state, m */
  double straight;               /**< |goal - start|, m */
  double path_length;            /**< tool path over the segment, m */
  double final_distance;         /**< |end - goal|, m */
  double final_speed;            /**< tool speed at the last state, m/s */
  double final_joint_speed;      /**< max |qd_i| at the last state */
  double time_to_tolerance_s;    /**< first time within tolerance (-1: never) */
  double settling_time_s;        /**< from then on within tolerance (-1: not settled) */
  double overshoot;              /**< furthest travel past the goal along start->goal, m */
  double max_deviation;          /**< furthest distance from the straight line, m */
  double max_energy_rise;        /**< max over ticks of H(k+1)-H(k), H = T + V_a,
                                      on ticks without saturation, J */
  double energy_start;           /**< H at the first state, J */
  int saturated_ticks;           /**< commands with some |tau_i| at effort */
} firas_task_metrics_t;

/**
 * One operation of the plan as it ran: an action (ACTION, sent by
 * decision) and its segment of the run, from the sim time (utime) of the
 * first ACTION_STATUS carrying its action_id to the state before the first
 * ACTION_STATUS of the next action_id (or the log's end), every state
 * counted, with or without a command.
 */
typedef struct {
  int64_t action_id;
  int plan_op;            /**< the scenario's plan op the action carries (same op
                               kind, goal and tolerance): the first such op after
                               the previous action's, else that one again (a
                               retry); -1: none of the plan's */
  const firas_action_t *action;             /**< its ACTION (the last logged);
                                                 NULL: none in the log */
  const firas_action_status_t *last_status; /**< its last ACTION_STATUS in the
                                                 log, what strategic said at the
                                                 end (never NULL) */
  int64_t start_utime;    /**< utime of its first ACTION_STATUS, us */
  double tolerance;       /**< the action's, m (NAN: no ACTION) */
  int num_states;         /**< states of the segment (0: none; fig is then unset) */
  /** The segment's figures, as a task's (above) but against the action's
   *  goal and tolerance, the tool from ARM_STATE with the model (ground
   *  truth): start, end, straight, path_length (every step of the segment,
   *  across task changes), final_distance, time to tolerance, settling,
   *  overshoot and deviation (against the straight start-goal line, also
   *  for a PATH or via-points), saturated_ticks. max_energy_rise: H = T +
   *  V_a with the CURRENT task's gains and attractive point, over pairs of
   *  consecutive unsaturated states driven by one task (a new task moves
   *  the attractive point: H jumps, and that step is not counted); -INFINITY
   *  if no pair. energy_start: H at the first state (NAN: no task then).
   *  fig.task_id is 0 (see first_task_id). */
  firas_task_metrics_t fig;
  int num_tasks;          /**< EXEC_TASKs that drove the arm in the segment
                               (changes of the commands' task_id, + 1) */
  int64_t first_task_id, last_task_id; /**< of those (0: none) */
  int reached;            /**< ground truth: fig.final_distance <= tolerance at
                               the segment's last state */
} firas_op_metrics_t;

typedef struct {
  int num_states;
  int64_t first_tick, last_tick;
  int tick_gaps;          /**< missing ticks between consecutive states */
  int states_again;       /**< states logged again (same tick as the one
                               before: the lockstep plant re-sends the state
                               whose command is late or lost) */
  int watchdog_ticks;     /**< states braked by the watchdog after control started */
  int64_t commands_dropped; /**< plant's count at the last state */
  int64_t deadline_misses;  /**< plant's count at the last state */
  int64_t foreign_commands; /**< plant's count at the last state: commands of
                                 another controller or run, dropped */
  double sim_time_s;        /**< (last_tick - first_tick) dt, s */
  double last_state_time_s; /**< utime of the last state, s */
  double min_limit_margin;  /**< min over states and joints of the distance to a
                                 limit, rad or m (INFINITY: no state) */
  int min_limit_joint;      /**< where (-1: no state) */
  double joint_min_margin[FIRAS_MAX_JOINTS]; /**< the same per joint, rad or m */
  double max_effort_ratio;  /**< max |tau_i| / effort_i in ARM_STATE */
  /* Ground truth from the plant's collision detection (ARM_STATE). */
  int contact_ticks;        /**< states with at least one link-object contact */
  int max_contacts;         /**< most contact points in one state */
  double max_penetration;   /**< deepest penetration, m */
  double min_distance;      /**< smallest true link-object distance, m (1e9: no object) */
  int min_distance_link, min_distance_object; /**< where (-1: no object) */
  double min_distance_time_s; /**< when */
  /* What the execution level reported (EXEC_STATUS). */
  double min_psp_clearance; /**< smallest PSP-object clearance of any status, m
                                 (INFINITY: no status with an object) */
  int final_state;          /**< state of the last status (-1: no status) */
  double final_distance;    /**< its distance to the goal, m (NAN: no status) */
  int num_tasks;
  firas_task_metrics_t tasks[FIRAS_METRICS_MAX_TASKS];
  /* Per operation (ACTION_STATUS, strategic): empty when the log has none. */
  int num_ops;            /**< actions seen in ACTION_STATUS (action_id > 0),
                               in order of their first status */
  firas_op_metrics_t ops[FIRAS_METRICS_MAX_OPS];
  const char *error;      /**< on an error, what it was (a static string naming
                               the cap or the field), else NULL */
} firas_run_metrics_t;

/**
 * Computes the run's figures over every state of `log`.
 * @param sc, model, data  the run's scenario, its model and a workspace
 * @param out  filled (zeroed first); owned by the caller (large, ~2 MB: keep
 *             it off the stack). Its ops[] point into `log`: valid until
 *             firas_log_destroy().
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL argument);
 *         FIRAS_ERR_SIZE (a state whose joint count is not the scenario's,
 *         more than FIRAS_METRICS_MAX_TASKS task segments or more than
 *         FIRAS_METRICS_MAX_OPS actions: out->error says which); any
 *         status of the model's functions.
 */
firas_status_t firas_run_metrics(const firas_scenario_t *sc,
                                 const firas_model_t *model, firas_data_t *data,
                                 const firas_log_t *log, firas_run_metrics_t *out);

/** One state's geometry and margins: what the plots draw, per state. */
typedef struct {
  double tool[3];                          /**< tool point, world, m */
  double link_start[FIRAS_MAX_JOINTS][3];  /**< each link capsule's axis from
                                                its shape start, world ... m */
  double link_tip[FIRAS_MAX_JOINTS][3];    /**< ... to its shape tip, world, m */
  double limit_margin[FIRAS_MAX_JOINTS];   /**< min(q - lower, upper - q), rad or m */
} firas_state_figures_t;

/**
 * Forward kinematics and limit margins of one state (its q alone).
 * @param out  filled for the scenario's num_joints joints
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL argument);
 *         FIRAS_ERR_SIZE (s->num_joints is not the scenario's).
 */
firas_status_t firas_state_figures(const firas_scenario_t *sc,
                                   const firas_model_t *model, firas_data_t *data,
                                   const firas_arm_state_t *s,
                                   firas_state_figures_t *out);

/**
 * World axis (unit) of each joint at configuration q (sc->num_joints values),
 * in axes[3 * i]: the joint frame's axis, which q_i itself leaves unchanged.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL argument); any status of
 *         firas_fk.
 */
firas_status_t firas_joint_axes(const firas_scenario_t *sc, const firas_model_t *model,
                                firas_data_t *data, const double *q, double *axes);

#ifdef __cplusplus
}
#endif
#endif
