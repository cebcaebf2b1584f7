/* The strategic node (node.h): inputs, the active set, tasks and status.
 * An action's own logic is action.c. No LCM here. */
#include "node_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "firas/action.h"

#define FIRST_REPUBLISH_NS 50000000LL
#define REPUBLISH_NS 250000000LL

strategic_options_t strategic_options_default(void)
{
  strategic_options_t o = {
      .reselect_s = 0.05, .margin_m = 0.15, .lock_window_s = 2.0,
      .lock_progress_m = 0.002, .silent_wall_s = 2.0, .status_wall_s = 0.25,
      .via_tolerance_m = 0.02, .detour_tolerance_m = 0.03,
      .lookahead_m = 0.1, .unlock = 1, .full_field = 0};
  return o;
}

void strat_log(const strategic_node_t *nd, const char *fmt, ...)
{
  if (!nd->log)
    return;
  va_list ap;
  va_start(ap, fmt);
  fprintf(nd->log, "firas-strategic: [action %lld, sim %.3f s] ",
          (long long)nd->action_id, nd->utime * 1e-6);
  vfprintf(nd->log, fmt, ap);
  fputc('\n', nd->log);
  fflush(nd->log);
  va_end(ap);
}

firas_status_t strategic_node_create(const firas_scenario_t *sc,
                                     const strategic_options_t *opt,
                                     FILE *log, strategic_node_t **out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  *out = NULL;
  if (!sc)
    return FIRAS_ERR_INVALID_ARG;
  strategic_node_t *nd = calloc(1, sizeof *nd);
  if (!nd)
    return FIRAS_ERR_NOMEM;
  nd->sc = sc;
  nd->opt = opt ? *opt : strategic_options_default();
  nd->log = log;
  nd->next_task_id = 1;
  nd->start_utime = -1;
  nd->refused_since_ns = -1;
  nd->holder_silent_ns = FIRAS_HOLDER_SILENT_NS;
  firas_status_t st = firas_random_id(&nd->instance_id);
  if (st == FIRAS_OK)
    st = firas_model_create(sc, &nd->model);
  if (st == FIRAS_OK)
    st = firas_data_create(nd->model, &nd->data);
  if (st == FIRAS_OK)
    st = strat_world_build(sc, &nd->world);
  if (st == FIRAS_OK)
    st = firas_field_from_scenario(sc, &nd->full);
  if (st != FIRAS_OK) {
    strategic_node_destroy(nd);
    return st;
  }
  nd->status.detail = nd->detail;
  *out = nd;
  return FIRAS_OK;
}

void strategic_node_destroy(strategic_node_t *nd)
{
  if (!nd)
    return;
  firas_data_destroy(nd->data);
  firas_model_destroy(nd->model);
  free(nd);
}

/* 1 when msg's run is the plant's we follow (or either is unknown yet). */
static int of_our_run(const strategic_node_t *nd, int64_t run_id)
{
  return run_id == 0 || !nd->run.have || run_id == nd->run.run_id;
}

/* The binding (node.h): 1 when msg is of our run and of the decision
 * instance holding us (*took_over: a new one after the holder's silence). */
static int action_bound(strategic_node_t *nd, const firas_action_t *msg, int *took_over)
{
  const int64_t before = nd->decision.holder_id;
  if (!of_our_run(nd, msg->run_id)) {
    nd->foreign++;
    strat_log(nd, "dropped action %lld: run id %llx, not the live plant's %llx",
              (long long)msg->action_id, (unsigned long long)msg->run_id,
              (unsigned long long)nd->run.run_id);
    return 0;
  }
  if (!firas_holder_take(&nd->decision, msg->instance_id, nd->now_ns, nd->holder_silent_ns,
                         took_over)) {
    if (nd->foreign++ % 20 == 0) /* a live rival republishes 4 a second */
      strat_log(nd, "dropped action %lld: decision %llx does not hold strategic "
                "(%llx does)", (long long)msg->action_id,
                (unsigned long long)msg->instance_id, (unsigned long long)before);
    return 0;
  }
  if (before != nd->decision.holder_id)
    strat_log(nd, "ACTION from decision %llx (%s %llx)", (unsigned long long)msg->instance_id,
              *took_over ? "silent:" : "first; before:", (unsigned long long)before);
  return 1;
}

