/* One action's logic (node.h): its route and stages, when it is done,
 * locked or failed, and the unlocking attempts. */
#include "node_internal.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

/* FAULT this long (sim) ends the action: a brake, not a hiccup. */
#define FAULT_HOLD_S 0.5
/* A lock this much nearer the goal than the last is a new one (new plans). */
#define NEW_LOCK_M 0.02
/* An attempt that brought the tool this much nearer the goal freed it. */
#define FREED_M 0.02
/* An attempt's time: this, plus its route at this speed (m/s). */
#define ATTEMPT_BASE_S 2.0
#define ATTEMPT_SPEED 0.15
/* The attractive point moves on when this far from the task's (m). */
#define CARROT_STEP_M 0.02
/* Staging points stand this far beyond the influence, m. */
#define STAGE_GAP_M 0.02

static double dist3(const double a[3], const double b[3])
{
  double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

const strat_point_t *strat_target(const strategic_node_t *nd)
{
  return nd->route_i < nd->num_route ? &nd->route[nd->route_i] : NULL;
}

static int at_last(const strategic_node_t *nd)
{
  return nd->route_i >= nd->num_route - 1;
}

void strat_attractive_point(const strategic_node_t *nd, double x[3])
{
  const strat_point_t *tg = strat_target(nd);
  if (!tg) {
    memcpy(x, nd->op.goal, 3 * sizeof *x);
    return;
  }
  double u[3], len = dist3(tg->x, nd->seg_from);
  if (!tg->segment || !(len > 1e-9)) {
    memcpy(x, tg->x, 3 * sizeof *x);
    return;
  }
  double s = 0;
  for (int k = 0; k < 3; k++) {
    u[k] = (tg->x[k] - nd->seg_from[k]) / len;
    s += (nd->tool[k] - nd->seg_from[k]) * u[k];
  }
  s = fmin(len, fmax(0, s) + nd->opt.lookahead_m);
  for (int k = 0; k < 3; k++)
    x[k] = nd->seg_from[k] + s * u[k];
}

int strat_aims_at_goal(const strategic_node_t *nd)
{
  double x[3];
  strat_attractive_point(nd, x);
  return dist3(x, nd->op.goal) <= 1e-9;
}

double strat_goal_distance(const strategic_node_t *nd)
{
  return nd->have_state ? dist3(nd->tool, nd->op.goal) : NAN;
}

/* What remains of the route from the tool, m: the lock detector's measure. */
static double remaining(const strategic_node_t *nd)
{
  const strat_point_t *tg = strat_target(nd);
  if (!tg)
    return strat_goal_distance(nd);
  double r = dist3(nd->tool, tg->x);
  for (int k = nd->route_i + 1; k < nd->num_route; k++)
    r += dist3(nd->route[k - 1].x, nd->route[k].x);
  return r;
}

static void reset_progress(strategic_node_t *nd)
{
  nd->best = INFINITY;
  nd->best_utime = nd->utime;
}

static void add_point(strategic_node_t *nd, const double x[3], double tol,
                      int segment, int stage)
{
  if (nd->num_route >= STRAT_MAX_ROUTE)
    return;
  strat_point_t *p = &nd->route[nd->num_route++];
  memset(p, 0, sizeof *p);
  memcpy(p->x, x, sizeof p->x);
  p->tolerance = tol;
  p->segment = segment;
  p->stage = stage;
}

/* ------------------------------------------------------------------ */
/* Staging for objects with voids (theta = theta_p - sum theta_v). */

/* 1 when a PSP centre or the tool is inside a void of object i. */
static int arm_in_void(const strategic_node_t *nd, int i, int *which)
{
  *which = strat_void_containing(&nd->world, i, nd->tool);
  for (int k = 0; *which < 0 && k < nd->full.num_psps; k++) {
    double p[3];
    const firas_psp_spec_t *s = &nd->full.psps[k];
    firas_point_position(nd->model, nd->data, s->link, s->point, p);
    *which = strat_void_containing(&nd->world, i, p);
  }
  return *which >= 0;
}

/* Points in front of (out) and just inside (in) void j's opening. */
static void opening_points(const strategic_node_t *nd, int i, int j,
                           double out[3], double in[3])
{
  const strat_opening_t *o = &nd->world.opening[i][j];
  double gap = nd->sc->objects[i].influence +
               nd->sc->joints[nd->sc->num_joints - 1].radius + STAGE_GAP_M;
  for (int k = 0; k < 3; k++) {
    out[k] = o->centre[k] + gap * o->normal[k];
    in[k] = o->centre[k] - 0.5 * o->depth * o->normal[k];
  }
}

/* Stages in front of the route for object i; 0, or -1 for a closed void. */
static int stage_object(strategic_node_t *nd, int i, strat_point_t *rest,
                        int nrest)
{
  int in_j, goal_j = strat_void_containing(&nd->world, i, nd->op.goal);
  int arm_in = arm_in_void(nd, i, &in_j);
  nd->use_voids[i] = arm_in || goal_j >= 0;
  if (arm_in == (goal_j >= 0))
    return 0; /* stays outside, or inside: one stage */
  int j = arm_in ? in_j : goal_j;
  if (!nd->world.opening[i][j].found)
    return -1;
  double out[3], in[3];
  opening_points(nd, i, j, out, in);
  double tol = nd->opt.detour_tolerance_m;
  nd->num_route = 0;
  if (!arm_in) {
    nd->use_voids[i] = 0; /* theta_p whole until the arm is at the door */
    add_point(nd, out, tol, 0, 1);
    add_point(nd, in, tol, 0, 2);
  } else {
    add_point(nd, in, tol, 0, 1);
    add_point(nd, out, tol, 0, 2);
  }
  for (int k = 0; k < nrest && nd->num_route < STRAT_MAX_ROUTE; k++) {
    nd->route[nd->num_route] = rest[k];
    nd->route[nd->num_route++].stage = 3;
  }
  nd->num_stages = 3;
  nd->staged = i;
  strat_log(nd, "object %d \"%s\": the action %s its void: 3 stages "
            "(%s the opening, through it, %s)", i, nd->sc->objects[i].name,
            arm_in ? "leaves" : "enters", arm_in ? "inside" : "in front of",
            arm_in ? "beyond" : "inside");
  return 0;
}

static int plan_stages(strategic_node_t *nd)
{
  nd->num_stages = 1;
  nd->staged = -1;
  for (int i = 0; i < nd->sc->num_objects; i++) {
    nd->use_voids[i] = nd->sc->objects[i].num_voids > 0;
    if (nd->opt.full_field || nd->sc->objects[i].num_voids == 0 ||
        nd->staged >= 0)
      continue;
    strat_point_t rest[STRAT_MAX_ROUTE];
    int nrest = nd->num_route;
    memcpy(rest, nd->route, nrest * sizeof *rest);
    if (stage_object(nd, i, rest, nrest) < 0) {
      strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                       FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION,
                       "the goal is inside a closed void of object \"%s\"",
                       nd->sc->objects[i].name);
      return -1;
    }
  }
  return 0;
}

