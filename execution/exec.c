#include "exec.h"

#include <math.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/task.h"
#include "firas/task_control.h"
#include "firas_arm_state_t.h"

#define US_PER_S 1e6

struct exec_node {
  const firas_model_t *model;
  firas_data_t *data; /* the attitude check's kinematics (the tick's thread) */
  firas_control_t *ctl;
  int n;
  int status_every;
  FILE *log;

  /* ARM_STATE freshness, and the last state's q (the attitude check's) */
  int have_state;
  int64_t last_tick, last_utime;
  double last_q[FIRAS_MAX_JOINTS];
  /* the binding (exec.h): our instance id, the plant we follow */
  int64_t instance_id;
  firas_run_follow_t run;
  /* the strategic instance whose EXEC_TASKs are taken (exec.h) */
  firas_holder_t holder;
  int64_t holder_silent_ns;
  firas_drop_log_t foreign; /* tasks of another run or instance */
  int have_answer; /* cmd answers the last state (cmd.tick) */

  /* task: current, and the one that replaces it at the next state; each
   * with what the control law is given (its attitude and posture) */
  int have_task, have_pending;
  firas_exec_task_t task, pending;
  firas_control_task_t ctask, pending_ctask;
  int64_t latest_task_id; /* highest id accepted (current or pending) */
  /* highest id admitted before any state: its attitude is judged at the
   * first state instead (exec.h) */
  int64_t unchecked_upto;

  /* status state machine (sim time, us) */
  int8_t state;
  int64_t task_start_utime;
  int64_t slow_since_utime; /* speed below rest_speed since then */

  int64_t states_seen;
  int control_failures;

  firas_drop_log_t drops; /* the shared rate-limited drop log */

  firas_control_info_t info;
  double tau[FIRAS_MAX_JOINTS];
  firas_arm_command_t cmd;
  firas_exec_status_t status;

  /* the field built from a task (handed to the control law) */
  firas_field_t field;
  /* set-up off the tick (exec.h): the highest task_id admitted (>=
   * latest_task_id; the bus's thread); the preparer's result (header, why,
   * status), owned by the preparer while prep_state is PREP_FREE and by
   * the collector once it is PREP_DONE */
  int64_t admitted_task_id;
  firas_exec_task_t prep_task;
  firas_control_task_t prep_ctask;
  firas_status_t prep_status;
  char prep_why[200];
  atomic_int prep_state;
  /* field figures since the previous status (see exec.h) */
  double acc_clearance[FIRAS_MAX_OBJECTS];
  int32_t acc_psp[FIRAS_MAX_OBJECTS];
  int acc_penetration, acc_speed_bounded;
  double acc_margin;
  /* the evolving world: the last WORLD taken (exec_on_world), how far its
   * observation may be extrapolated, and what the last tick applied */
  int have_world, follow_world;
  /* lockstep's wait for WORLD (exec_hold): the state held */
  int holding;
  exec_arm_state_t held;
  firas_status_t held_rc;
  double world_ahead_max_s;
  firas_poses_msg_t world;
  int64_t applied_version, applied_tick;
  /* what the status's arrays point to */
  double st_clearance[FIRAS_MAX_OBJECTS];
  double st_q[FIRAS_MAX_JOINTS];
  int sync_every; /* upper lockstep: a sync status every this many ticks (0: none) */
  int32_t st_psp[FIRAS_MAX_OBJECTS];
};

static void reset_acc(exec_node_t *nd)
{
  for (int i = 0; i < FIRAS_MAX_OBJECTS; i++) {
    nd->acc_clearance[i] = FIRAS_CONTROL_FAR;
    nd->acc_psp[i] = -1;
  }
  nd->acc_penetration = nd->acc_speed_bounded = 0;
  nd->acc_margin = FIRAS_CONTROL_FAR;
}

