#include "firas/metrics.h"

#include <math.h>
#include <string.h>

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static double limit_margin(const firas_joint_spec_t *j, double q)
{
  return fmin(q - j->lower, j->upper - q);
}

/* One state's tool position, tool speed and kinetic energy. */
typedef struct {
  double x[3], speed, T;
} kin_t;

static void state_kin(const firas_model_t *model, firas_data_t *data,
                      const firas_arm_state_t *s, kin_t *k)
{
  const int n = s->num_joints;
  double J[3 * FIRAS_MAX_JOINTS], v[3] = {0};
  firas_fk(model, data, s->q);
  firas_tool(model, data, k->x, J);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < n; c++)
      v[r] += J[r * n + c] * s->qd[c];
  k->speed = norm3(v);
  firas_kinetic_energy(model, data, s->qd, &k->T);
}

/* H = T + V_a with the task's gains and attractive point. */
static double energy(const kin_t *k, const firas_exec_task_t *task)
{
  double Va = 0;
  for (int i = 0; i < 3; i++)
    Va += 0.5 * task->kp[i] * (k->x[i] - task->goal[i]) * (k->x[i] - task->goal[i]);
  return k->T + Va;
}

static int saturated(const firas_scenario_t *sc, const firas_arm_command_t *c)
{
  for (int i = 0; i < c->num_joints && i < sc->num_joints; i++)
    if (fabs(c->tau[i]) >= sc->joints[i].effort * (1 - 1e-9))
      return 1;
  return 0;
}

static void run_init(const firas_scenario_t *sc, firas_run_metrics_t *out)
{
  memset(out, 0, sizeof *out);
  out->min_limit_margin = INFINITY;
  out->min_limit_joint = -1;
  for (int i = 0; i < sc->num_joints; i++)
    out->joint_min_margin[i] = INFINITY;
  out->min_distance = 1e9;
  out->min_distance_link = out->min_distance_object = -1;
  out->min_psp_clearance = INFINITY;
  out->final_state = -1;
  out->final_distance = NAN;
}

/* Ticks, faults and counters of one (new) state. */
static void count_state(firas_run_metrics_t *out, const firas_arm_state_t *s)
{
  if (out->num_states == 0)
    out->first_tick = s->tick;
  else if (s->tick > out->last_tick + 1)
    out->tick_gaps += (int)(s->tick - out->last_tick - 1);
  out->num_states++;
  out->last_tick = s->tick;
  out->last_state_time_s = (double)s->utime * 1e-6;
  /* Braked before any command (real time) is the start, not a fault. */
  if ((s->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG) &&
      !(s->faults & FIRAS_ARM_STATE_T_FAULT_WAITING))
    out->watchdog_ticks++;
  out->commands_dropped = s->commands_dropped;
  out->deadline_misses = s->deadline_misses;
  out->foreign_commands = s->foreign_commands;
}

/* The plant's collision detection in one state. */
static void count_contacts(firas_run_metrics_t *out, const firas_arm_state_t *s)
{
  if (s->num_contacts > 0)
    out->contact_ticks++;
  if (s->num_contacts > out->max_contacts)
    out->max_contacts = s->num_contacts;
  if (s->max_penetration > out->max_penetration)
    out->max_penetration = s->max_penetration;
  if (s->closest_object >= 0 && s->min_distance < out->min_distance) {
    out->min_distance = s->min_distance;
    out->min_distance_link = s->closest_link;
    out->min_distance_object = s->closest_object;
    out->min_distance_time_s = (double)s->utime * 1e-6;
  }
}

/* Limit margins and effort ratio of one state. */
static void count_limits(const firas_scenario_t *sc, firas_run_metrics_t *out,
                         const firas_arm_state_t *s)
{
  for (int i = 0; i < sc->num_joints; i++) {
    const firas_joint_spec_t *j = &sc->joints[i];
    double m = limit_margin(j, s->q[i]);
    if (m < out->joint_min_margin[i])
      out->joint_min_margin[i] = m;
    if (m < out->min_limit_margin) {
      out->min_limit_margin = m;
      out->min_limit_joint = i;
    }
    double r = fabs(s->tau[i]) / j->effort;
    if (r > out->max_effort_ratio)
      out->max_effort_ratio = r;
  }
}