/* 0 when the arm can hold the action's attitude where it is (the same
 * check as execution's, model.h), else the action ends BAD_ACTION. */
static int attitude_holds(strategic_node_t *nd)
{
  const firas_attitude_spec_t *a = &nd->op.attitude;
  if (a->kind == FIRAS_ATTITUDE_NONE)
    return 1;
  firas_attitude_rank_t r;
  char why[STRAT_DETAIL_LEN];
  if (firas_attitude_check(nd->model, nd->data, a->kind, a->tool_axis,
                           a->direction, &r, why, sizeof why) == FIRAS_OK &&
      r.holds)
    return 1;
  strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                   FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION, "%s", why);
  return 0;
}

/* The route: via-points, then PATH's points or the goal; then stages. */
static void plan_route(strategic_node_t *nd)
{
  const firas_plan_op_t *op = &nd->op;
  nd->planned = 1;
  if (!attitude_holds(nd))
    return;
  nd->num_route = nd->route_i = 0;
  for (int k = 0; k < op->num_via; k++) {
    add_point(nd, op->via[k].point, nd->opt.via_tolerance_m, 1, 0);
    strat_point_t *p = &nd->route[nd->num_route - 1];
    p->has_q = op->via[k].has_q;
    memcpy(p->q, op->via[k].q, sizeof p->q);
  }
  if (op->op == FIRAS_OP_PATH)
    for (int k = 0; k < op->num_path; k++)
      add_point(nd, op->path[k],
                k == op->num_path - 1 ? op->tolerance : op->path_tolerance[k],
                1, 0);
  else
    add_point(nd, op->goal, op->tolerance, op->num_via > 0, 0);
  memcpy(nd->seg_from, nd->tool, sizeof nd->seg_from);
  if (plan_stages(nd) == 0) {
    nd->routed = 1;
    strat_log(nd, "route: %d points, %d stage(s)", nd->num_route,
              nd->num_stages);
  }
}