firas_status_t exec_node_create(const firas_model_t *model,
                                const firas_control_options_t *copt,
                                int status_every, FILE *log, exec_node_t **out)
{
  if (out)
    *out = NULL;
  if (!model || !out || status_every < 1)
    return FIRAS_ERR_INVALID_ARG;
  exec_node_t *nd = calloc(1, sizeof *nd);
  if (!nd)
    return FIRAS_ERR_NOMEM;
  firas_control_options_t o = copt ? *copt : firas_control_options_default();
  o.log = log;
  firas_status_t st = firas_random_id(&nd->instance_id);
  if (st == FIRAS_OK)
    st = firas_control_create(model, &o, &nd->ctl);
  if (st == FIRAS_OK)
    st = firas_data_create(model, &nd->data);
  if (st != FIRAS_OK) {
    firas_control_destroy(nd->ctl);
    free(nd);
    return st;
  }
  nd->model = model;
  nd->follow_world = 1;
  nd->world_ahead_max_s = EXEC_WORLD_AHEAD_MAX_S;
  nd->n = firas_model_num_joints(model);
  nd->status_every = status_every;
  nd->log = log;
  nd->drops = (firas_drop_log_t){.program = "firas-execution", .log = log};
  nd->foreign = (firas_drop_log_t){.program = "firas-execution", .log = log};
  nd->holder_silent_ns = FIRAS_HOLDER_SILENT_NS;
  nd->status.instance_id = nd->instance_id;
  nd->state = FIRAS_EXEC_STATUS_T_IDLE;
  nd->info.damping_scale_min = 1.0;
  nd->info.stiffness_scale = 1.0;
  nd->info.damping_joint = -1;
  nd->cmd.tau = nd->tau;
  nd->status.damping_scale_min = 1.0;
  nd->status.clearance = nd->st_clearance;
  nd->status.q = nd->st_q;
  nd->status.closest_psp = nd->st_psp;
  nd->status.min_limit_margin = FIRAS_CONTROL_FAR;
  reset_acc(nd);
  *out = nd;
  return FIRAS_OK;
}

void exec_node_destroy(exec_node_t *node)
{
  if (!node)
    return;
  firas_control_destroy(node->ctl);
  firas_data_destroy(node->data);
  free(node);
}

/* One clear line per bad message, at most one a second; the rest summed
 * (firas_drop, the one rule of every process). */
#define drop(nd, ...)                                                        \
  (firas_drop(&(nd)->drops, __VA_ARGS__),                                    \
   (nd)->status.messages_dropped = (nd)->drops.dropped)

void exec_on_bad_message(exec_node_t *nd, const char *channel, const char *why)
{
  drop(nd, "%s: %s", channel, why);
}

enum { PREP_FREE = 0, PREP_DONE = 1 };

static void drop_task(exec_node_t *nd, int64_t id, const char *why)
{
  if (id > 0)
    drop(nd, "EXEC_TASK %lld: %s", (long long)id, why);
  else
    drop(nd, "EXEC_TASK: %s", why);
}

/* 1 when the arm can hold t's attitude at q (or t has none), else 0 with
 * the reason in why (firas_attitude_check, model.h). */
static int attitude_holds(exec_node_t *nd, const firas_exec_task_t *t,
                          const double *q, char *why, size_t len)
{
  if (t->attitude == FIRAS_EXEC_TASK_T_ATTITUDE_NONE)
    return 1;
  firas_attitude_rank_t r = {0};
  firas_status_t st = firas_fk(nd->model, nd->data, q);
  if (st == FIRAS_OK)
    st = firas_attitude_check(nd->model, nd->data, (firas_attitude_kind_t)t->attitude,
                              t->tool_axis, t->attitude_direction, &r, why, len);
  if (st != FIRAS_OK)
    snprintf(why, len, "attitude not judged at the arm's q (%s)", firas_strerror(st));
  return st == FIRAS_OK && r.holds;
}

/* 1 when t is of the run followed and of the strategic instance holding
 * execution (exec.h); else counted in foreign_messages, logged, 0. A new
 * holder's task ids start over. */