void strategic_set_holder_silence(strategic_node_t *nd, int64_t silent_ns)
{
  nd->holder_silent_ns = silent_ns;
}

int strategic_on_action(strategic_node_t *nd, const firas_action_t *msg)
{
  int took_over;
  if (!action_bound(nd, msg, &took_over))
    return 0;
  if (!took_over && msg->action_id == nd->action_id)
    return 1; /* republished: already ours */
  if (!took_over && msg->action_id < nd->action_id) {
    strat_log(nd, "dropped action %lld: older than the current one",
              (long long)msg->action_id);
    return 1;
  }
  if (nd->running)
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                     FIRAS_ACTION_STATUS_T_REASON_SUPERSEDED,
                     "action %lld replaces it", (long long)msg->action_id);
  nd->action_id = msg->action_id;
  const int n = nd->sc->num_joints;
  double lower[FIRAS_MAX_JOINTS], upper[FIRAS_MAX_JOINTS];
  for (int j = 0; j < n; j++) {
    lower[j] = nd->sc->joints[j].lower;
    upper[j] = nd->sc->joints[j].upper;
  }
  firas_plan_op_t op;
  char why[STRAT_DETAIL_LEN];
  if (firas_action_to_op(msg, n, lower, upper, &op, why, sizeof why) !=
      FIRAS_OK) {
    nd->running = 1; /* so that it can end */
    nd->routed = 0;  /* and sends no task */
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                     FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION, "%s", why);
    return 1;
  }
  strat_action_start(nd, &op);
  return 1;
}

void strategic_on_state(strategic_node_t *nd,
                        const firas_arm_state_fixed_t *s)
{
  const int n = nd->sc->num_joints;
  if (s->num_joints != n || !firas_all_finite(s->q, n))
    return;
  int restarted;
  if (!firas_run_follow(&nd->run, s->run_id, firas_wall_ns(), FIRAS_PLANT_GONE_NS, &restarted))
    return; /* another plant's (a replayed log's) while ours is alive */
  if (restarted)
    nd->have_state = 0; /* a restarted plant: its time from where it is */
  if (nd->have_state && s->utime < nd->utime)
    return; /* older than what we have */
  memcpy(nd->q, s->q, n * sizeof *nd->q);
  nd->utime = s->utime;
  nd->tick = s->tick;
  nd->have_state = 1;
  nd->state_fresh = 1; /* the kinematics wait for the poll */
}

void strategic_on_exec_status(strategic_node_t *nd,
                              const firas_exec_status_t *msg)
{
  if (!of_our_run(nd, msg->run_id)) { /* a replayed log's, an old run's */
    nd->foreign++;
    return;
  }
  /* a controller the plant refuses (another holds the arm): not the one
   * that moves it, its status is no word on our task */
  if (msg->state == FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL)
    return;
  nd->exec_seen_ns = nd->now_ns; /* execution is alive */
  nd->task_holder = msg->task_holder_id;
  if (msg->task_holder_id != 0 && msg->task_holder_id != nd->instance_id) {
    if (nd->refused_since_ns < 0) /* execution takes another strategic's tasks */
      nd->refused_since_ns = nd->now_ns;
    return;
  }
  nd->refused_since_ns = -1;
  if (!nd->task_sent || msg->task_id != nd->task.task_id)
    return;
  nd->exec = *msg;
  int m = msg->num_objects;
  if (m < 0 || m > FIRAS_MAX_OBJECTS || m != nd->field.num_objects)
    m = 0; /* not the task we sent: no clearances */
  memcpy(nd->exec_clearance, msg->clearance, m * sizeof *msg->clearance);
  memcpy(nd->exec_closest, msg->closest_psp, m * sizeof *msg->closest_psp);
  nd->exec.num_objects = m;
  nd->exec.clearance = nd->exec_clearance;
  nd->exec.closest_psp = nd->exec_closest;
  nd->exec_fresh = 1;
  nd->task_seen = 1;
}