/* A segment (a task's or an op's) starts at this state, with the tool at x. */
static void seg_begin(firas_task_metrics_t *tm, const firas_arm_state_t *s,
                      const double goal[3], const double x[3], double H)
{
  tm->first_tick = s->tick;
  memcpy(tm->goal, goal, sizeof tm->goal);
  memcpy(tm->start, x, sizeof tm->start);
  double d[3] = {goal[0] - x[0], goal[1] - x[1], goal[2] - x[2]};
  tm->straight = norm3(d);
  tm->time_to_tolerance_s = tm->settling_time_s = -1;
  tm->energy_start = H;
  tm->max_energy_rise = -INFINITY;
}

/* Travel past the goal along start->goal, and away from that line; e = x - goal. */
static void seg_line(firas_task_metrics_t *tm, const double e[3])
{
  if (!(tm->straight > 0))
    return;
  double u[3], along = 0, lat2 = 0;
  for (int i = 0; i < 3; i++)
    u[i] = (tm->goal[i] - tm->start[i]) / tm->straight;
  for (int i = 0; i < 3; i++)
    along += e[i] * u[i]; /* > 0: past the goal */
  if (along > tm->overshoot)
    tm->overshoot = along;
  for (int i = 0; i < 3; i++) {
    double r = e[i] - along * u[i];
    lat2 += r * r;
  }
  if (sqrt(lat2) > tm->max_deviation)
    tm->max_deviation = sqrt(lat2);
}

/* The segment's figures at one more state: the tool at k, `rise` the step
 * of H since the last state when it counts (else NAN), `sat` 1 if the
 * command answering the state saturates. first: the segment's first state. */
static void seg_state(const firas_scenario_t *sc, firas_task_metrics_t *tm,
                      const firas_arm_state_t *s, double tolerance, const kin_t *k,
                      int first, double rise, int sat)
{
  if (!first) {
    double step[3] = {k->x[0] - tm->end[0], k->x[1] - tm->end[1], k->x[2] - tm->end[2]};
    tm->path_length += norm3(step);
    if (rise > tm->max_energy_rise)
      tm->max_energy_rise = rise;
  }
  double e[3] = {k->x[0] - tm->goal[0], k->x[1] - tm->goal[1], k->x[2] - tm->goal[2]};
  double dist = norm3(e), t = (double)(s->tick - tm->first_tick) * sc->sim.dt_s;
  if (dist <= tolerance) {
    if (tm->time_to_tolerance_s < 0)
      tm->time_to_tolerance_s = t;
    if (tm->settling_time_s < 0)
      tm->settling_time_s = t;
  } else {
    tm->settling_time_s = -1;
  }
  seg_line(tm, e);
  memcpy(tm->end, k->x, sizeof tm->end);
  tm->final_distance = dist;
  tm->last_tick = s->tick;
  tm->final_speed = k->speed;
  tm->final_joint_speed = 0;
  for (int i = 0; i < sc->num_joints; i++)
    tm->final_joint_speed = fmax(tm->final_joint_speed, fabs(s->qd[i]));
  tm->saturated_ticks += sat;
}

/* The task driving the arm at one state (from the command answering it). */
typedef struct {
  const firas_exec_task_t *task; /* NULL: no command with a logged task */
  double H;                      /* energy() with it */
  int saturated;                 /* the command saturates */
} drive_t;

/* The last state seen: its drive and the running task segment. */
typedef struct {
  firas_task_metrics_t *tm;
  drive_t last;
} task_cursor_t;

static firas_status_t count_task(const firas_scenario_t *sc, const firas_arm_state_t *s,
                                 const kin_t *k, const drive_t *d,
                                 firas_run_metrics_t *out, task_cursor_t *cur)
{
  if (!d->task)
    return FIRAS_OK;
  firas_task_metrics_t *tm = cur->tm;
  int first = !tm || tm->task_id != d->task->task_id;
  if (first) {
    if (out->num_tasks == FIRAS_METRICS_MAX_TASKS) {
      out->error = "more than FIRAS_METRICS_MAX_TASKS (8192) task segments in the log";
      return FIRAS_ERR_SIZE;
    }
    tm = cur->tm = &out->tasks[out->num_tasks++];
    tm->task_id = d->task->task_id;
    seg_begin(tm, s, d->task->goal, k->x, d->H);
  }
  double rise = !first && !cur->last.saturated ? d->H - cur->last.H : NAN;
  seg_state(sc, tm, s, d->task->tolerance, k, first, rise, d->saturated);
  return FIRAS_OK;
}

/* The drive of state s: the command answering it says which task drives
 * the arm now (the last drive's task is kept when the id is the same). */