static int task_bound(exec_node_t *nd, const firas_exec_task_t *t)
{
  if (t->run_id != 0 && nd->run.have && t->run_id != nd->run.run_id) {
    firas_drop(&nd->foreign, "EXEC_TASK %lld: run id %llx, not the live plant's %llx",
               (long long)t->task_id, (unsigned long long)t->run_id,
               (unsigned long long)nd->run.run_id);
    nd->status.foreign_messages = nd->foreign.dropped;
    return 0;
  }
  const int64_t before = nd->holder.holder_id;
  int took_over;
  if (!firas_holder_take(&nd->holder, t->instance_id, firas_wall_ns(), nd->holder_silent_ns,
                         &took_over)) {
    firas_drop(&nd->foreign, "EXEC_TASK %lld: strategic %llx does not hold execution "
               "(%llx does)", (long long)t->task_id, (unsigned long long)t->instance_id,
               (unsigned long long)before);
    nd->status.foreign_messages = nd->foreign.dropped;
    return 0;
  }
  if (before != nd->holder.holder_id) {
    if (nd->log)
      fprintf(nd->log, "firas-execution: EXEC_TASK from strategic %llx (%s %llx)\n",
              (unsigned long long)t->instance_id, took_over ? "silent:" : "first; before:",
              (unsigned long long)before);
    nd->admitted_task_id = nd->latest_task_id = nd->unchecked_upto = 0;
  }
  nd->status.task_holder_id = nd->holder.holder_id;
  return 1;
}

void exec_set_holder_silence(exec_node_t *nd, int64_t silent_ns)
{
  nd->holder_silent_ns = silent_ns;
}

exec_task_result_t exec_task_admit(exec_node_t *nd, const firas_exec_task_t *t)
{
  if (!task_bound(nd, t))
    return EXEC_TASK_DROPPED;
  if (t->task_id > 0 && t->task_id < nd->admitted_task_id) {
    drop(nd, "EXEC_TASK: task_id %lld older than %lld", (long long)t->task_id,
         (long long)nd->admitted_task_id);
    return EXEC_TASK_DROPPED;
  }
  if (t->task_id > 0 && t->task_id == nd->admitted_task_id)
    return EXEC_TASK_REPEAT;
  char why[300];
  if (firas_task_check_header(t, why, sizeof why) != FIRAS_OK ||
      (nd->have_state && !attitude_holds(nd, t, nd->last_q, why, sizeof why))) {
    drop_task(nd, t->task_id, why);
    return EXEC_TASK_DROPPED;
  }
  if (!nd->have_state)
    nd->unchecked_upto = t->task_id;
  nd->admitted_task_id = t->task_id;
  return EXEC_TASK_PREPARE;
}


int exec_task_prepare(exec_node_t *nd, const firas_exec_task_t *t)
{
  if (atomic_load_explicit(&nd->prep_state, memory_order_acquire) != PREP_FREE)
    return 0;
  nd->prep_why[0] = '\0';
  nd->prep_status =
      firas_task_to_field(t, nd->n, &nd->field, nd->prep_why, sizeof nd->prep_why);
  if (nd->prep_status == FIRAS_OK) {
    nd->prep_status = firas_control_prepare_field(nd->ctl, &nd->field);
    if (nd->prep_status != FIRAS_OK) /* the field passed its checks: the shapes */
      snprintf(nd->prep_why, sizeof nd->prep_why,
               "field rejected by the control law (%s: an object "
               "firas_object_init refuses)",
               firas_strerror(nd->prep_status));
  }
  nd->prep_task = *t;
  if (nd->prep_status == FIRAS_OK)
    (void)firas_control_task_from_msg(t, &nd->prep_ctask);
  /* the arrays are the caller's: the field and prep_ctask hold our copy */
  nd->prep_task.objects = NULL;
  nd->prep_task.psps = NULL;
  nd->prep_task.rho_q = NULL;
  nd->prep_task.posture_q = NULL;
  nd->prep_task.posture_kq = NULL;
  atomic_store_explicit(&nd->prep_state, PREP_DONE, memory_order_release);
  return 1;
}

exec_task_result_t exec_task_collect(exec_node_t *nd)
{
  if (atomic_load_explicit(&nd->prep_state, memory_order_acquire) != PREP_DONE)
    return EXEC_TASK_NONE;
  const int64_t id = nd->prep_task.task_id;
  exec_task_result_t r = EXEC_TASK_ACCEPTED;
  if (nd->prep_status == FIRAS_OK && firas_control_swap_field(nd->ctl)) {
    nd->pending = nd->prep_task;
    nd->pending_ctask = nd->prep_ctask;
    nd->have_pending = 1;
    nd->latest_task_id = id;
  } else {
    drop_task(nd, id, nd->prep_why);
    if (nd->admitted_task_id == id) /* a resend is judged again */
      nd->admitted_task_id = nd->latest_task_id;
    r = EXEC_TASK_DROPPED;
  }
  atomic_store_explicit(&nd->prep_state, PREP_FREE, memory_order_release);
  return r;
}