void strat_action_start(strategic_node_t *nd, const firas_plan_op_t *op)
{
  nd->op = *op;
  nd->running = 1;
  nd->refused_since_ns = -1; /* a fresh refusal clock per action */
  nd->planned = nd->routed = 0;
  nd->state = FIRAS_ACTION_STATUS_T_STATE_RUNNING;
  nd->reason = FIRAS_ACTION_STATUS_T_REASON_NONE;
  snprintf(nd->detail, sizeof nd->detail, "started");
  nd->start_utime = -1;
  nd->exec_seen_ns = nd->now_ns; /* execution's silence counts from now */
  nd->fault_since = nd->hold_since = -1;
  nd->attitude_settled = 0;
  memcpy(nd->kp, nd->sc->control.kp, sizeof nd->kp);
  nd->num_plans = nd->next_plan = nd->attempting = 0;
  nd->num_attempts = nd->num_holding = 0;
  nd->unlock_used_s = 0;
  nd->last_lock_distance = INFINITY;
  nd->num_route = nd->route_i = 0;
  reset_progress(nd);
  nd->task_dirty = nd->status_dirty = 1;
  strat_log(nd, "started: op %d, goal [%.3f %.3f %.3f], tolerance %.4g m",
            (int)op->op, op->goal[0], op->goal[1], op->goal[2],
            op->tolerance);
}

/* ------------------------------------------------------------------ */
/* The end of an action, and the lock's data. */

/* Objects of the task whose influence holds the arm (else the nearest
 * within twice its influence). */
static void find_holding(strategic_node_t *nd)
{
  nd->num_holding = 0;
  int best = -1;
  double best_c = INFINITY;
  for (int k = 0; k < nd->exec.num_objects; k++) {
    int i = nd->task_object[k];
    double c = nd->exec_clearance[k], infl = nd->sc->objects[i].influence;
    if (c < infl)
      nd->holding[nd->num_holding++] = i;
    if (c < 2 * infl && c < best_c) {
      best_c = c;
      best = k;
    }
  }
  if (nd->num_holding == 0 && best >= 0)
    nd->holding[nd->num_holding++] = nd->task_object[best];
}

static void end_attempt(strategic_node_t *nd, int outcome);

void strat_action_end(strategic_node_t *nd, int state, int reason,
                      const char *fmt, ...)
{
  if (!nd->running)
    return;
  if (nd->attempting)
    end_attempt(nd, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_ABORTED);
  nd->running = 0;
  const int on_status = nd->task_sent && nd->exec.task_id == nd->task.task_id &&
                        nd->exec.utime > 0;
  nd->end_utime = on_status ? nd->exec.utime : nd->utime;
  nd->end_tick = on_status ? nd->exec.tick : nd->tick;
  nd->state = state;
  nd->reason = reason;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(nd->detail, sizeof nd->detail, fmt, ap);
  va_end(ap);
  if (state == FIRAS_ACTION_STATUS_T_STATE_LOCKED)
    find_holding(nd);
  nd->status_dirty = 1;
  strat_log(nd, "%s %s: %s", firas_action_state_name(state),
            firas_action_reason_name(reason), nd->detail);
}