static void drive_of(const firas_scenario_t *sc, const firas_log_t *log,
                     const firas_arm_state_t *s, const kin_t *k, int *hint,
                     const drive_t *last, drive_t *d)
{
  *d = (drive_t){NULL, NAN, 0};
  const firas_arm_command_t *c = firas_log_command_for(log, s->tick, hint);
  if (!c || c->task_id <= 0)
    return;
  d->task = last->task && last->task->task_id == c->task_id ? last->task
                                                           : firas_log_task(log, c->task_id);
  if (!d->task)
    return;
  d->H = energy(k, d->task);
  d->saturated = saturated(sc, c);
}

/* What the execution level reported: clearances and its last word. */
static void count_statuses(const firas_log_t *log, firas_run_metrics_t *out)
{
  for (int k = 0; k < log->num_statuses; k++) {
    const firas_exec_status_t *st = &log->statuses[k];
    for (int i = 0; i < st->num_objects; i++)
      if (st->clearance[i] < out->min_psp_clearance)
        out->min_psp_clearance = st->clearance[i];
  }
  /* the last word of the controller holding the arm (a refused one's
   * NOT_IN_CONTROL is not about the arm) */
  for (int k = log->num_statuses - 1; k >= 0; k--)
    if (log->statuses[k].state != FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL) {
      out->final_state = log->statuses[k].state;
      out->final_distance = log->statuses[k].distance;
      break;
    }
}

/* 1 if the action carries plan op `op`: same kind, goal and tolerance (the
 * codec copies them as they are: bit for bit). */
static int action_is_op(const firas_action_t *a, const firas_plan_op_t *op)
{
  static const int8_t kinds[] = {[FIRAS_OP_MOVE] = FIRAS_ACTION_T_OP_MOVE,
                                 [FIRAS_OP_PATH] = FIRAS_ACTION_T_OP_PATH,
                                 [FIRAS_OP_HOLD] = FIRAS_ACTION_T_OP_HOLD};
  return (int)op->op >= 0 && op->op <= FIRAS_OP_HOLD && a->op == kinds[op->op] &&
         !memcmp(a->goal, op->goal, sizeof a->goal) && a->tolerance == op->tolerance;
}

/* The actions of ACTION_STATUS, in order of their first status, with their
 * last status, their ACTION and the plan op each carries. */
static firas_status_t find_ops(const firas_scenario_t *sc, const firas_log_t *log,
                               firas_run_metrics_t *out)
{
  for (int k = 0; k < log->num_action_statuses; k++) {
    const firas_action_status_t *st = &log->action_statuses[k];
    if (st->action_id <= 0)
      continue;
    int i = out->num_ops - 1;
    while (i >= 0 && out->ops[i].action_id != st->action_id)
      i--;
    if (i < 0) {
      if (out->num_ops == FIRAS_METRICS_MAX_OPS) {
        out->error = "more than FIRAS_METRICS_MAX_OPS (256) actions in the log's ACTION_STATUS";
        return FIRAS_ERR_SIZE;
      }
      i = out->num_ops++;
      firas_op_metrics_t *om = &out->ops[i];
      om->action_id = st->action_id;
      om->start_utime = st->utime;
      om->action = firas_log_action(log, st->action_id);
      om->tolerance = om->action ? om->action->tolerance : NAN;
    }
    out->ops[i].last_status = st;
  }
  int cursor = -1;
  for (int i = 0; i < out->num_ops; i++) {
    firas_op_metrics_t *om = &out->ops[i];
    om->plan_op = -1;
    for (int j = cursor + 1; om->action && j < sc->num_ops && om->plan_op < 0; j++)
      if (action_is_op(om->action, &sc->plan[j]))
        om->plan_op = j;
    if (om->plan_op < 0 && om->action && cursor >= 0 &&
        action_is_op(om->action, &sc->plan[cursor]))
      om->plan_op = cursor; /* a retry of the same op */
    if (om->plan_op >= 0)
      cursor = om->plan_op;
  }
  return FIRAS_OK;
}

/* One more state of an op's segment; `last`: the drive of the segment's
 * previous state (unset for its first). */
