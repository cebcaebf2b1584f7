/* The plant process's logic (node.h): command intake, stepping loops,
 * watchdog, publication. No LCM here: the bus is behind plant_io_t. */
#include "node.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firas_arm_state_t.h"
#include "firas_mission_status_t.h"
#include "firas/guard.h"
#include "firas_scenario_msg_t.h"
#include "firas/urdf.h"
#include "plant.h"

#define PROG PLANT_NODE_PROG

struct plant_node {
  const firas_scenario_t *sc;
  plant_node_options_t opt;
  firas_channels_t ch;
  plant_io_t io;
  FILE *log;
  firas_plant_t *plant;
  int n;
  int64_t dt_ns, watchdog_ns, max_ticks; /* max_ticks < 0: no limit */
  double watchdog_s;

  /* Command intake. The latest valid command waits in `pending` until a step
   * takes it; `cmd` is the one being held (zero-order hold). */
  double pending[FIRAS_MAX_JOINTS];
  int64_t pending_tick;
  int have_pending;
  double cmd[FIRAS_MAX_JOINTS];
  int64_t last_applied_tick; /* tick answered by the last applied command */
  int64_t published_tick;    /* tick of the last published state */
  int64_t last_valid_ns;     /* wall time the last valid command arrived */
  int64_t applied, misses;
  int64_t repeated_tick;     /* lockstep: a state published more than once (-1: none) */
  int64_t duplicates;        /* second answers to it, after the first was taken */
  int64_t resent, resent_this; /* lockstep: states offered again (all; this tick's) */
  int64_t silence_ns;        /* lockstep: silence that ends the run */
  double silence_s;
  firas_drop_log_t drops;
  int braking, waiting;
  int mission_heard;         /* the mission's end fixed max_ticks */
  firas_holder_t decision;   /* the decision whose MISSION_STATUS is heard */
  int64_t foreign_missions;  /* MISSION_STATUSes of another run or decision */

  /* The binding (node.h): this run's id, the instance holding the arm (0:
   * none yet), commands of any other instance or run, and their count at
   * the previous state (FAULT_FOREIGN). */
  int64_t run_id, holder_id;
  int64_t foreign, foreign_published;
  firas_drop_log_t foreign_log;

  /* SCENARIO: the file's text, read once; the encoded message, rebuilt
   * (in place, same size) with the current utime before each publication. */
  char *scenario_text;
  uint8_t *scenario_buf;
  int scenario_len;
  int64_t next_scenario_ns;
  int64_t last_scenario_ns;   /* wall time of the last SCENARIO */
  firas_drop_log_t request_drops; /* malformed SCENARIO_REQUESTs */

  /* OBJECTS (the objects' true poses): every tick while one moves, appears
   * or disappears, else every PLANT_OBJECTS_QUIET_TICKS (10 ms of sim time). */
  firas_poses_msg_t objects;
  int64_t next_objects_tick;
  int64_t objects_quiet_ticks;
  uint8_t objects_buf[FIRAS_POSES_MSG_MAX_BYTES];

  /* Outgoing state, preallocated. */
  firas_arm_state_t msg;
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  uint8_t buf[64 + 3 * 8 * FIRAS_MAX_JOINTS + 64];
};

/* ---- command intake ---------------------------------------------------- */

