/* The strategic node's state, shared by node.c (inputs, tasks, status) and
 * action.c (an action's route, stages, lock detection and unlocking). */
#ifndef FIRAS_STRATEGIC_NODE_INTERNAL_H
#define FIRAS_STRATEGIC_NODE_INTERNAL_H

#include "active_set.h"
#include "firas/field.h"
#include "firas/task.h"
#include "firas_unlock_attempt_t.h"
#include "geometry.h"
#include "node.h"
#include "unlock.h"

#define STRAT_MAX_ATTEMPTS 16
#define STRAT_DETAIL_LEN 240
/* Refused by execution this long (wall time, another strategic's tasks
 * taken): the action ends NOT_IN_CONTROL. Twice the holder's silence, so
 * that a restarted strategic's takeover is not one. */
#define STRAT_REFUSED_NS (2 * FIRAS_HOLDER_SILENT_NS)

/* One point of the route the tool follows. */
typedef struct {
  double x[3];
  double tolerance;  /* passed within it, m */
  int has_q;         /* a posture to take there */
  double q[FIRAS_MAX_JOINTS];
  int segment;       /* 1: the attractive point runs along the segment to it */
  int stage;         /* the staging stage it belongs to (0: none) */
} strat_point_t;

struct strategic_node {
  const firas_scenario_t *sc;
  strategic_options_t opt;
  FILE *log;
  firas_model_t *model;
  firas_data_t *data;
  strat_world_t world;
  firas_field_t full;  /* the scenario's field */

  /* the bus as heard */
  int have_state, state_fresh;
  int64_t utime, tick; /* of the latest ARM_STATE */
  firas_run_follow_t run; /* its plant (firas_run_follow, bus.h) */
  double q[FIRAS_MAX_JOINTS];
  double tool[3];
  firas_exec_status_t exec; /* latest status of our task (arrays below) */
  double exec_clearance[FIRAS_MAX_OBJECTS];
  int32_t exec_closest[FIRAS_MAX_OBJECTS];
  int exec_fresh;           /* a status of our task since the last poll */
  int64_t exec_seen_ns;     /* wall time of the last status of our task */
  /* the binding one level up (node.h) */
  int64_t instance_id;      /* ours, in every EXEC_TASK and ACTION_STATUS */
  firas_holder_t decision;  /* the decision instance whose ACTIONs we take */
  int64_t holder_silent_ns; /* its silence before another takes over */
  int64_t foreign;          /* ACTIONs and EXEC_STATUSes dropped (other run, instance) */
  int64_t refused_since_ns; /* execution takes another's tasks since (-1: not) */
  int64_t task_holder;      /* the strategic execution names (0: none yet) */
  int64_t now_ns;
  int have_world;
  int64_t world_tick;       /* of the last WORLD taken */

  /* the action */
  int64_t action_id;        /* 0: none yet */
  firas_plan_op_t op;
  int running;              /* 1 until it ends */
  int64_t end_utime, end_tick; /* once ended: the sim time it was judged at
                                  (its task's last EXEC_STATUS, else the
                                  latest state), what ACTION_STATUS then
                                  carries, so that the end's time does not
                                  depend on when strategic read the bus */
  int planned;              /* its route was planned (needs a state) */
  int routed;               /* ... and it is valid: tasks may be sent */
  int staged;               /* the object staged for its voids (-1: none) */
  int state, reason;
  char detail[STRAT_DETAIL_LEN];
  int64_t start_utime;      /* first state after it started (-1: not yet) */
  strat_point_t route[STRAT_MAX_ROUTE];
  int num_route, route_i;
  double seg_from[3];       /* where the current segment starts */
  int use_voids[FIRAS_MAX_OBJECTS];
  int num_stages;
  strat_active_t act;
  int64_t next_select;      /* utime of the next selection */
  double best;              /* best remaining route length, m */
  int64_t best_utime;
  int64_t fault_since, hold_since; /* utime, -1: not */
  int attitude_settled;
  double kp[3];             /* the gains in force */

  /* unlocking */
  strat_plan_t plans[STRAT_MAX_PLANS];
  int num_plans, next_plan;
  int attempting;           /* an attempt runs: attempts[num_attempts-1] */
  strat_point_t saved_route[STRAT_MAX_ROUTE]; /* the route it interrupted */
  int saved_num_route, saved_route_i;
  int detour_left;          /* intermediate points still to pass */
  int64_t attempt_deadline; /* utime */
  double unlock_used_s;
  double last_lock_distance;
  firas_unlock_attempt_t attempts[STRAT_MAX_ATTEMPTS];
  int num_attempts;
  int holding[FIRAS_MAX_OBJECTS], num_holding;

  /* the task */
  firas_exec_task_t task;
  firas_field_t field;
  firas_task_storage_t storage;
  int task_object[FIRAS_MAX_OBJECTS]; /* task object -> scenario object */
  int task_psp[FIRAS_MAX_PSPS];       /* task PSP -> scenario PSP */
  double task_q[FIRAS_MAX_JOINTS], task_kq[FIRAS_MAX_JOINTS]; /* posture */
  int64_t next_task_id;
  int task_dirty, task_sent, task_seen, task_new;
  int64_t task_pub_ns;

  /* the status */
  firas_action_status_t status;
  int32_t st_active[FIRAS_MAX_OBJECTS];
  int32_t st_holding[FIRAS_MAX_OBJECTS];
  double st_q[FIRAS_MAX_JOINTS];
  int status_dirty;
  int64_t status_pub_ns;
};

/* action.c */
void strat_action_start(strategic_node_t *nd, const firas_plan_op_t *op);
void strat_action_step(strategic_node_t *nd);
void strat_action_end(strategic_node_t *nd, int state, int reason,
                      const char *fmt, ...);
const strat_point_t *strat_target(const strategic_node_t *nd);
void strat_attractive_point(const strategic_node_t *nd, double x[3]);
/* 1 when the attractive point is the op's goal itself (the goal-aware repulsion
 * is on only then, docs/goal_near_objects.md), else 0. */
int strat_aims_at_goal(const strategic_node_t *nd);
double strat_goal_distance(const strategic_node_t *nd);

/* node.c */
void strat_log(const strategic_node_t *nd, const char *fmt, ...);
void strat_select(strategic_node_t *nd, int force);

#endif