exec_task_result_t exec_on_task(exec_node_t *nd, const firas_exec_task_t *t)
{
  exec_task_result_t r = exec_task_admit(nd, t);
  if (r != EXEC_TASK_PREPARE)
    return r;
  exec_task_prepare(nd, t);
  return exec_task_collect(nd);
}

void exec_describe_task(const firas_exec_task_t *t, char *buf, size_t len)
{
  static const char *const kinds[] = {"none", "axis", "frame"};
  const int k = t->attitude >= 0 && t->attitude <= 2 ? t->attitude : 0;
  snprintf(buf, len,
           "task %lld: goal [%g %g %g] kp [%g %g %g] xi1 %g xi2 %g; %s "
           "potential, %d objects, %d PSPs, approach_speed %g m/s, eta_q %g; "
           "attitude %s (gain %g, damping %g), posture %s, goal radius %g m",
           (long long)t->task_id, t->goal[0], t->goal[1], t->goal[2], t->kp[0],
           t->kp[1], t->kp[2], t->xi1, t->xi2,
           t->potential == FIRAS_EXEC_TASK_T_POTENTIAL_DISTANCE ? "distance" : "paper",
           (int)t->num_objects, (int)t->num_psps, t->approach_speed, t->eta_q, kinds[k],
           k ? t->attitude_gain : 0.0, k ? t->attitude_damping : 0.0,
           t->num_posture > 0 ? "on" : "off", t->goal_radius);
}

const firas_exec_task_t *exec_node_task(const exec_node_t *nd)
{
  return nd->have_pending ? &nd->pending : nd->have_task ? &nd->task : NULL;
}

/* 1 when s is of the plant we follow (firas_run_follow, exec.h): another
 * run id while that plant is alive is dropped; after, it is a restarted
 * plant: the old tick sequence is forgotten and the new plant's ticks are
 * taken from where they are (0). */
static int same_run(exec_node_t *nd, const exec_arm_state_t *s)
{
  const int64_t now = firas_wall_ns(), before = nd->run.run_id, seen = nd->run.seen;
  int restarted;
  if (!firas_run_follow(&nd->run, s->run_id, now, FIRAS_PLANT_GONE_NS, &restarted)) {
    drop(nd, "ARM_STATE tick %lld: run id %llx, not the live plant's %llx",
         (long long)s->tick, (unsigned long long)s->run_id, (unsigned long long)before);
    return 0;
  }
  if (restarted) {
    if (nd->log)
      fprintf(nd->log, "firas-execution: a new plant (run id %llx after %llx, silent "
              "%.2f s): resynchronised at its tick %lld\n", (unsigned long long)s->run_id,
              (unsigned long long)before, (double)(now - seen) * 1e-9, (long long)s->tick);
    nd->have_state = 0;
  }
  return 1;
}

static int check_state(exec_node_t *nd, firas_status_t rc,
                       const exec_arm_state_t *s)
{
  const int bad_count = rc == FIRAS_ERR_SIZE &&
                        s->num_joints != FIRAS_DECODE_NO_JOINTS &&
                        (s->num_joints < 0 || s->num_joints > FIRAS_MAX_JOINTS);
  if (rc != FIRAS_OK && !bad_count) {
    drop(nd, "ARM_STATE: cannot decode (truncated or not an arm_state_t)");
    return 0;
  }
  if (bad_count || s->num_joints != nd->n) {
    drop(nd, "ARM_STATE tick %lld: num_joints %d, the model has %d",
         (long long)s->tick, (int)s->num_joints, nd->n);
    return 0;
  }
  if (s->tick < 0 || s->utime < 0) {
    drop(nd, "ARM_STATE: negative tick %lld / utime %lld", (long long)s->tick,
         (long long)s->utime);
    return 0;
  }
  if (!firas_all_finite(s->q, s->num_joints) ||
      !firas_all_finite(s->qd, s->num_joints) ||
      !firas_all_finite(s->tau, s->num_joints)) {
    drop(nd, "ARM_STATE tick %lld: non-finite q, qd or tau",
         (long long)s->tick);
    return 0;
  }
  if (!isfinite(s->max_penetration) || !isfinite(s->min_distance) ||
      s->num_contacts < 0) {
    drop(nd,
         "ARM_STATE tick %lld: num_contacts %d max_penetration %g "
         "min_distance %g, expected >= 0 and finite",
         (long long)s->tick, (int)s->num_contacts, s->max_penetration,
         s->min_distance);
    return 0;
  }
  if (!same_run(nd, s))
    return 0;
  if (nd->have_state && (s->tick < nd->last_tick || s->utime < nd->last_utime)) {
    drop(nd, "ARM_STATE: tick %lld utime %lld older than tick %lld utime %lld",
         (long long)s->tick, (long long)s->utime, (long long)nd->last_tick,
         (long long)nd->last_utime);
    return 0;
  }
  return 1;
}