static void drop(plant_node_t *r, int64_t tick, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void drop(plant_node_t *r, int64_t tick, const char *fmt, ...)
{
  char why[160];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(why, sizeof why, fmt, ap);
  va_end(ap);
  if (tick != FIRAS_DECODE_NO_TICK)
    firas_drop(&r->drops, "ARM_COMMAND tick %lld: %s", (long long)tick, why);
  else
    firas_drop(&r->drops, "ARM_COMMAND: %s", why);
}

/* The tick rules: lockstep takes only the answer to the last state; real
 * time takes any tick not older than the one pending or applied and not
 * newer than the last state. 0: accepted; -1: dropped. */
static int check_tick(plant_node_t *r, int64_t tick)
{
  if (r->opt.lockstep) {
    /* A state offered again (its command late or lost) may be answered
     * twice: the second answer, once the first was taken, is a
     * duplicate, ignored and counted apart, not a fault. */
    if (tick != r->published_tick && tick == r->repeated_tick &&
        tick == r->last_applied_tick) {
      r->duplicates++;
      return -1;
    }
    if (tick != r->published_tick) {
      drop(r, tick, "%s tick: expected %lld (lockstep)",
           tick < r->published_tick ? "stale" : "future",
           (long long)r->published_tick);
      return -1;
    }
    return 0;
  }
  int64_t floor = r->have_pending ? r->pending_tick : r->last_applied_tick;
  if (tick < floor) {
    drop(r, tick, "stale tick: older than %lld", (long long)floor);
    return -1;
  }
  if (tick > r->published_tick) {
    drop(r, tick, "future tick: latest state is %lld",
         (long long)r->published_tick);
    return -1;
  }
  return 0;
}

/* ---- the binding: one controller holds the arm ------------------------- */

/* A new instance may take the arm only from a holder silent for the
 * watchdog time while the arm is braked (never by racing it). */
static int may_take_over(const plant_node_t *r)
{
  return r->braking && firas_wall_ns() - r->last_valid_ns >= r->watchdog_ns;
}

/* 0: the command's run and instance may move the arm (the holder, or the
 * first instance, or one taking over from a silent holder); -1: foreign,
 * dropped and counted apart from commands_dropped. */
static int check_binding(plant_node_t *r, const firas_arm_command_fixed_t *c)
{
  if (c->run_id != r->run_id || c->instance_id == 0) {
    r->foreign++;
    if (c->instance_id == 0)
      firas_drop(&r->foreign_log, "ARM_COMMAND tick %lld: foreign: no instance id",
                 (long long)c->tick);
    else
      firas_drop(&r->foreign_log, "ARM_COMMAND tick %lld: foreign: run id %llx, "
                 "this run is %llx", (long long)c->tick,
                 (unsigned long long)c->run_id, (unsigned long long)r->run_id);
    return -1;
  }
  if (c->instance_id == r->holder_id || r->holder_id == 0 || may_take_over(r))
    return 0;
  r->foreign++;
  firas_drop(&r->foreign_log, "ARM_COMMAND tick %lld: foreign: instance %llx, "
             "the arm is held by %llx", (long long)c->tick,
             (unsigned long long)c->instance_id, (unsigned long long)r->holder_id);
  return -1;
}

/* An accepted command of another instance than the holder's: it holds the
 * arm now. */
static void grant(plant_node_t *r, int64_t instance_id)
{
  if (instance_id == r->holder_id)
    return;
  if (r->holder_id == 0)
    fprintf(r->log, PROG ": the arm is granted to controller %llx at tick %lld\n",
            (unsigned long long)instance_id, (long long)r->published_tick);
  else
    fprintf(r->log, PROG ": controller %llx silent and the arm braked: the arm "
            "is granted to controller %llx at tick %lld\n",
            (unsigned long long)r->holder_id, (unsigned long long)instance_id,
            (long long)r->published_tick);
  r->holder_id = instance_id;
}

int64_t plant_node_run_id(const plant_node_t *r)
{
  return r->run_id;
}

void plant_node_on_command(plant_node_t *r, const void *buf, int len)
{
  firas_arm_command_fixed_t c;
  firas_status_t st = firas_arm_command_decode_fixed(buf, len, &c);
  if (st == FIRAS_ERR_INVALID_ARG) {
    drop(r, FIRAS_DECODE_NO_TICK,
         "malformed message (not a firas.arm_command_t)");
    return;
  }
  if (c.num_joints != FIRAS_DECODE_NO_JOINTS && c.num_joints != r->n) {
    drop(r, c.tick, "num_joints %d, expected %d", (int)c.num_joints, r->n);
    return;
  }
  if (st != FIRAS_OK) {
    drop(r, c.tick, "malformed message (%u bytes, truncated)", (unsigned)len);
    return;
  }
  for (int i = 0; i < r->n; i++)
    if (!isfinite(c.tau[i])) {
      drop(r, c.tick, "tau[%d] = %g is not finite", i, c.tau[i]);
      return;
    }
  if (check_binding(r, &c) || check_tick(r, c.tick))
    return;
  grant(r, c.instance_id);
  memcpy(r->pending, c.tau, sizeof(double) * (size_t)r->n);
  r->pending_tick = c.tick;
  r->have_pending = 1;
  r->last_valid_ns = firas_wall_ns();
}

void plant_node_on_mission(plant_node_t *r, const void *buf, int len)
{
  firas_mission_end_t e;
  if (r->opt.end_after_s <= 0 || r->mission_heard ||
      firas_mission_end_decode_fixed(buf, len, &e) != FIRAS_OK)
    return;
  /* only this run's, of one decision instance (node.h): a replayed log's
   * DONE or a refused second decision's end nothing; a decision of no run
   * yet (run_id 0) neither takes nor keeps the binding, and its end counts
   * only while no decision of this run was heard */
  const int bound = e.run_id == r->run_id &&
                    firas_holder_take(&r->decision, e.instance_id, firas_wall_ns(),
                                      FIRAS_HOLDER_SILENT_NS, NULL);
  if (!bound && !(e.run_id == 0 && r->decision.holder_id == 0)) {
    if (r->foreign_missions++ % 50 == 0) /* a replay repeats them: a line per 50 */
      fprintf(r->log, PROG ": MISSION_STATUS of run %llx, decision %llx: not this run's "
              "(%llx) or its decision's (%llx): dropped (%lld so far)\n",
              (unsigned long long)e.run_id, (unsigned long long)e.instance_id,
              (unsigned long long)r->run_id, (unsigned long long)r->decision.holder_id,
              (long long)r->foreign_missions);
    return;
  }
  const int8_t outcome = e.outcome;
  const int64_t end_utime = e.end_utime;
  if (outcome != FIRAS_MISSION_STATUS_T_OUTCOME_DONE &&
      outcome != FIRAS_MISSION_STATUS_T_OUTCOME_FAILED &&
      outcome != FIRAS_MISSION_STATUS_T_OUTCOME_HELD)
    return;
  r->mission_heard = 1;
  const double dt = r->sc->sim.dt_s;
  int64_t stop = llround((double)end_utime * 1e-6 / dt) +
                 (int64_t)ceil(r->opt.end_after_s / dt - 1e-9);
  const int64_t now = firas_plant_tick(r->plant);
  if (stop <= now) {
    fprintf(r->log, PROG ": the mission's end was heard at tick %lld, past the "
            "stop at tick %lld (%g s after it): stopping now\n", (long long)now,
            (long long)stop, r->opt.end_after_s);
    stop = now + 1;
  }
  if (r->max_ticks < 0 || stop < r->max_ticks)
    r->max_ticks = stop;
}

/* Moves the pending command into the held one. */
static void take_command(plant_node_t *r)
{
  memcpy(r->cmd, r->pending, sizeof(double) * (size_t)r->n);
  r->last_applied_tick = r->pending_tick;
  r->have_pending = 0;
  r->applied++;
}

/*
 * Handles bus traffic until wall time until_ns, or (stop_on_cmd) until a
 * valid command is pending, or a signal. 0 normally, -1 on a failure.
 */
static int pump(plant_node_t *r, int64_t until_ns, int stop_on_cmd)
{
  for (;;) {
    if (r->io.stopping() || (stop_on_cmd && r->have_pending))
      return 0;
    int64_t rem = until_ns - firas_wall_ns();
    if (rem < 0)
      rem = 0;
    int rc = r->io.wait(r->io.ctx, rem);
    if (rc < 0)
      return -1;
    if (rc == 0 && rem == 0)
      return 0;
  }
}

static void sleep_until(const plant_node_t *r, int64_t t_ns)
{
  struct timespec ts = {t_ns / 1000000000LL, t_ns % 1000000000LL};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR &&
         !r->io.stopping()) {
  }
}