int strategic_world_valid(const strategic_node_t *nd, firas_status_t rc,
                          const firas_poses_msg_t *w)
{
  const firas_object_poses_t *p = &w->poses;
  if (rc != FIRAS_OK || p->num_objects != nd->sc->num_objects)
    return 0;
  for (int i = 0; i < p->num_objects; i++)
    if (!firas_all_finite(p->displacement[i], 3) || !firas_all_finite(p->velocity[i], 3))
      return 0;
  return 1;
}

int strategic_on_world(strategic_node_t *nd, firas_status_t rc,
                       const firas_poses_msg_t *w)
{
  const firas_object_poses_t *p = &w->poses;
  if (!strategic_world_valid(nd, rc, w) || (nd->have_world && w->tick < nd->world_tick))
    return 0;
  nd->have_world = 1;
  nd->world_tick = w->tick;
  if (strat_world_move(&nd->world, p, 2 * nd->opt.reselect_s)) {
    strat_log(nd, "world: an object appeared or disappeared (tick %lld)",
              (long long)w->tick);
    nd->next_select = 0; /* select again at the next poll */
  }
  return 1;
}

/* The task's field: the active objects (solid or with their voids) and the
 * PSPs of the active links; everything else as the scenario gives it. */
static void build_field(strategic_node_t *nd)
{
  const firas_scenario_t *sc = nd->sc;
  firas_field_t *f = &nd->field;
  *f = nd->full;
  f->num_objects = f->num_psps = 0;
  for (int i = 0; i < sc->num_objects; i++) {
    if (!nd->act.object[i])
      continue;
    nd->task_object[f->num_objects] = i;
    f->object_id[f->num_objects] = i; /* rest geometry: execution moves it by WORLD */
    firas_object_spec_t *o = &f->objects[f->num_objects++];
    *o = nd->full.objects[i];
    if (!nd->use_voids[i])
      o->num_voids = 0;
  }
  for (int k = 0; k < nd->full.num_psps; k++)
    if (nd->act.link[nd->full.psps[k].link]) {
      nd->task_psp[f->num_psps] = k;
      f->psps[f->num_psps++] = nd->full.psps[k];
    }
}

static void build_attitude(const firas_attitude_spec_t *a,
                           firas_exec_task_t *t)
{
  t->attitude = FIRAS_EXEC_TASK_T_ATTITUDE_NONE;
  if (a->kind == FIRAS_ATTITUDE_NONE)
    return;
  t->attitude = a->kind == FIRAS_ATTITUDE_AXIS
                    ? FIRAS_EXEC_TASK_T_ATTITUDE_AXIS
                    : FIRAS_EXEC_TASK_T_ATTITUDE_FRAME;
  memcpy(t->tool_axis, a->tool_axis, sizeof t->tool_axis);
  memcpy(t->attitude_direction, a->direction, sizeof t->attitude_direction);
  memcpy(t->attitude_rpy, a->rpy, sizeof t->attitude_rpy);
  t->attitude_gain = a->gain;
  /* about critical for a hand of ~0.01 kg.m^2; execution bounds it */
  t->attitude_damping = 0.2 * a->gain;
}