/* ------------------------------------------------------------------ */
/* Unlocking. */

/* The model's reach bound from the first joint, plus that joint's own
 * offset (the lock measures from link 0's origin). */
static double arm_reach(const firas_scenario_t *sc)
{
  double first[3], r = 0;
  (void)firas_arm_reach(sc, first, &r); /* the scenario has a joint */
  const double *o = sc->joints[0].origin.xyz;
  return r + sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
}

/* The lock as unlock.h sees it, from the last status of our task. */
static void describe_lock(strategic_node_t *nd, strat_lock_t *lk)
{
  memset(lk, 0, sizeof *lk);
  memcpy(lk->tool, nd->tool, sizeof lk->tool);
  memcpy(lk->goal, nd->op.goal, sizeof lk->goal);
  find_holding(nd);
  lk->object = -1;
  int n = nd->sc->num_joints;
  lk->tool_radius = nd->sc->joints[n - 1].radius;
  for (int k = 0; k < nd->exec.num_objects && lk->object < 0; k++) {
    int i = nd->task_object[k];
    if (nd->num_holding == 0 || i != nd->holding[0])
      continue;
    lk->object = i;
    int psp = nd->exec_closest[k];
    if (psp >= 0 && psp < nd->field.num_psps) {
      const firas_psp_spec_t *s = &nd->full.psps[nd->task_psp[psp]];
      double p[3];
      firas_point_position(nd->model, nd->data, s->link, s->point, p);
      const firas_object_t *o = nd->use_voids[i] ? &nd->world.with_voids[i]
                                                 : &nd->world.solid[i];
      firas_object_distance(o, p, lk->normal);
    }
    lk->clearance = nd->sc->objects[i].influence + lk->tool_radius + STAGE_GAP_M;
    /* a gap the tool with its influence cannot pass joins two objects */
    strat_cluster_box(&nd->world, i, 2 * lk->clearance, lk->lo, lk->hi);
  }
  firas_tool_plane(nd->model, nd->data, &lk->planar, lk->plane_normal);
  static const double origin[3] = {0, 0, 0};
  firas_point_position(nd->model, nd->data, 0, origin, lk->base);
  lk->reach = 0.95 * arm_reach(nd->sc);
}

static void end_attempt(strategic_node_t *nd, int outcome)
{
  firas_unlock_attempt_t *a = &nd->attempts[nd->num_attempts - 1];
  double d = strat_goal_distance(nd);
  if (outcome != FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_ABORTED &&
      d < a->distance_before - FREED_M)
    outcome = FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED;
  a->end_utime = nd->utime;
  a->distance_after = d;
  a->outcome = outcome;
  nd->unlock_used_s += (a->end_utime - a->start_utime) * 1e-6;
  nd->attempting = 0;
  memcpy(nd->kp, nd->sc->control.kp, sizeof nd->kp);
  if (a->kind == FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT &&
      outcome != FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED) {
    memcpy(nd->route, nd->saved_route, nd->saved_num_route * sizeof *nd->route);
    nd->num_route = nd->saved_num_route;
    nd->route_i = nd->saved_route_i;
    memcpy(nd->seg_from, nd->tool, sizeof nd->seg_from);
  }
  strat_log(nd, "unlocking attempt %d %s: %.4g -> %.4g m from the goal",
            nd->num_attempts, firas_unlock_outcome_name(outcome),
            a->distance_before, d);
  if (nd->running)
    nd->state = FIRAS_ACTION_STATUS_T_STATE_RUNNING;
  reset_progress(nd);
  nd->task_dirty = nd->status_dirty = 1;
}