/* ---- state out ---------------------------------------------------------- */

static int64_t sim_utime(const plant_node_t *r)
{
  /* llround of the product, not tick * round(dt): exact for any dt that is
   * a whole number of us (1 ms -> 1000 us per tick) and never drifting for
   * the others. */
  return llround((double)firas_plant_tick(r->plant) * r->sc->sim.dt_s * 1e6);
}

/* Encodes the SCENARIO message at utime into buf (NULL: only its length);
 * the buffer is sized once at start, so publishing never allocates. */
static int encode_scenario(plant_node_t *r, uint8_t *buf, int maxlen,
                           int64_t utime)
{
  firas_scenario_msg_t m = {.utime = utime,
                            .name = (char *)r->sc->name,
                            .path = (char *)r->opt.scenario_path,
                            .json = r->scenario_text};
  if (!buf)
    return firas_scenario_msg_t_encoded_size(&m);
  return firas_scenario_msg_t_encode(buf, 0, maxlen, &m);
}

/* Reads the scenario file (once, at start) and sizes the message buffer. */
static firas_status_t scenario_setup(plant_node_t *r)
{
  const char *path = r->opt.scenario_path;
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(r->log, PROG ": %s: cannot read: %s\n", path, strerror(errno));
    return FIRAS_ERR_IO;
  }
  r->scenario_text = malloc(PLANT_SCENARIO_MAX_BYTES + 1);
  size_t len = r->scenario_text
                   ? fread(r->scenario_text, 1, PLANT_SCENARIO_MAX_BYTES + 1, f)
                   : 0;
  int bad = !r->scenario_text || ferror(f);
  fclose(f);
  if (bad || len > PLANT_SCENARIO_MAX_BYTES) {
    fprintf(r->log, PROG ": %s: %s\n", path,
            bad ? "cannot read" : "larger than 4 MiB");
    return FIRAS_ERR_IO;
  }
  if (memchr(r->scenario_text, '\0', len)) {
    fprintf(r->log, PROG ": %s: contains a NUL byte: not a JSON text\n", path);
    return FIRAS_ERR_IO;
  }
  r->scenario_text[len] = '\0';
  /* a URDF arm goes out as the chain it was imported into: a log of the
   * run then needs no URDF or mesh file (firas/urdf.h) */
  char *expanded = NULL, err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_self_contained(r->scenario_text, r->sc,
                                                    &expanded, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(r->log, PROG ": %s: %s\n", path,
            st == FIRAS_ERR_NOMEM ? "out of memory" : err);
    return st;
  }
  if (expanded != NULL) {
    free(r->scenario_text);
    r->scenario_text = expanded;
  }
  r->scenario_len = encode_scenario(r, NULL, 0, 0);
  r->scenario_buf = malloc((size_t)r->scenario_len);
  if (!r->scenario_buf) {
    fprintf(r->log, PROG ": out of memory\n");
    return FIRAS_ERR_NOMEM;
  }
  return FIRAS_OK;
}

