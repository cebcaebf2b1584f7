/* The frame scheduler (main thread): receives ARM_STATE, EXEC_TASK,
 * EXEC_STATUS and SCENARIO, and turns states into frames.
 *
 * Frame k is the instant t_k = floor(k * 1e6 / fps) us of sim time and
 * shows the latest ARM_STATE with utime <= t_k, the latest EXEC_TASK and
 * EXEC_STATUS with utime <= t_k (in arrival order). Frames run from the
 * first instant at or after the first state to the last instant at or
 * before the last state: a run logged from utime 0 to D us gives
 * floor(D * fps / 1e6) + 1 frames, named PREFIX%06d.png by k. Every
 * message goes through its guarded decoder (firas/guard.h); a refused one
 * is counted as invalid. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "firas/guard.h"
#include "firas/task.h"

/* A frame is finalised once states reach this far past its instant, so
 * that an EXEC_TASK/EXEC_STATUS of that instant arriving a little after
 * the next state (another process) is still taken into account. */
#define FRAME_LAG_US 50000

rnd_outcome_t rnd_has_failed(app_t *a)
{
  pthread_mutex_lock(&a->mu);
  rnd_outcome_t f = a->failed;
  pthread_mutex_unlock(&a->mu);
  return f;
}

static void push_ready(app_t *a, job_t *j)
{
  j->next = NULL;
  pthread_mutex_lock(&a->mu);
  if (a->ready_tail)
    a->ready_tail->next = j;
  else
    a->ready_head = j;
  a->ready_tail = j;
  pthread_cond_broadcast(&a->cv);
  pthread_mutex_unlock(&a->mu);
}

/* Latest task/status (arrival order) with utime <= t. */
static void finalise(app_t *a, job_t *j)
{
  for (int i = a->num_tasks - 1; i >= 0; i--)
    if (a->tasks[i]->utime <= j->t_us) {
      j->task = a->tasks[i];
      break;
    }
  for (int i = a->num_stats - 1; i >= 0; i--)
    if (a->stats[i].utime <= j->t_us) {
      j->have_status = 1;
      j->st = a->stats[i];
      break;
    }
  j->have_plan = rnd_plan_at(a, j->t_us, &j->plan);
  push_ready(a, j);
}

static void finalise_until(app_t *a, int64_t u, int all)
{
  while (a->pend_head && (all || a->pend_head->t_us + FRAME_LAG_US < u)) {
    job_t *j = a->pend_head;
    a->pend_head = j->next;
    if (!a->pend_head)
      a->pend_tail = NULL;
    finalise(a, j);
  }
}

/* Frames at instants in [last_utime, u) get the last state. */
static int emit_frames_before(app_t *a, int64_t u, int inclusive)
{
  for (;;) {
    int64_t t = rnd_frame_utime(a->next_k, a->o.fps);
    if (inclusive ? t > u : t >= u)
      return 0;
    job_t *j = calloc(1, sizeof *j);
    if (!j)
      return -1;
    j->k = a->next_k++;
    j->t_us = t;
    j->n = a->n_last;
    memcpy(j->q, a->last_q, sizeof(double) * (size_t)a->n_last);
    if ((j->have_objects = a->have_state_objects))
      j->objects = a->state_objects;
    if (a->pend_tail)
      a->pend_tail->next = j;
    else
      a->pend_head = j;
    a->pend_tail = j;
  }
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_arm_state_t s;
  if (firas_arm_state_decode_guarded(rbuf->data, (int)rbuf->data_size, &s, NULL, 0)) {
    a->invalid++;
    return;
  }
  if (s.num_joints < 1 || s.num_joints > FIRAS_MAX_JOINTS || s.utime < 0 ||
      !firas_all_finite(s.q, s.num_joints) ||
      (a->have_last && s.num_joints != a->n_last)) {
    a->invalid++;
  } else if (a->have_last && s.utime < a->last_utime) {
    a->out_of_order++;
  } else {
    if (!a->have_last)
      a->next_k = rnd_first_frame(s.utime, a->o.fps);
    else if (emit_frames_before(a, s.utime, 0))
      firas_proc_stop();
    a->have_last = 1;
    if ((a->have_state_objects = a->have_objects))
      a->state_objects = a->objects;
    a->n_last = s.num_joints;
    a->last_utime = s.utime;
    memcpy(a->last_q, s.q, sizeof(double) * (size_t)s.num_joints);
    a->num_states++;
    a->last_state_ns = firas_wall_ns();
    finalise_until(a, s.utime, 0);
  }
  firas_arm_state_t_decode_cleanup(&s);
}

/* OBJECTS: where the objects are (moving ones drawn there, absent ones not). */
static void on_objects(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  static firas_poses_msg_t m;
  if (firas_objects_decode_fixed(rbuf->data, (int)rbuf->data_size, &m) != FIRAS_OK) {
    a->invalid++;
    return;
  }
  for (int i = 0; i < m.poses.num_objects; i++)
    if (!firas_all_finite(m.poses.displacement[i], 3)) {
      a->invalid++;
      return;
    }
  a->objects = m.poses;
  a->have_objects = 1;
}

