#include "firas/metrics.h"

#include <math.h>
#include <string.h>

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static double limit_margin(const firas_joint_spec_t *j, double q)
{
  return fmin(q - j->lower, j->upper - q);
}

/* Tool position, tool velocity and H = T + V_a for one state. */
static void tool_state(const firas_model_t *model, firas_data_t *data,
                       const firas_arm_state_t *s, const firas_exec_task_t *task,
                       double x[3], double *speed, double *H)
{
  const int n = s->num_joints;
  double J[3 * FIRAS_MAX_JOINTS], v[3] = {0}, T;
  firas_fk(model, data, s->q);
  firas_tool(model, data, x, J);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < n; c++)
      v[r] += J[r * n + c] * s->qd[c];
  *speed = norm3(v);
  firas_kinetic_energy(model, data, s->qd, &T);
  double Va = 0;
  for (int k = 0; k < 3; k++)
    Va += 0.5 * task->kp[k] * (x[k] - task->goal[k]) * (x[k] - task->goal[k]);
  *H = T + Va;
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

/* A task's segment starts at this state, with the tool at x. */
static void task_begin(firas_task_metrics_t *tm, const firas_arm_state_t *s,
                       const firas_exec_task_t *task, const double x[3], double H)
{
  tm->task_id = task->task_id;
  tm->first_tick = s->tick;
  memcpy(tm->goal, task->goal, sizeof tm->goal);
  memcpy(tm->start, x, sizeof tm->start);
  double d[3] = {task->goal[0] - x[0], task->goal[1] - x[1], task->goal[2] - x[2]};
  tm->straight = norm3(d);
  tm->time_to_tolerance_s = tm->settling_time_s = -1;
  tm->energy_start = H;
  tm->max_energy_rise = -INFINITY;
}

/* Travel past the goal along start->goal, and away from that line; e = x - goal. */
static void task_line(firas_task_metrics_t *tm, const firas_exec_task_t *task,
                      const double e[3])
{
  if (!(tm->straight > 0))
    return;
  double u[3], along = 0, lat2 = 0;
  for (int i = 0; i < 3; i++)
    u[i] = (task->goal[i] - tm->start[i]) / tm->straight;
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

/* Distance, tolerance times and the line figures of the tool at x, time t. */
static void task_at(firas_task_metrics_t *tm, const firas_exec_task_t *task,
                    const double x[3], double t)
{
  double e[3] = {x[0] - task->goal[0], x[1] - task->goal[1], x[2] - task->goal[2]};
  double dist = norm3(e);
  if (dist <= task->tolerance) {
    if (tm->time_to_tolerance_s < 0)
      tm->time_to_tolerance_s = t;
    if (tm->settling_time_s < 0)
      tm->settling_time_s = t;
  } else {
    tm->settling_time_s = -1;
  }
  task_line(tm, task, e);
  memcpy(tm->end, x, sizeof tm->end);
  tm->final_distance = dist;
}

/* The running task's segment, and the tool, H and saturation of the last state in one. */
typedef struct {
  firas_task_metrics_t *tm;
  double x[3], H;
  int saturated;
} task_cursor_t;

static firas_status_t count_task(const firas_scenario_t *sc, const firas_model_t *model,
                                 firas_data_t *data, const firas_log_t *log,
                                 const firas_arm_state_t *s, int *hint,
                                 firas_run_metrics_t *out, task_cursor_t *cur)
{
  /* The command answering this state says which task drives the arm now. */
  const firas_arm_command_t *c = firas_log_command_for(log, s->tick, hint);
  if (!c || c->task_id <= 0)
    return FIRAS_OK;
  const firas_exec_task_t *task = firas_log_task(log, c->task_id);
  if (!task)
    return FIRAS_OK;
  double x[3], speed, H;
  tool_state(model, data, s, task, x, &speed, &H);
  firas_task_metrics_t *tm = cur->tm;
  if (!tm || tm->task_id != c->task_id) {
    if (out->num_tasks == FIRAS_METRICS_MAX_TASKS)
      return FIRAS_ERR_SIZE;
    tm = cur->tm = &out->tasks[out->num_tasks++];
    task_begin(tm, s, task, x, H);
  } else {
    double step[3] = {x[0] - cur->x[0], x[1] - cur->x[1], x[2] - cur->x[2]};
    tm->path_length += norm3(step);
    if (!cur->saturated && H - cur->H > tm->max_energy_rise)
      tm->max_energy_rise = H - cur->H;
  }
  task_at(tm, task, x, (double)(s->tick - tm->first_tick) * sc->sim.dt_s);
  tm->last_tick = s->tick;
  tm->final_speed = speed;
  tm->final_joint_speed = 0;
  for (int i = 0; i < sc->num_joints; i++)
    tm->final_joint_speed = fmax(tm->final_joint_speed, fabs(s->qd[i]));
  cur->saturated = saturated(sc, c);
  tm->saturated_ticks += cur->saturated;
  memcpy(cur->x, x, sizeof cur->x);
  cur->H = H;
  return FIRAS_OK;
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
  if (log->num_statuses > 0) {
    out->final_state = log->statuses[log->num_statuses - 1].state;
    out->final_distance = log->statuses[log->num_statuses - 1].distance;
  }
}

firas_status_t firas_run_metrics(const firas_scenario_t *sc,
                                 const firas_model_t *model, firas_data_t *data,
                                 const firas_log_t *log, firas_run_metrics_t *out)
{
  if (!sc || !model || !data || !log || !out)
    return FIRAS_ERR_INVALID_ARG;
  run_init(sc, out);
  int hint = 0;
  task_cursor_t cur = {0};
  for (int k = 0; k < log->num_states; k++) {
    const firas_arm_state_t *s = &log->states[k];
    if (s->num_joints != sc->num_joints)
      return FIRAS_ERR_SIZE;
    if (firas_log_state_repeats(log, k))
      continue;
    count_state(out, s);
    count_contacts(out, s);
    count_limits(sc, out, s);
    firas_status_t st = count_task(sc, model, data, log, s, &hint, out, &cur);
    if (st != FIRAS_OK)
      return st;
  }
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
  static const double origin[3] = {0, 0, 0};
  for (int i = 0; i < sc->num_joints && st == FIRAS_OK; i++) {
    st = firas_point_position(model, data, i, origin, out->link_start[i]);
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