static double plan_time(const strategic_node_t *nd, const strat_plan_t *p)
{
  double len = 0;
  const double *from = nd->tool;
  for (int k = 0; k < p->num_points; k++) {
    len += dist3(from, p->points[k]);
    from = p->points[k];
  }
  len += dist3(from, nd->op.goal);
  double left = nd->op.unlock_time_s - nd->unlock_used_s;
  return fmin(left, ATTEMPT_BASE_S + len / ATTEMPT_SPEED);
}

static void start_attempt(strategic_node_t *nd, const strat_plan_t *p)
{
  firas_unlock_attempt_t *a = &nd->attempts[nd->num_attempts++];
  memset(a, 0, sizeof *a);
  a->kind = p->kind;
  a->task_id = nd->next_task_id;
  a->start_utime = nd->utime;
  memcpy(a->kp, p->kp, sizeof a->kp);
  memcpy(a->point, p->num_points ? p->points[0] : nd->op.goal, sizeof a->point);
  a->object = p->object;
  a->distance_before = a->distance_after = strat_goal_distance(nd);
  a->outcome = FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_RUNNING;
  nd->attempting = 1;
  nd->attempt_deadline = nd->utime + (int64_t)(plan_time(nd, p) * 1e6);
  memcpy(nd->kp, p->kp, sizeof nd->kp);
  if (p->num_points > 0) {
    memcpy(nd->saved_route, nd->route, nd->num_route * sizeof *nd->route);
    nd->saved_num_route = nd->num_route;
    nd->saved_route_i = nd->route_i;
    nd->num_route = 0;
    for (int k = 0; k < p->num_points; k++)
      add_point(nd, p->points[k], nd->opt.detour_tolerance_m, 0, 0);
    for (int k = nd->saved_route_i; k < nd->saved_num_route &&
                                    nd->num_route < STRAT_MAX_ROUTE; k++)
      nd->route[nd->num_route++] = nd->saved_route[k];
    nd->route_i = 0;
    nd->detour_left = p->num_points;
    memcpy(nd->seg_from, nd->tool, sizeof nd->seg_from);
  }
  nd->state = FIRAS_ACTION_STATUS_T_STATE_UNLOCKING;
  snprintf(nd->detail, sizeof nd->detail, "unlocking attempt %d: %s",
           nd->num_attempts, firas_unlock_kind_name(p->kind));
  strat_log(nd, "%s (kp [%g %g %g], %d points, object %d, %.1f s)",
            nd->detail, p->kp[0], p->kp[1], p->kp[2], p->num_points,
            p->object, plan_time(nd, p));
  reset_progress(nd);
  nd->task_dirty = nd->status_dirty = 1;
}

/* The next attempt, or LOCKED when none is left. */
static void try_next(strategic_node_t *nd)
{
  int budget = nd->op.unlock_attempts;
  if (budget > STRAT_MAX_ATTEMPTS)
    budget = STRAT_MAX_ATTEMPTS;
  const char *why = !nd->opt.unlock ? "unlocking is off"
                    : nd->num_attempts >= budget ? "no attempt left"
                    : nd->unlock_used_s >= nd->op.unlock_time_s
                        ? "no unlocking time left"
                    : nd->next_plan >= nd->num_plans ? "nothing left to try"
                                                     : NULL;
  if (why) {
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_LOCKED,
                     FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED,
                     "stalled %.4g m from the goal after %d unlocking "
                     "attempt(s) (%s)", strat_goal_distance(nd),
                     nd->num_attempts, why);
    return;
  }
  start_attempt(nd, &nd->plans[nd->next_plan++]);
}

/* A lock (or an attempt that ended without freeing the arm): new plans if
 * it is a new lock, then the next attempt. */