static void on_task(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_exec_task_t t;
  if (firas_exec_task_decode_guarded(rbuf->data, (int)rbuf->data_size, &t, NULL, 0)) {
    a->invalid++;
    return;
  }
  /* Only the goal and the PSPs are drawn, so only they are judged (the
   * execution level judges the rest); links up to FIRAS_MAX_JOINTS, since
   * the scenario may come later than its tasks. */
  static firas_psp_spec_t psps[FIRAS_MAX_PSPS];
  int ok = t.task_id > 0 && firas_all_finite(t.goal, 3) &&
           firas_task_psps_to_field(&t, FIRAS_MAX_JOINTS, psps, NULL, 0) == FIRAS_OK;
  if (!ok) {
    a->invalid++;
  } else if (!a->num_tasks || a->tasks[a->num_tasks - 1]->task_id != t.task_id) {
    task_entry_t *e = calloc(1, sizeof *e);
    if (e && t.num_psps)
      e->psps = calloc((size_t)t.num_psps, sizeof *e->psps);
    if (a->num_tasks == a->cap_tasks) {
      int nc = a->cap_tasks ? 2 * a->cap_tasks : 16;
      task_entry_t **nt = realloc(a->tasks, (size_t)nc * sizeof *nt);
      if (nt)
        a->tasks = nt, a->cap_tasks = nc;
    }
    if (!e || (t.num_psps && !e->psps) || a->num_tasks == a->cap_tasks) {
      if (e)
        free(e->psps);
      free(e);
      firas_proc_stop();
    } else {
      e->utime = t.utime, e->task_id = t.task_id, e->num_psps = t.num_psps;
      memcpy(e->goal, t.goal, sizeof e->goal);
      if (t.num_psps)
        memcpy(e->psps, psps, sizeof *e->psps * (size_t)t.num_psps);
      a->tasks[a->num_tasks++] = e;
    }
  }
  firas_exec_task_t_decode_cleanup(&t);
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_exec_status_t m;
  if (firas_exec_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, NULL, 0)) {
    a->invalid++;
    return;
  }
  if (!isfinite(m.distance) || m.num_objects < 0 ||
      !firas_all_finite(m.clearance, m.num_objects)) {
    a->invalid++;
  } else {
    if (a->num_stats == a->cap_stats) {
      int nc = a->cap_stats ? 2 * a->cap_stats : 1024;
      status_sum_t *ns = realloc(a->stats, (size_t)nc * sizeof *ns);
      if (!ns) {
        firas_proc_stop();
        firas_exec_status_t_decode_cleanup(&m);
        return;
      }
      a->stats = ns, a->cap_stats = nc;
    }
    status_sum_t *s = &a->stats[a->num_stats++];
    *s = (status_sum_t){.utime = m.utime, .state = m.state, .distance = m.distance};
    for (int i = 0; i < m.num_objects; i++)
      if (!s->have_clearance || m.clearance[i] < s->min_clearance)
        s->have_clearance = 1, s->min_clearance = m.clearance[i];
  }
  firas_exec_status_t_decode_cleanup(&m);
}

static void on_scenario(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_scenario_msg_t m;
  if (firas_scenario_msg_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, NULL, 0)) {
    a->invalid++;
    return;
  }
  char *json = m.json ? strdup(m.json) : NULL;
  firas_scenario_msg_t_decode_cleanup(&m);
  if (!json) {
    a->invalid++;
    return;
  }
  pthread_mutex_lock(&a->mu);
  if (!a->scn_json) {
    a->scn_json = json;
    json = NULL;
    pthread_cond_broadcast(&a->cv);
  } else if (strcmp(a->scn_json, json)) {
    a->scn_differs = 1;
  }
  pthread_mutex_unlock(&a->mu);
  free(json);
}


void rnd_sched_subscribe(app_t *a, lcm_t *lcm)
{
  lcm_subscription_t *subs[5] = {
      lcm_subscribe(lcm, a->o.proc.ch.arm_state, on_state, a),
      lcm_subscribe(lcm, a->o.proc.ch.exec_task, on_task, a),
      lcm_subscribe(lcm, a->o.proc.ch.exec_status, on_status, a),
      lcm_subscribe(lcm, a->o.proc.ch.scenario, on_scenario, a),
      lcm_subscribe(lcm, a->o.proc.ch.objects, on_objects, a)};
  for (int i = 0; i < 5; i++)
    lcm_subscription_set_queue_capacity(subs[i], 0); /* 0: unbounded */
  rnd_plan_subscribe(a, lcm);
}

void rnd_sched_flush(app_t *a)
{
  if (a->have_last && emit_frames_before(a, a->last_utime, 1) == 0)
    finalise_until(a, 0, 1);
  pthread_mutex_lock(&a->mu);
  a->producer_done = 1;
  pthread_cond_broadcast(&a->cv);
  pthread_mutex_unlock(&a->mu);
}

void rnd_sched_free(app_t *a)
{
  for (int i = 0; i < a->num_tasks; i++) {
    free(a->tasks[i]->psps);
    free(a->tasks[i]);
  }
  free(a->tasks);
  free(a->stats);
  rnd_plan_free(a);
  free(a->scn_json);
  while (a->ready_head) {
    job_t *j = a->ready_head;
    a->ready_head = j->next;
    free(j);
  }
}