/* The status state machine documented in exec.h. */
static int8_t next_state(exec_node_t *nd, const exec_arm_state_t *s)
{
  const firas_exec_task_t *t = &nd->task;
  const firas_control_info_t *in = &nd->info;
  const int8_t cur = nd->state;
  /* another controller holds the arm: our commands are dropped */
  if (s->holder_id != 0 && s->holder_id != nd->instance_id) {
    nd->slow_since_utime = s->utime;
    return FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL;
  }
  /* FAULT_WAITING only says the lockstep plant waits for our first command;
   * FAULT_FOREIGN that another's commands were dropped: ours go on. */
  if (s->faults & ~(FIRAS_ARM_STATE_T_FAULT_WAITING | FIRAS_ARM_STATE_T_FAULT_FOREIGN)) {
    nd->slow_since_utime = s->utime; /* braking is not a stall */
    return FIRAS_EXEC_STATUS_T_FAULT;
  }
  if (in->speed >= t->rest_speed)
    nd->slow_since_utime = s->utime;

  int reached = in->distance <= t->tolerance && in->speed <= t->rest_speed;
  if (cur == FIRAS_EXEC_STATUS_T_REACHED &&
      in->distance <= EXEC_REACHED_EXIT * t->tolerance &&
      in->speed <= EXEC_REACHED_EXIT * t->rest_speed)
    reached = 1;
  if (reached)
    return FIRAS_EXEC_STATUS_T_REACHED;
  if (cur == FIRAS_EXEC_STATUS_T_REACHED)
    nd->slow_since_utime = s->utime; /* knocked away: a fresh stall clock */
  if ((double)(s->utime - nd->slow_since_utime) >= t->stall_time_s * US_PER_S)
    return FIRAS_EXEC_STATUS_T_STALLED;
  return FIRAS_EXEC_STATUS_T_MOVING;
}

void exec_set_sync(exec_node_t *nd, int on)
{
  nd->sync_every = on ? nd->status_every : 0;
}

int exec_sync_every(const exec_node_t *nd)
{
  return nd->sync_every;
}

int exec_is_sync_tick(const exec_node_t *nd, int64_t tick)
{
  return nd->sync_every > 0 && tick >= 0 && tick % nd->sync_every == 0;
}

static void fill_status(exec_node_t *nd, const exec_arm_state_t *s)
{
  firas_exec_status_t *o = &nd->status;
  o->utime = s->utime;
  o->tick = s->tick;
  o->task_id = nd->have_task ? nd->task.task_id : 0;
  o->state = nd->state;
  if (nd->have_task) {
    const firas_control_info_t *in = &nd->info;
    for (int i = 0; i < 3; i++) {
      o->tool[i] = in->tool[i];
      o->goal[i] = nd->task.goal[i];
    }
    o->distance = in->distance;
    o->speed = in->speed;
    o->kinetic_energy = in->kinetic_energy;
    o->attraction_energy = in->attraction_energy;
    o->damping_bounded = (int8_t)in->damping_bounded;
    o->damping_scale_min = in->damping_scale_min;
    o->num_saturated = in->num_saturated;
    o->attitude_error = in->attitude_error;
  }
  o->messages_dropped = nd->drops.dropped;
  o->run_id = nd->run.run_id;
  /* field figures since the previous status, then a fresh interval */
  const int no = nd->have_task ? nd->task.num_objects : 0;
  o->num_objects = no;
  for (int i = 0; i < no; i++) {
    nd->st_clearance[i] = nd->acc_clearance[i];
    nd->st_psp[i] = nd->acc_psp[i];
  }
  o->penetration = (int8_t)nd->acc_penetration;
  o->speed_bounded = (int8_t)nd->acc_speed_bounded;
  o->min_limit_margin = nd->acc_margin;
  o->world_version = nd->applied_version;
  o->world_tick = nd->applied_tick;
  o->sync = (int8_t)exec_is_sync_tick(nd, s->tick);
  o->num_joints = nd->n;
  memcpy(nd->st_q, s->q, sizeof(double) * nd->n);
  reset_acc(nd);
}