/* The next EXEC_TASK from the action's state. */
static void build_task(strategic_node_t *nd)
{
  const firas_scenario_t *sc = nd->sc;
  firas_exec_task_t *t = &nd->task;
  build_field(nd);
  memset(t, 0, sizeof *t);
  if (firas_task_from_field(&nd->field, sc->num_joints, &nd->storage, t) !=
      FIRAS_OK)
    strat_log(nd, "the field does not fit a task (a bug)");
  const strat_point_t *tg = strat_target(nd);
  t->utime = nd->utime;
  t->task_id = nd->next_task_id++;
  t->instance_id = nd->instance_id;
  t->run_id = nd->run.have ? nd->run.run_id : 0;
  strat_attractive_point(nd, t->goal);
  memcpy(t->kp, nd->kp, sizeof t->kp);
  t->xi1 = sc->control.xi1;
  t->xi2 = sc->control.xi2;
  /* the goal-aware repulsion round the op's goal itself, never round a
   * via, route or detour point (docs/goal_near_objects.md) */
  t->goal_radius = strat_aims_at_goal(nd) ? sc->control.goal_radius : 0;
  t->tolerance = tg ? tg->tolerance : nd->op.tolerance;
  t->rest_speed = nd->op.rest_speed;
  t->stall_time_s = sc->control.stall_time_s;
  build_attitude(&nd->op.attitude, t);
  if (tg && tg->has_q) {
    for (int j = 0; j < sc->num_joints; j++) {
      nd->task_kq[j] = nd->op.posture_gain;
      nd->task_q[j] = tg->q[j];
    }
    t->num_posture = sc->num_joints;
    t->posture_q = nd->task_q;
    t->posture_kq = nd->task_kq;
  }
  t->answers_tick = -1; /* strategic_lockstep_step stamps it */
  nd->task_sent = nd->task_new = 1;
  nd->task_seen = 0;
  nd->exec_fresh = 0;
  nd->task_dirty = 0;
}

void strat_select(strategic_node_t *nd, int force)
{
  if (!nd->have_state)
    return;
  if (!force && nd->utime < nd->next_select)
    return;
  nd->next_select = nd->utime + (int64_t)(nd->opt.reselect_s * 1e6);
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  strat_arm_capsules(nd->model, nd->data, nd->sc, caps);
  double route[STRAT_MAX_ROUTE][3];
  int nr = 0;
  for (int k = nd->route_i; k < nd->num_route; k++)
    memcpy(route[nr++], nd->route[k].x, sizeof route[0]);
  int was = nd->act.num_objects, was_l = nd->act.num_links;
  if (strat_active_update(&nd->world, nd->sc, caps, nd->tool,
                          (const double(*)[3])route, nr, nd->use_voids,
                          nd->opt.margin_m, nd->opt.full_field, &nd->act)) {
    strat_log(nd, "active set: %d objects, %d links' PSPs (was %d, %d)",
              nd->act.num_objects, nd->act.num_links, was, was_l);
    nd->task_dirty = 1;
    nd->status_dirty = 1;
  }
}

static void build_status(strategic_node_t *nd)
{
  firas_action_status_t *s = &nd->status;
  const int n = nd->sc->num_joints;
  const int ended = !nd->running && nd->action_id != 0;
  s->utime = ended ? nd->end_utime : nd->utime;
  s->tick = ended ? nd->end_tick : nd->tick;
  s->action_id = nd->action_id;
  s->state = nd->state;
  s->reason = nd->reason;
  s->detail = nd->detail;
  s->task_id = nd->task_sent ? nd->task.task_id : 0;
  memcpy(s->tool, nd->tool, sizeof s->tool);
  memcpy(s->target, nd->task.goal, sizeof s->target);
  s->distance = strat_goal_distance(nd);
  const strat_point_t *tg = strat_target(nd);
  s->stage = tg ? tg->stage : 0;
  s->num_stages = nd->num_stages > 0 ? nd->num_stages : 1;
  s->path_index = nd->route_i;
  s->num_active = 0;
  for (int i = 0; i < nd->sc->num_objects; i++)
    if (nd->act.object[i])
      nd->st_active[s->num_active++] = i;
  s->active = nd->st_active;
  s->num_active_psps = nd->task_sent ? nd->field.num_psps : 0;
  s->num_attempts = nd->num_attempts;
  s->attempts = nd->attempts;
  s->num_joints = n;
  memcpy(nd->st_q, nd->q, n * sizeof *nd->q);
  s->q = nd->st_q;
  s->num_holding = nd->num_holding;
  for (int i = 0; i < nd->num_holding; i++)
    nd->st_holding[i] = nd->holding[i];
  s->holding = nd->st_holding;
  s->run_id = nd->run.have ? nd->run.run_id : 0;
  s->instance_id = nd->instance_id;
  s->action_holder_id = nd->decision.holder_id;
  s->foreign_messages = nd->foreign;
  s->sync_tick = -1; /* strategic_lockstep_step stamps it */
}

