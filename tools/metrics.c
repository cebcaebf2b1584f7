#include "firas/metrics.h"

#include <math.h>
#include <string.h>

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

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

firas_status_t firas_run_metrics(const firas_scenario_t *sc,
                                 const firas_model_t *model, firas_data_t *data,
                                 const firas_log_t *log, firas_run_metrics_t *out)
{
  if (!sc || !model || !data || !log || !out)
    return FIRAS_ERR_INVALID_ARG;
  memset(out, 0, sizeof *out);
  out->min_limit_margin = INFINITY;
  out->min_limit_joint = -1;
  out->min_distance = 1e9;
  out->min_distance_link = out->min_distance_object = -1;
  const int n = sc->num_joints;
  const double dt = sc->sim.dt_s;
  int hint = 0;
  firas_task_metrics_t *tm = NULL;
  double prev_x[3] = {0}, prev_H = 0;
  int prev_saturated = 0;
  for (int k = 0; k < log->num_states; k++) {
    const firas_arm_state_t *s = &log->states[k];
    if (s->num_joints != n)
      return FIRAS_ERR_SIZE;
    /* The waiting state 0 is republished until control starts. */
    if (k > 0 && s->tick == log->states[k - 1].tick)
      continue;
    if (out->num_states == 0)
      out->first_tick = s->tick;
    else if (s->tick > out->last_tick + 1)
      out->tick_gaps += (int)(s->tick - out->last_tick - 1);
    out->num_states++;
    out->last_tick = s->tick;
    /* Braked before any command (real time) is the start, not a fault. */
    if ((s->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG) &&
        !(s->faults & FIRAS_ARM_STATE_T_FAULT_WAITING))
      out->watchdog_ticks++;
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
    out->commands_dropped = s->commands_dropped;
    out->deadline_misses = s->deadline_misses;
    for (int i = 0; i < n; i++) {
      const firas_joint_spec_t *j = &sc->joints[i];
      double m = fmin(s->q[i] - j->lower, j->upper - s->q[i]);
      if (m < out->min_limit_margin) {
        out->min_limit_margin = m;
        out->min_limit_joint = i;
      }
      double r = fabs(s->tau[i]) / j->effort;
      if (r > out->max_effort_ratio)
        out->max_effort_ratio = r;
    }
    /* The command answering this state says which task drives the arm now. */
    const firas_arm_command_t *c = firas_log_command_for(log, s->tick, &hint);
    if (!c || c->task_id <= 0)
      continue;
    const firas_exec_task_t *task = firas_log_task(log, c->task_id);
    if (!task)
      continue;
    double x[3], speed, H;
    tool_state(model, data, s, task, x, &speed, &H);
    if (!tm || tm->task_id != c->task_id) {
      if (out->num_tasks == FIRAS_METRICS_MAX_TASKS)
        return FIRAS_ERR_SIZE;
      tm = &out->tasks[out->num_tasks++];
      tm->task_id = c->task_id;
      tm->first_tick = s->tick;
      memcpy(tm->goal, task->goal, sizeof tm->goal);
      memcpy(tm->start, x, sizeof tm->start);
      double d[3] = {task->goal[0] - x[0], task->goal[1] - x[1], task->goal[2] - x[2]};
      tm->straight = norm3(d);
      tm->time_to_tolerance_s = tm->settling_time_s = -1;
      tm->energy_start = H;
      tm->max_energy_rise = -INFINITY;
    } else {
      double step[3] = {x[0] - prev_x[0], x[1] - prev_x[1], x[2] - prev_x[2]};
      tm->path_length += norm3(step);
      if (!prev_saturated && H - prev_H > tm->max_energy_rise)
        tm->max_energy_rise = H - prev_H;
    }
    double t = (double)(s->tick - tm->first_tick) * dt;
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
    if (tm->straight > 0) {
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
    tm->last_tick = s->tick;
    memcpy(tm->end, x, sizeof tm->end);
    tm->final_distance = dist;
    tm->final_speed = speed;
    tm->final_joint_speed = 0;
    for (int i = 0; i < n; i++)
      tm->final_joint_speed = fmax(tm->final_joint_speed, fabs(s->qd[i]));
    prev_saturated = saturated(sc, c);
    tm->saturated_ticks += prev_saturated;
    memcpy(prev_x, x, sizeof prev_x);
    prev_H = H;
  }
  out->sim_time_s = (double)(out->last_tick - out->first_tick) * dt;
  return FIRAS_OK;
}