static void on_lock(strategic_node_t *nd, const char *how)
{
  double d = strat_goal_distance(nd);
  strat_log(nd, "lock (%s) %.4g m from the goal", how, d);
  if (nd->attempting)
    end_attempt(nd, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_STALLED);
  if (nd->opt.unlock && d < nd->last_lock_distance - NEW_LOCK_M) {
    strat_lock_t lk;
    describe_lock(nd, &lk);
    int gains = 0; /* gain weightings so far: at most two per action */
    for (int k = 0; k < nd->num_attempts; k++)
      gains += nd->attempts[k].kind == FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING;
    nd->num_plans = strat_unlock_plans(&nd->world, &lk, nd->sc->control.kp,
                                       gains < 2 ? 2 - gains : 0, nd->plans,
                                       STRAT_MAX_PLANS);
    nd->next_plan = 0;
    nd->last_lock_distance = d;
    strat_log(nd, "held by object %d: %d plan(s) to try", lk.object,
              nd->num_plans);
  }
  try_next(nd);
}

/* ------------------------------------------------------------------ */
/* Each poll. */

/* Passes route points the tool has reached; stages and detours follow. */
static void advance_route(strategic_node_t *nd)
{
  const strat_point_t *tg;
  while (!at_last(nd) && (tg = strat_target(nd)) &&
         dist3(nd->tool, tg->x) <= tg->tolerance) {
    memcpy(nd->seg_from, tg->x, sizeof nd->seg_from);
    nd->route_i++;
    nd->task_dirty = nd->status_dirty = 1;
    const strat_point_t *next = strat_target(nd);
    if (nd->staged >= 0 && next->stage >= 2 && !nd->use_voids[nd->staged]) {
      nd->use_voids[nd->staged] = 1;
      strat_log(nd, "stage %d: object %d with its voids", next->stage,
                nd->staged);
    }
    if (nd->attempting && nd->detour_left > 0 && --nd->detour_left == 0)
      end_attempt(nd, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED);
  }
  /* the attractive point moves on by steps, and ends exactly on the point */
  double x[3];
  strat_attractive_point(nd, x);
  tg = strat_target(nd);
  double moved = dist3(x, nd->task.goal);
  if (nd->task_sent && (moved > CARROT_STEP_M ||
                        (moved > 0 && tg && dist3(x, tg->x) == 0)))
    nd->task_dirty = 1;
}

/* 1 when the action ended on a status of our task. */
static int judge_status(strategic_node_t *nd)
{
  const firas_exec_status_t *s = &nd->exec;
  if (s->state == FIRAS_EXEC_STATUS_T_FAULT) {
    if (nd->fault_since < 0)
      nd->fault_since = s->utime;
    if (s->utime - nd->fault_since >= (int64_t)(FAULT_HOLD_S * 1e6)) {
      strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                       FIRAS_ACTION_STATUS_T_REASON_PLANT_FAULT,
                       "execution reports a plant fault for %.1f s",
                       FAULT_HOLD_S);
      return 1;
    }
  } else
    nd->fault_since = -1;
  const firas_attitude_spec_t *att = &nd->op.attitude;
  if (att->kind != FIRAS_ATTITUDE_NONE) {
    if (s->attitude_error <= att->angle)
      nd->attitude_settled = 1;
    else if (nd->attitude_settled) {
      strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                       FIRAS_ACTION_STATUS_T_REASON_ATTITUDE_LOST,
                       "attitude error %.3g rad, allowed %.3g rad",
                       s->attitude_error, att->angle);
      return 1;
    }
  }
  return 0;
}

/* The goal reached (HOLD: held long enough): 1 when the action is done. */
static int judge_goal(strategic_node_t *nd)
{
  const firas_exec_status_t *s = &nd->exec;
  int reached = at_last(nd) && s->state == FIRAS_EXEC_STATUS_T_REACHED &&
                dist3(nd->task.goal, nd->op.goal) == 0;
  if (!reached) {
    nd->hold_since = -1;
    return 0;
  }
  if (nd->attempting)
    end_attempt(nd, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED);
  if (nd->op.op == FIRAS_OP_HOLD) {
    if (nd->hold_since < 0)
      nd->hold_since = s->utime;
    if (s->utime - nd->hold_since < (int64_t)(nd->op.hold_s * 1e6))
      return 0;
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_DONE,
                     FIRAS_ACTION_STATUS_T_REASON_HELD,
                     "held %.4g m from the goal for %.3g s", s->distance,
                     nd->op.hold_s);
    return 1;
  }
  strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_DONE,
                   FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED,
                   "reached %.4g m from the goal", s->distance);
  return 1;
}