/* ---- the evolving world ---- */

void exec_set_world_options(exec_node_t *nd, int follow, double ahead_max_s)
{
  nd->follow_world = follow;
  nd->world_ahead_max_s = isfinite(ahead_max_s) && ahead_max_s > 0 ? ahead_max_s : 0;
}

int exec_on_world(exec_node_t *nd, firas_status_t rc, const firas_poses_msg_t *w)
{
  if (rc != FIRAS_OK) {
    firas_drop(&nd->drops, "WORLD: undecodable (%s)", firas_strerror(rc));
    return 0;
  }
  const firas_object_poses_t *p = &w->poses;
  for (int i = 0; i < p->num_objects; i++)
    if ((p->present[i] != 0 && p->present[i] != 1) ||
        !firas_all_finite(p->displacement[i], 3) || !firas_all_finite(p->velocity[i], 3)) {
      firas_drop(&nd->drops, "WORLD tick %lld: object %d: present 0/1 and a finite "
                 "displacement and velocity expected", (long long)w->tick, i);
      return 0;
    }
  if (w->version < 1 || (nd->have_world && w->tick < nd->world.tick)) {
    firas_drop(&nd->drops, "WORLD tick %lld version %lld: older than tick %lld or "
               "no version", (long long)w->tick, (long long)w->version,
               (long long)nd->world.tick);
    return 0;
  }
  nd->world = *w;
  nd->have_world = 1;
  return 1;
}

int exec_hold(exec_node_t *nd, firas_status_t rc, const exec_arm_state_t *st)
{
  if (nd->holding)
    return 1;
  if (rc != FIRAS_OK || !exec_world_behind(nd, st->tick))
    return 0;
  nd->held = *st, nd->held_rc = rc, nd->holding = 1;
  return 1;
}

const exec_arm_state_t *exec_release(exec_node_t *nd, firas_status_t *rc)
{
  if (!nd->holding || exec_world_behind(nd, nd->held.tick))
    return NULL;
  nd->holding = 0;
  *rc = nd->held_rc;
  return &nd->held;
}

int64_t exec_held_tick(const exec_node_t *nd)
{
  return nd->holding ? nd->held.tick : -1;
}

int exec_world_behind(const exec_node_t *nd, int64_t tick)
{
  return nd->follow_world && (!nd->have_world || nd->world.tick < tick);
}

/* The current field placed where the last WORLD says, its observation
 * extrapolated with its velocity to the state's time (at most
 * world_ahead_max_s). */
static void follow_world(exec_node_t *nd, const exec_arm_state_t *s)
{
  if (!nd->have_world || !nd->follow_world)
    return;
  double ahead = (double)(s->utime - nd->world.utime) / US_PER_S;
  ahead = ahead < 0 ? 0 : (ahead > nd->world_ahead_max_s ? nd->world_ahead_max_s : ahead);
  if (firas_control_follow_world(nd->ctl, &nd->world.poses, ahead) != FIRAS_OK)
    return; /* checked on arrival: cannot happen */
  nd->applied_version = nd->world.version;
  nd->applied_tick = nd->world.tick;
}

/* Folds one tick's field figures into the interval since the last status. */
static void accumulate(exec_node_t *nd)
{
  const firas_control_info_t *in = &nd->info;
  for (int i = 0; i < in->num_objects && i < FIRAS_MAX_OBJECTS; i++)
    if (in->clearance[i] < nd->acc_clearance[i] || nd->acc_psp[i] < 0) {
      nd->acc_clearance[i] = in->clearance[i];
      nd->acc_psp[i] = in->closest_psp[i];
    }
  nd->acc_penetration |= in->penetration != 0;
  nd->acc_speed_bounded |= in->speed_bounded != 0;
  if (in->min_limit_margin < nd->acc_margin)
    nd->acc_margin = in->min_limit_margin;
}