/* Publishes SCENARIO now and schedules the next one a second later. */
static int publish_scenario(plant_node_t *r)
{
  int len = encode_scenario(r, r->scenario_buf, r->scenario_len, sim_utime(r));
  if (len != r->scenario_len ||
      r->io.publish(r->io.ctx, r->ch.scenario, r->scenario_buf, len) != 0) {
    fprintf(r->log, PROG ": publishing %s failed\n", r->ch.scenario);
    return -1;
  }
  r->last_scenario_ns = firas_wall_ns();
  r->next_scenario_ns = r->last_scenario_ns + PLANT_SCENARIO_PERIOD_NS;
  return 0;
}

void plant_node_on_bad_message(plant_node_t *r, const char *channel, const char *why)
{
  if (strcmp(channel, r->ch.arm_command) == 0)
    drop(r, FIRAS_DECODE_NO_TICK, "%s", why);
  else
    firas_drop(&r->request_drops, "%s: %s", channel, why);
}

void plant_node_on_scenario_request(plant_node_t *r, const void *buf, int len)
{
  char why[160];
  if (firas_scenario_request_guard(buf, len, why, sizeof why) != FIRAS_OK) {
    firas_drop(&r->request_drops, "%s: %s", r->ch.scenario_request, why);
    return;
  }
  const int64_t soonest = r->last_scenario_ns + PLANT_SCENARIO_ANSWER_GAP_NS;
  if (soonest < r->next_scenario_ns)
    r->next_scenario_ns = soonest;
}

/* OBJECTS of the current state, before its ARM_STATE (so that a level
 * answering the state has the poses of the same tick). */