/* 1 in the final approach under the goal-aware repulsion: the task has it
 * and the tool is within its radius of the goal. There a link that must
 * slide off an object near the goal makes the arm creep (the repulsion that
 * drives the sliding is scaled down too, docs/goal_near_objects.md): slow,
 * but not a lock while it progresses. */
static int creeping_allowed(const strategic_node_t *nd)
{
  return nd->task_sent && nd->task.goal_radius > 0 &&
         strat_goal_distance(nd) < nd->task.goal_radius;
}

/* A lock: STALLED (but in the goal-aware final approach), or no progress
 * along the route for lock_window_s (but within the goal's tolerance: a
 * hold longer than the window was a lock). */
static void detect_lock(strategic_node_t *nd)
{
  if (nd->exec.state == FIRAS_EXEC_STATUS_T_STALLED && !creeping_allowed(nd)) {
    on_lock(nd, "execution STALLED");
    return;
  }
  double r = remaining(nd);
  double tol = strat_target(nd) ? strat_target(nd)->tolerance : 0;
  if (r <= tol) { /* at the goal (a hold keeps it there): not a lock */
    nd->best = r;
    nd->best_utime = nd->utime;
    return;
  }
  double step = fmin(nd->opt.lock_progress_m, 0.1 * fmax(0, nd->best - tol));
  if (r < nd->best - step || nd->best == INFINITY) {
    nd->best = r;
    nd->best_utime = nd->utime;
  } else if (nd->utime - nd->best_utime >
             (int64_t)(nd->opt.lock_window_s * 1e6))
    on_lock(nd, "no progress");
}

void strat_action_step(strategic_node_t *nd)
{
  if (!nd->planned) {
    plan_route(nd);
    if (!nd->running)
      return;
  }
  if (nd->start_utime < 0)
    nd->start_utime = nd->utime;
  if (nd->utime - nd->start_utime > (int64_t)(nd->op.timeout_s * 1e6)) {
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                     FIRAS_ACTION_STATUS_T_REASON_TIMEOUT,
                     "not done after %.3g s of sim time, %.4g m from the goal",
                     nd->op.timeout_s, strat_goal_distance(nd));
    return;
  }
  if (nd->task_sent &&
      nd->now_ns - nd->exec_seen_ns > (int64_t)(nd->opt.silent_wall_s * 1e9)) {
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                     FIRAS_ACTION_STATUS_T_REASON_EXECUTION_SILENT,
                     "no EXEC_STATUS for %.3g s of wall time (is "
                     "firas-execution running?)", nd->opt.silent_wall_s);
    return;
  }
  if (nd->refused_since_ns >= 0 && nd->now_ns - nd->refused_since_ns > STRAT_REFUSED_NS) {
    strat_action_end(nd, FIRAS_ACTION_STATUS_T_STATE_FAILED,
                     FIRAS_ACTION_STATUS_T_REASON_NOT_IN_CONTROL,
                     "not in control: execution takes strategic %llx's tasks, not ours "
                     "(%llx), for %.3g s of wall time", (unsigned long long)nd->task_holder,
                     (unsigned long long)nd->instance_id, STRAT_REFUSED_NS * 1e-9);
    return;
  }
  advance_route(nd);
  if (nd->attempting && nd->utime > nd->attempt_deadline) {
    end_attempt(nd, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_TIMEOUT);
    if (nd->attempts[nd->num_attempts - 1].outcome !=
        FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED)
      on_lock(nd, "attempt timed out");
    return;
  }
  if (!nd->exec_fresh)
    return;
  if (judge_status(nd) || judge_goal(nd))
    return;
  detect_lock(nd);
}