static int publish_due(int64_t now, int64_t *last, int64_t period, int dirty)
{
  if (!dirty && now - *last < period)
    return 0;
  *last = now;
  return 1;
}

int strategic_poll(strategic_node_t *nd, int64_t now_ns, int stopping)
{
  nd->now_ns = now_ns;
  int send = 0;
  if (nd->state_fresh && firas_fk(nd->model, nd->data, nd->q) == FIRAS_OK)
    firas_tool(nd->model, nd->data, nd->tool, NULL);
  nd->state_fresh = 0;
  if (nd->running && stopping)
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                     FIRAS_ACTION_STATUS_T_REASON_INTERRUPTED,
                     "firas-strategic was stopped");
  if (nd->running && nd->have_state) {
    strat_action_step(nd);
    if (nd->running)
      strat_select(nd, nd->task_dirty || !nd->task_sent);
  }
  nd->exec_fresh = 0;
  /* tasks only for an action whose route is planned (not a bad one); one
   * that just ended still gets its last word (e.g. its normal gains back) */
  if (nd->have_state && nd->routed && (nd->task_dirty || !nd->task_sent)) {
    build_task(nd);
    nd->status_dirty = 1;
  }
  if (nd->task_sent &&
      publish_due(now_ns, &nd->task_pub_ns,
                  nd->task_seen ? REPUBLISH_NS : FIRST_REPUBLISH_NS,
                  nd->task_new)) {
    nd->task_new = 0;
    send |= STRATEGIC_SEND_TASK;
  }
  if (nd->action_id > 0 &&
      publish_due(now_ns, &nd->status_pub_ns,
                  (int64_t)(nd->opt.status_wall_s * 1e9), nd->status_dirty)) {
    build_status(nd);
    nd->status_dirty = 0;
    send |= STRATEGIC_SEND_STATUS;
  }
  return send;
}

int64_t strategic_instance_id(const strategic_node_t *nd)
{
  return nd->instance_id;
}

int strategic_lockstep_step(strategic_node_t *nd, const firas_exec_status_t *msg)
{
  const int n = nd->sc->num_joints;
  if (msg->num_joints == n && firas_all_finite(msg->q, n)) {
    memcpy(nd->q, msg->q, n * sizeof *nd->q);
    nd->utime = msg->utime;
    nd->tick = msg->tick;
    nd->have_state = 1;
    nd->state_fresh = 1;
  }
  strategic_on_exec_status(nd, msg);
  (void)strategic_poll(nd, msg->utime * 1000, 0); /* sim time, ns */
  build_status(nd);
  nd->status_dirty = nd->task_new = 0;
  nd->status.sync_tick = msg->tick;
  nd->task.answers_tick = msg->tick;
  return STRATEGIC_SEND_TASK | STRATEGIC_SEND_STATUS;
}

const firas_exec_task_t *strategic_task(const strategic_node_t *nd)
{
  return &nd->task;
}

const firas_action_status_t *strategic_status(const strategic_node_t *nd)
{
  return &nd->status;
}