static int publish_objects(plant_node_t *r, int64_t tick)
{
  firas_poses_msg_t *m = &r->objects;
  const int changing = firas_plant_objects(r->plant, &m->poses);
  /* a state offered again brings its OBJECTS again (lost, maybe, too) */
  if (m->poses.num_objects == 0 ||
      !(changing || tick >= r->next_objects_tick || r->waiting ||
        tick == r->published_tick))
    return 0;
  m->tick = tick;
  m->utime = sim_utime(r);
  const int len = firas_objects_encode_fixed(m, r->objects_buf, (int)sizeof r->objects_buf);
  if (len < 0 || r->io.publish(r->io.ctx, r->ch.objects, r->objects_buf, len) != 0) {
    fprintf(r->log, PROG ": publishing %s failed\n", r->ch.objects);
    return -1;
  }
  r->next_objects_tick = tick + r->objects_quiet_ticks;
  return 0;
}

static int publish(plant_node_t *r)
{
  firas_arm_state_t *m = &r->msg;
  int64_t tick = firas_plant_tick(r->plant);
  if (firas_wall_ns() >= r->next_scenario_ns && publish_scenario(r))
    return -1;
  if (publish_objects(r, tick))
    return -1;
  firas_plant_state(r->plant, r->q, r->qd, r->tau);
  m->tick = tick;
  m->utime = sim_utime(r);
  m->faults = (r->braking ? FIRAS_ARM_STATE_T_FAULT_WATCHDOG : 0) |
              (r->waiting ? FIRAS_ARM_STATE_T_FAULT_WAITING : 0) |
              (r->foreign > r->foreign_published ? FIRAS_ARM_STATE_T_FAULT_FOREIGN : 0);
  m->run_id = r->run_id;
  m->holder_id = r->holder_id;
  m->foreign_commands = r->foreign;
  m->commands_applied = r->applied;
  m->commands_dropped = r->drops.dropped;
  m->deadline_misses = r->misses;
  firas_plant_truth_t gt;
  firas_plant_ground_truth(r->plant, &gt);
  m->num_contacts = gt.num_contacts;
  m->max_penetration = gt.max_penetration;
  m->min_distance = gt.min_distance;
  m->closest_link = gt.closest_link;
  m->closest_object = gt.closest_object;
  int len = firas_arm_state_t_encode(r->buf, 0, (int)sizeof r->buf, m);
  if (len < 0 || r->io.publish(r->io.ctx, r->ch.arm_state, r->buf, len) != 0) {
    fprintf(r->log, PROG ": publishing %s failed\n", r->ch.arm_state);
    return -1;
  }
  r->published_tick = tick;
  r->foreign_published = r->foreign;
  return 0;
}

static void set_braking(plant_node_t *r, int on, const char *why)
{
  if (on == r->braking)
    return;
  r->braking = on;
  long long t = (long long)firas_plant_tick(r->plant);
  if (on)
    fprintf(r->log, PROG ": watchdog: %s: braking at tick %lld\n", why, t);
  else
    fprintf(r->log, PROG ": watchdog: valid command received: control "
                    "resumed at tick %lld\n", t);
}

/* step_publish's "--duration reached": not an error, the end of the run. */
#define STEP_DONE ((firas_status_t)-1)

/* One step, then publish. FIRAS_OK: go on; STEP_DONE: --duration reached;
 * else the failure (FIRAS_ERR_UNSTABLE: nothing was published for it). */
static firas_status_t step_publish(plant_node_t *r)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st =
      firas_plant_step(r->plant, r->cmd, r->braking, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(r->log, PROG ": %s\n", err);
    return st;
  }
  if (publish(r))
    return FIRAS_ERR_LCM;
  if (r->max_ticks >= 0 && firas_plant_tick(r->plant) >= r->max_ticks)
    return STEP_DONE;
  return FIRAS_OK;
}

static firas_status_t loop_end(firas_status_t st)
{
  return st == STEP_DONE ? FIRAS_OK : st;
}

/* ---- loops -------------------------------------------------------------- */

/* Lockstep: the last state published waits for its command, offered again
 * every PLANT_RESEND_NS (a lost state or command costs that, never a
 * brake: sim time waits too). 0: a command is pending, or stopping; -1: a
 * failure; 1: silent for silence_ns since the state first went out (once
 * control began: a controller may be slow to start), logged. */