/* A pending task admitted before any state has its attitude judged at
 * the first state that would start it (exec.h); refused: dropped. No
 * task can have run before it (none runs without a state), so nothing
 * else changes; a resend of its id is judged again. */
static int pending_attitude_holds(exec_node_t *nd, const exec_arm_state_t *s)
{
  const firas_exec_task_t *t = &nd->pending;
  char why[300];
  if (t->task_id > nd->unchecked_upto || attitude_holds(nd, t, s->q, why, sizeof why))
    return 1;
  drop_task(nd, t->task_id, why);
  if (nd->admitted_task_id == t->task_id)
    nd->admitted_task_id = nd->have_task ? nd->task.task_id : 0;
  nd->latest_task_id = nd->have_task ? nd->task.task_id : 0;
  return 0;
}

int exec_on_state(exec_node_t *nd, firas_status_t rc,
                  const exec_arm_state_t *s)
{
  if (!check_state(nd, rc, s))
    return 0;
  /* The lockstep plant offers a state again while its command is late or
   * lost: the same command again, the control law not stepped twice. */
  if (nd->have_answer && nd->cmd.tick == s->tick && nd->cmd.run_id == s->run_id &&
      nd->last_tick == s->tick && memcmp(nd->last_q, s->q, sizeof(double) * nd->n) == 0)
    return EXEC_SEND_COMMAND;
  nd->have_answer = 0;
  nd->have_state = 1;
  nd->last_tick = s->tick;
  nd->last_utime = s->utime;
  memcpy(nd->last_q, s->q, sizeof(double) * nd->n);
  nd->states_seen++;
  int out = 0;
  int periodic = nd->sync_every ? exec_is_sync_tick(nd, s->tick)
                                : nd->states_seen % nd->status_every == 0;

  int task_changed = 0;
  if (nd->have_pending && !pending_attitude_holds(nd, s))
    nd->have_pending = 0; /* dropped (no task ran before it) */
  if (nd->have_pending) {
    nd->task = nd->pending;
    nd->ctask = nd->pending_ctask;
    nd->have_pending = 0;
    nd->have_task = 1;
    nd->task_start_utime = s->utime;
    /* an arm at rest gets EXEC_STALL_GRACE_S before its stall clock runs */
    nd->slow_since_utime = s->utime + (int64_t)(EXEC_STALL_GRACE_S * US_PER_S);
    nd->state = FIRAS_EXEC_STATUS_T_MOVING;
    task_changed = 1;
    reset_acc(nd); /* other objects now */
  }
  if (!nd->have_task) { /* stay silent towards the arm */
    if (periodic) {
      fill_status(nd, s);
      out |= EXEC_SEND_STATUS;
    }
    return out;
  }

  follow_world(nd, s);
  firas_status_t st =
      firas_control_step(nd->ctl, &nd->ctask, s->q, s->qd, nd->tau, &nd->info);
  if (st != FIRAS_OK) {
    /* no command: the plant's watchdog brakes rather than apply garbage */
    nd->control_failures++;
    if (nd->log && (nd->control_failures & (nd->control_failures - 1)) == 0)
      fprintf(nd->log,
              "firas-execution: tick %lld: control law failed (%s), no "
              "command sent (%d failures)\n",
              (long long)s->tick, firas_strerror(st), nd->control_failures);
    return 0;
  }
  accumulate(nd);
  nd->cmd.utime = s->utime;
  nd->cmd.tick = s->tick;
  nd->cmd.num_joints = nd->n;
  nd->cmd.task_id = nd->task.task_id;
  nd->cmd.run_id = s->run_id;
  nd->cmd.instance_id = nd->instance_id;
  nd->have_answer = 1;
  out |= EXEC_SEND_COMMAND;

  int8_t prev = nd->state;
  nd->state = next_state(nd, s);
  if (nd->state != prev || task_changed || periodic) {
    fill_status(nd, s);
    out |= EXEC_SEND_STATUS;
  }
  return out;
}

const firas_arm_command_t *exec_node_command(const exec_node_t *nd)
{
  return &nd->cmd;
}

int64_t exec_node_instance_id(const exec_node_t *nd)
{
  return nd->instance_id;
}

const firas_exec_status_t *exec_node_status(const exec_node_t *nd)
{
  return &nd->status;
}

const firas_control_info_t *exec_node_info(const exec_node_t *nd)
{
  return &nd->info;
}