static void count_op(const firas_scenario_t *sc, firas_op_metrics_t *om,
                     const firas_arm_state_t *s, const kin_t *k, const drive_t *d,
                     const drive_t *last)
{
  static const double unknown[3] = {NAN, NAN, NAN};
  int first = om->num_states++ == 0;
  if (first)
    seg_begin(&om->fig, s, om->action ? om->action->goal : unknown, k->x, d->H);
  int same_task = !first && d->task && last->task && last->task->task_id == d->task->task_id;
  double rise = same_task && !last->saturated ? d->H - last->H : NAN;
  seg_state(sc, &om->fig, s, om->tolerance, k, first, rise, d->saturated);
  if (d->task && d->task->task_id != om->last_task_id) {
    om->num_tasks++;
    if (!om->first_task_id)
      om->first_task_id = d->task->task_id;
    om->last_task_id = d->task->task_id;
  }
  om->reached = om->action && om->fig.final_distance <= om->tolerance;
}

/* Every state: the run's counters, its task segments and its op segments. */
static firas_status_t count_states(const firas_scenario_t *sc, const firas_model_t *model,
                                   firas_data_t *data, const firas_log_t *log,
                                   firas_run_metrics_t *out)
{
  int hint = 0, op = -1;
  task_cursor_t cur = {NULL, {NULL, NAN, 0}};
  drive_t op_last = {NULL, NAN, 0};
  for (int k = 0; k < log->num_states; k++) {
    const firas_arm_state_t *s = &log->states[k];
    if (s->num_joints != sc->num_joints) {
      out->error = "an ARM_STATE's num_joints is not the scenario's";
      return FIRAS_ERR_SIZE;
    }
    if (firas_log_state_repeats(log, k)) {
      out->states_again++;
      continue;
    }
    count_state(out, s);
    count_contacts(out, s);
    count_limits(sc, out, s);
    kin_t kin;
    drive_t d;
    state_kin(model, data, s, &kin);
    drive_of(sc, log, s, &kin, &hint, &cur.last, &d);
    firas_status_t st = count_task(sc, s, &kin, &d, out, &cur);
    if (st != FIRAS_OK)
      return st;
    if (d.task)
      cur.last = d;
    while (op + 1 < out->num_ops && out->ops[op + 1].start_utime <= s->utime)
      op++;
    if (op >= 0) {
      count_op(sc, &out->ops[op], s, &kin, &d, &op_last);
      op_last = d;
    }
  }
  return FIRAS_OK;
}

firas_status_t firas_run_metrics(const firas_scenario_t *sc,
                                 const firas_model_t *model, firas_data_t *data,
                                 const firas_log_t *log, firas_run_metrics_t *out)
{
  if (!sc || !model || !data || !log || !out)
    return FIRAS_ERR_INVALID_ARG;
  run_init(sc, out);
  firas_status_t st = find_ops(sc, log, out);
  if (st == FIRAS_OK)
    st = count_states(sc, model, data, log, out);
  if (st != FIRAS_OK)
    return st;
  count_statuses(log, out);
  out->sim_time_s = (double)(out->last_tick - out->first_tick) * sc->sim.dt_s;
  return FIRAS_OK;
}

firas_status_t firas_state_figures(const firas_scenario_t *sc,
                                   const firas_model_t *model, firas_data_t *data,
                                   const firas_arm_state_t *s,
                                   firas_state_figures_t *out)
{
  if (!sc || !model || !data || !s || !out)
    return FIRAS_ERR_INVALID_ARG;
  if (s->num_joints != sc->num_joints)
    return FIRAS_ERR_SIZE;
  firas_status_t st = firas_fk(model, data, s->q);
  if (st == FIRAS_OK)
    st = firas_tool(model, data, out->tool, NULL);
  for (int i = 0; i < sc->num_joints && st == FIRAS_OK; i++) {
    st = firas_point_position(model, data, i, sc->joints[i].start, out->link_start[i]);
    if (st == FIRAS_OK)
      st = firas_point_position(model, data, i, sc->joints[i].tip, out->link_tip[i]);
    out->limit_margin[i] = limit_margin(&sc->joints[i], s->q[i]);
  }
  return st;
}

firas_status_t firas_joint_axes(const firas_scenario_t *sc, const firas_model_t *model,
                                firas_data_t *data, const double *q, double *axes)
{
  if (!sc || !model || !data || !q || !axes)
    return FIRAS_ERR_INVALID_ARG;
  firas_status_t st = firas_fk(model, data, q);
  for (int i = 0; i < sc->num_joints && st == FIRAS_OK; i++) {
    double R[9], p[3];
    const double *a = sc->joints[i].axis;
    st = firas_link_pose(model, data, i, R, p);
    for (int r = 0; r < 3; r++)
      axes[3 * i + r] = R[3 * r] * a[0] + R[3 * r + 1] * a[1] + R[3 * r + 2] * a[2];
  }
  return st;
}