static int lockstep_await(plant_node_t *r)
{
  const int64_t since = firas_wall_ns();
  while (!r->io.stopping() && !r->have_pending) {
    if (pump(r, firas_wall_ns() + PLANT_RESEND_NS, 1))
      return -1;
    if (r->have_pending || r->io.stopping())
      break;
    if (!r->waiting && firas_wall_ns() - since >= r->silence_ns) {
      fprintf(r->log, PROG ": lockstep: no command for state %lld in %g s of "
              "wall time (offered %lld times): the controller is silent, "
              "ending the run\n", (long long)r->published_tick, r->silence_s,
              (long long)(r->resent_this + 1));
      return 1;
    }
    r->repeated_tick = r->published_tick;
    r->resent++;
    r->resent_this++;
    if (publish(r))
      return -1;
  }
  return 0;
}

/* Lockstep: not a single step before the first command (state 0 flagged
 * WAITING meanwhile), then one step per answer to the last state. */
static firas_status_t run_lockstep(plant_node_t *r)
{
  r->waiting = 1;
  if (publish(r))
    return FIRAS_ERR_LCM;
  while (!r->io.stopping()) {
    r->resent_this = 0;
    int rc = lockstep_await(r);
    if (rc)
      return rc < 0 ? FIRAS_ERR_LCM : FIRAS_ERR_TIMEOUT;
    if (r->io.stopping())
      break;
    r->waiting = 0;
    take_command(r);
    firas_status_t st = step_publish(r);
    if (st != FIRAS_OK)
      return loop_end(st);
  }
  return FIRAS_OK;
}

static firas_status_t run_realtime(plant_node_t *r)
{
  /* A real arm powers up with its brakes on: hold until the first command,
   * flagged WATCHDOG (braked) | WAITING (no first command yet), so that a
   * consumer can tell start-up from a controller that went silent. */
  r->braking = 1;
  r->waiting = 1;
  fprintf(r->log, PROG ": watchdog: no command yet: braking\n");
  if (publish(r))
    return FIRAS_ERR_LCM;
  int64_t deadline = firas_wall_ns();
  while (!r->io.stopping()) {
    deadline += r->dt_ns;
    if (pump(r, deadline, 0))
      return FIRAS_ERR_LCM;
    sleep_until(r, deadline);
    if (r->io.stopping())
      break;
    int64_t now = firas_wall_ns();
    if (now - deadline > r->dt_ns) {
      r->misses++;
      deadline = now; /* re-anchor rather than burst to catch up */
    }
    if (r->have_pending) {
      take_command(r);
      r->waiting = 0;
      set_braking(r, 0, NULL);
    } else if (!r->braking && now - r->last_valid_ns > r->watchdog_ns) {
      set_braking(r, 1, "no valid command");
    }
    firas_status_t st = step_publish(r);
    if (st != FIRAS_OK)
      return loop_end(st);
  }
  return FIRAS_OK;
}

/* ---- life cycle --------------------------------------------------------- */

static void set_timing(plant_node_t *r)
{
  const firas_scenario_t *sc = r->sc;
  r->watchdog_s = r->opt.watchdog_s > 0 ? r->opt.watchdog_s
                  : sc->sim.watchdog_s > 0 ? sc->sim.watchdog_s
                                           : PLANT_DEFAULT_WATCHDOG_S;
  r->watchdog_ns = llround(r->watchdog_s * 1e9);
  r->silence_s = r->opt.silence_s > 0 ? r->opt.silence_s : PLANT_DEFAULT_SILENCE_S;
  r->silence_ns = llround(r->silence_s * 1e9);
  r->dt_ns = llround(sc->sim.dt_s * 1e9);
  r->objects_quiet_ticks = llround(PLANT_OBJECTS_QUIET_S / sc->sim.dt_s);
  /* lockstep: an evolving world observed every tick, so that the levels
   * can wait for the WORLD of each tick (docs/lockstep.md) */
  if (r->objects_quiet_ticks < 1 || (r->opt.lockstep && firas_scenario_evolves(sc)))
    r->objects_quiet_ticks = 1;
  r->max_ticks = r->opt.duration_s > 0
                     ? (int64_t)ceil(r->opt.duration_s / sc->sim.dt_s - 1e-9)
                     : -1;
}

firas_status_t plant_node_create(const firas_scenario_t *sc,
                                 const plant_node_options_t *opt,
                                 const firas_channels_t *ch,
                                 const plant_io_t *io, FILE *log,
                                 plant_node_t **out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  *out = NULL;
  if (!sc || !opt || !opt->scenario_path || !ch || !io || !log)
    return FIRAS_ERR_INVALID_ARG;
  plant_node_t *r = calloc(1, sizeof *r);
  if (!r)
    return FIRAS_ERR_NOMEM;
  *r = (plant_node_t){.sc = sc, .opt = *opt, .ch = *ch, .io = *io, .log = log,
                      .n = sc->num_joints, .last_applied_tick = -1, .repeated_tick = -1,
                      .published_tick = -1,
                      .drops = {.program = PROG, .log = log},
                      .request_drops = {.program = PROG, .log = log},
                      .foreign_log = {.program = PROG, .log = log}};
  set_timing(r);
  firas_status_t st = firas_random_id(&r->run_id);
  if (st != FIRAS_OK)
    fprintf(log, PROG ": getrandom: %s: no run id\n", strerror(errno));
  else
    st = scenario_setup(r);
  char err[FIRAS_ERR_LEN];
  if (st == FIRAS_OK) {
    st = firas_plant_create(sc, &r->plant, err, sizeof err);
    if (st != FIRAS_OK)
      fprintf(log, PROG ": %s\n", err);
  }
  if (st != FIRAS_OK) {
    plant_node_destroy(r);
    return st;
  }
  r->msg.num_joints = r->n;
  r->msg.q = r->q;
  r->msg.qd = r->qd;
  r->msg.tau = r->tau;
  r->last_valid_ns = firas_wall_ns();
  *out = r;
  return FIRAS_OK;
}

void plant_node_destroy(plant_node_t *r)
{
  if (!r)
    return;
  firas_plant_destroy(r->plant);
  free(r->scenario_text);
  free(r->scenario_buf);
  free(r);
}

static void log_costs(const plant_node_t *r)
{
  firas_plant_costs_t pc;
  firas_plant_costs(r->plant, &pc);
  if (r->sc->num_objects > 0 && pc.measures > 0)
    fprintf(r->log,
            PROG ": ground truth per step: collision %.2f us, min_distance "
                 "%.2f us (worst %.2f us wall), %.1f distance evaluations "
                 "(at most %lld)\n",
            pc.collide_s / (double)pc.measures * 1e6,
            pc.distance_s / (double)pc.measures * 1e6, pc.distance_max_s * 1e6,
            (double)pc.distance_evals / (double)pc.measures,
            (long long)pc.distance_evals_max);
}

firas_status_t plant_node_run(plant_node_t *r)
{
  if (r->opt.lockstep)
    fprintf(r->log, PROG ": %s, %d joints, dt %g s, lockstep (no brake: a state "
            "offered again every %lld ms, %g s of silence end the run), %s -> %s, run id %llx\n",
            r->sc->name, r->n, r->sc->sim.dt_s, PLANT_RESEND_NS / 1000000LL,
            r->silence_s, r->ch.arm_command, r->ch.arm_state, (unsigned long long)r->run_id);
  else
    fprintf(r->log, PROG ": %s, %d joints, dt %g s, real time, watchdog %g ms, %s -> %s, "
            "run id %llx\n", r->sc->name, r->n, r->sc->sim.dt_s, r->watchdog_s * 1e3,
            r->ch.arm_command, r->ch.arm_state, (unsigned long long)r->run_id);
  firas_status_t st = r->opt.lockstep ? run_lockstep(r) : run_realtime(r);
  if (st != FIRAS_OK)
    return st;
  fprintf(r->log,
          PROG ": stopped at tick %lld: %lld commands applied, %lld dropped, "
               "%lld states offered again, %lld duplicate answers to them, "
               "%lld deadline misses, %lld foreign commands\n",
          (long long)firas_plant_tick(r->plant), (long long)r->applied,
          (long long)r->drops.dropped, (long long)r->resent,
          (long long)r->duplicates, (long long)r->misses, (long long)r->foreign);
  log_costs(r);
  return FIRAS_OK;
}
