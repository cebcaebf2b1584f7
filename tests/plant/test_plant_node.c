/* The plant's process logic without a bus, driven directly through a fake
 * plant_io_t: lockstep steps, commands checked and counted, --duration. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "firas/bus.h"
#include "firas/motion.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_mission_status_t.h"
#include "firas_scenario_request_t.h"
#include "node.h"

static firas_scenario_t sc;

static void load(void)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(firas_scenario_load(FIRAS_SCENARIO_DIR "/theta4.json", &sc,
                                       err, sizeof err), FIRAS_OK);
}

/* ---- plant node --------------------------------------------------------- */

typedef struct {
  plant_node_t *node;
  int states, scenarios, bad_sent;
  int objects;                /* OBJECTS messages */
  int64_t objects_tick[256];  /* their ticks */
  double max_pose_error;      /* against firas_object_motion_at */
  firas_arm_state_fixed_t last;
  int64_t answer_tick; /* tick to answer at the next wait (-1: none) */
  int waits, dup_sent;  /* plant_node_duplicate_answer's controller */
  int faults_seen;      /* every state's faults, or-ed */
  int64_t lose_tick;    /* lossy controller: its first answer to it is lost */
  int64_t silent_from;  /* ... and no answer from this state on */
  int copies[32];       /* states published per tick (ticks < 32) */
} fake_t;

static int fake_publish(void *ctx, const char *ch, const void *buf, int len)
{
  fake_t *f = ctx;
  if (strcmp(ch, "T/ARM_STATE") == 0) {
    ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &f->last), FIRAS_OK);
    f->states++;
    f->answer_tick = f->last.tick;
    f->faults_seen |= f->last.faults;
    if (f->last.tick >= 0 && f->last.tick < 32)
      f->copies[f->last.tick]++;
  } else if (strcmp(ch, "T/OBJECTS") == 0) {
    static firas_poses_msg_t m;
    ck_assert_int_eq(firas_objects_decode_fixed(buf, len, &m), FIRAS_OK);
    ck_assert_int_eq(m.poses.num_objects, sc.num_objects);
    ck_assert_int_eq(m.utime, m.tick * 1000);
    if (f->objects < 256)
      f->objects_tick[f->objects] = m.tick;
    f->objects++;
    double d[3];
    firas_object_motion_at(&sc.objects[0], m.tick * sc.sim.dt_s, d, NULL, NULL);
    for (int i = 0; i < 3; i++)
      f->max_pose_error = fmax(f->max_pose_error, fabs(d[i] - m.poses.displacement[0][i]));
  } else {
    ck_assert_str_eq(ch, "T/SCENARIO");
    f->scenarios++;
  }
  return 0;
}

/* The controller: answers each state at once; before the first good answer
 * it sends one command of the wrong size (dropped, counted). */
static int fake_wait(void *ctx, int64_t timeout_ns)
{
  (void)timeout_ns;
  fake_t *f = ctx;
  if (f->answer_tick < 0)
    return 0;
  double tau[FIRAS_MAX_JOINTS] = {0};
  firas_arm_command_t c = {.tick = f->answer_tick, .num_joints = sc.num_joints,
                           .tau = tau, .run_id = f->last.run_id, .instance_id = 1};
  uint8_t buf[512];
  if (!f->bad_sent) {
    c.num_joints = sc.num_joints - 1;
    f->bad_sent = 1;
  } else
    f->answer_tick = -1;
  int len = firas_arm_command_t_encode(buf, 0, sizeof buf, &c);
  plant_node_on_command(f->node, buf, len);
  return 1;
}

static int never(void) { return 0; }

START_TEST(plant_node_lockstep)
{
  load();
  static fake_t f;
  f.answer_tick = -1;
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = &f, .wait = fake_wait,
                         .publish = fake_publish, .stopping = never};
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.010};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &f.node),
                   FIRAS_OK);
  ck_assert_int_eq(plant_node_run(f.node), FIRAS_OK);
  /* State 0, then one per step up to the 10th (10 ms at dt 1 ms). */
  ck_assert_int_eq(f.states, 11);
  ck_assert_int_eq(f.last.tick, 10);
  ck_assert_int_eq(f.last.commands_applied, 10);
  ck_assert_int_eq(f.last.commands_dropped, 1);
  ck_assert_int_eq(f.last.faults, 0);
  ck_assert_int_eq(f.scenarios, 1);
  plant_node_destroy(f.node);
}
END_TEST

/* A controller slow to start: silent at the first wait (the plant offers
 * state 0 again), then it answers state 0 once per copy it got, the
 * second answer arriving after the plant moved on; then each state. */
static void send_tick(fake_t *f, int64_t tick)
{
  double tau[FIRAS_MAX_JOINTS] = {0};
  firas_arm_command_t c = {.tick = tick, .num_joints = sc.num_joints, .tau = tau,
                           .run_id = f->last.run_id, .instance_id = 1};
  uint8_t buf[512];
  int len = firas_arm_command_t_encode(buf, 0, sizeof buf, &c);
  plant_node_on_command(f->node, buf, len);
}

static int fake_wait_duplicate(void *ctx, int64_t timeout_ns)
{
  (void)timeout_ns;
  fake_t *f = ctx;
  if (f->waits++ < 2) { /* silent past the plant's wait for a first command */
    struct timespec t = {0, (long)(PLANT_RESEND_NS + 5000000)};
    if (f->waits == 1)
      nanosleep(&t, NULL);
    return 0;
  }
  if (f->answer_tick < 0)
    return 0;
  if (f->answer_tick == 1 && !f->dup_sent) {
    send_tick(f, 0); /* the late answer to state 0's second copy */
    f->dup_sent = 1;
  }
  send_tick(f, f->answer_tick);
  f->answer_tick = -1;
  return 1;
}

START_TEST(plant_node_duplicate_answer)
{
  load();
  static fake_t f;
  f.answer_tick = -1;
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = &f, .wait = fake_wait_duplicate,
                         .publish = fake_publish, .stopping = never};
  /* a silence limit shorter than the slow start: it counts only once
   * control began */
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.010, .silence_s = 0.010};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &f.node),
                   FIRAS_OK);
  ck_assert_int_eq(plant_node_run(f.node), FIRAS_OK);
  ck_assert_int_eq(f.dup_sent, 1);
  ck_assert_int_eq(f.states, 12); /* state 0 twice, then 1..10 */
  ck_assert_int_eq(f.last.commands_applied, 10);
  ck_assert_int_eq(f.last.commands_dropped, 0); /* a duplicate is no fault */
  ck_assert_int_eq(f.last.faults, 0);
  plant_node_destroy(f.node);
}
END_TEST

/* A lossy controller: answers each state at once, but its first answer to
 * state lose_tick is lost, and from state silent_from on it says nothing. */
static int fake_wait_lossy(void *ctx, int64_t timeout_ns)
{
  (void)timeout_ns;
  fake_t *f = ctx;
  if (f->answer_tick < 0 || f->answer_tick >= f->silent_from)
    return 0;
  if (f->answer_tick == f->lose_tick && f->copies[f->lose_tick] == 1) {
    f->answer_tick = -1; /* lost on the bus */
    return 1;
  }
  send_tick(f, f->answer_tick);
  f->answer_tick = -1;
  return 1;
}

static firas_status_t run_lossy(fake_t *f, double silence_s)
{
  load();
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = f, .wait = fake_wait_lossy,
                         .publish = fake_publish, .stopping = never};
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.010,
                              .silence_s = silence_s};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &f->node),
                   FIRAS_OK);
  firas_status_t st = plant_node_run(f->node);
  plant_node_destroy(f->node);
  return st;
}

/* The answer to state 5 lost: the plant offers state 5 again (after
 * PLANT_RESEND_NS), takes its answer, never brakes, and goes on. */
START_TEST(plant_node_resends_lost_state)
{
  static fake_t f;
  f.answer_tick = -1, f.bad_sent = 1, f.lose_tick = 5, f.silent_from = INT64_MAX;
  ck_assert_int_eq(run_lossy(&f, 0), FIRAS_OK);
  ck_assert_int_eq(f.copies[5], 2);
  for (int k = 0; k <= 10; k++)
    if (k != 5)
      ck_assert_int_eq(f.copies[k], 1);
  ck_assert_int_eq(f.states, 12);
  ck_assert_int_eq(f.last.tick, 10);
  ck_assert_int_eq(f.last.commands_applied, 10);
  ck_assert_int_eq(f.last.commands_dropped, 0);
  ck_assert_int_eq(f.faults_seen & FIRAS_ARM_STATE_T_FAULT_WATCHDOG, 0);
}
END_TEST

/* Silent from state 4 on: state 4 offered again and again, never a step
 * nor a brake, and after silence_s the run ends (FIRAS_ERR_TIMEOUT). */
START_TEST(plant_node_silence_ends_run)
{
  static fake_t f;
  f.answer_tick = -1, f.bad_sent = 1, f.lose_tick = -1, f.silent_from = 4;
  ck_assert_int_eq(run_lossy(&f, 0.1), FIRAS_ERR_TIMEOUT);
  ck_assert_int_eq(f.last.tick, 4);
  ck_assert_int_eq(f.last.commands_applied, 4);
  ck_assert_int_gt(f.copies[4], 1);
  ck_assert_int_eq(f.copies[5], 0);
  ck_assert_int_eq(f.faults_seen & FIRAS_ARM_STATE_T_FAULT_WATCHDOG, 0);
}
END_TEST

/* OBJECTS of a lockstep plant over 100 ticks: the fake's count, the
 * moving ticks among them (51..70), the largest gap. */
static void objects_run(int moves, fake_t *f, int *moving, int *max_gap)
{
  load();
  firas_object_spec_t *o = &sc.objects[sc.num_objects++];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "mover");
  o->num_primitives = 1;
  o->primitives[0].type = FIRAS_PRIM_SPHERE;
  o->primitives[0].pose.xyz[0] = 2.0;
  o->primitives[0].size[0] = o->primitives[0].size[1] = o->primitives[0].size[2] = 0.05;
  o->eta = 0.01, o->influence = 0.1;
  if (moves)
    o->motion = (firas_motion_spec_t){.kind = FIRAS_MOTION_LINEAR, .velocity = {0, 0.5, 0},
                                      .start_s = 0.05, .duration_s = 0.02};
  memset(f, 0, sizeof *f);
  f->answer_tick = -1;
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = f, .wait = fake_wait,
                         .publish = fake_publish, .stopping = never};
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.100};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &f->node), FIRAS_OK);
  ck_assert_int_eq(plant_node_run(f->node), FIRAS_OK);
  plant_node_destroy(f->node);
  *moving = *max_gap = 0;
  for (int k = 0; k < f->objects; k++) {
    const int64_t t = f->objects_tick[k];
    *moving += t >= 51 && t <= 70;
    if (k > 0)
      *max_gap = (int)fmax(*max_gap, (double)(t - f->objects_tick[k - 1]));
  }
  printf("OBJECTS (%s): %d messages in 100 ticks, %d while moving, largest gap %d ticks\n",
         moves ? "an object evolves" : "a still world", f->objects, *moving, *max_gap);
  ck_assert_int_eq(f->objects_tick[0], 0);
}

/* OBJECTS: a still world every 10 ticks; in lockstep, a world with an
 * object that evolves every tick (docs/lockstep.md: the levels wait for
 * the WORLD of each tick), the true poses. */
START_TEST(plant_node_objects_rate)
{
  static fake_t f;
  int moving, max_gap;
  objects_run(0, &f, &moving, &max_gap);
  ck_assert_int_le(max_gap, 10);
  ck_assert_int_le(f.objects, 12);
  objects_run(1, &f, &moving, &max_gap);
  ck_assert_int_eq(moving, 20);
  ck_assert_int_eq(max_gap, 1);
  ck_assert_int_ge(f.objects, 100);
  ck_assert(f.max_pose_error == 0.0);
}
END_TEST

/* ---- the run's end and the scenario on request --------------------------- */

/* A controller answering each state that also, at state `at`, hands the
 * node one other message (`extra`: a MISSION_STATUS or a request; built
 * then by `make` when it must name the run, whose id the node draws), after
 * `pause_ns` of wall time (the request: past the answer gap), and just
 * before it `pre` if any (another decision's status). */
typedef struct extra extra_t;
struct extra {
  fake_t f;
  int64_t at, pause_ns;
  uint8_t extra[256], pre[256];
  int extra_len, pre_len, sent;
  void (*intake)(plant_node_t *, const void *, int);
  void (*make)(extra_t *x);
};

static int fake_wait_extra(void *ctx, int64_t timeout_ns)
{
  extra_t *x = ctx;
  if (!x->sent && x->f.answer_tick == x->at) {
    struct timespec t = {0, (long)x->pause_ns};
    if (x->pause_ns > 0)
      nanosleep(&t, NULL);
    if (x->make)
      x->make(x);
    if (x->pre_len > 0)
      x->intake(x->f.node, x->pre, x->pre_len);
    x->intake(x->f.node, x->extra, x->extra_len);
    x->sent = 1;
  }
  x->f.bad_sent = 1; /* every answer a good one */
  return fake_wait(&x->f, timeout_ns);
}

static void run_extra(extra_t *x, double end_after_s)
{
  load();
  x->f.answer_tick = -1;
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = x, .wait = fake_wait_extra,
                         .publish = fake_publish, .stopping = never};
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.100,
                              .end_after_s = end_after_s};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &x->f.node), FIRAS_OK);
  ck_assert_int_eq(plant_node_run(x->f.node), FIRAS_OK);
  plant_node_destroy(x->f.node);
}

/* A MISSION_STATUS DONE whose last op ended at 20 ms, heard at tick 30:
 * the run stops at 20 ms + end_after 15 ms = tick 35, whenever it was heard
 * (before 100 ms of --duration); without end_after it runs to 100; HELD
 * ends at the message's utime (29 ms) + 15 ms. */
static int mission_status_of(uint8_t *buf, int cap, int8_t outcome, int64_t run_id,
                             int64_t instance_id)
{
  int8_t st[2] = {FIRAS_MISSION_STATUS_T_OP_DONE, FIRAS_MISSION_STATUS_T_OP_DONE};
  int8_t rs[2] = {1, 1};
  int32_t at[2] = {1, 1}, rp[2] = {0, 0};
  int64_t t0[2] = {0, 10000}, t1[2] = {10000, 20000};
  firas_mission_status_t m = {.utime = 29000, .sequence = 3, .outcome = outcome,
                              .current_op = -1, .failed_op = -1, .detail = "done",
                              .num_ops = 2, .op_state = st, .op_reason = rs,
                              .op_attempts = at, .op_replans = rp,
                              .op_start_utime = t0, .op_end_utime = t1,
                              .run_id = run_id, .instance_id = instance_id};
  return firas_mission_status_t_encode(buf, 0, cap, &m);
}

/* Whose MISSION_STATUS: a decision of no run yet (run_id 0: it heard no
 * status), of the node's run, or of another (a replayed log's). */
enum { NO_RUN, THIS_RUN, OTHER_RUN };
typedef struct {
  int8_t outcome;
  int run;
  int64_t instance; /* 0: nothing said */
} said_t;

/* One case: what `pre` and then the status itself say, heard at state 30,
 * with --end-after end_after_s; the tick the run stopped at. */
typedef struct {
  const char *what;
  said_t pre, said;
  double end_after_s;
  int64_t tick;
} mission_case_t;

static const mission_case_t *g_case;

static int64_t run_of(const extra_t *x, int run)
{
  return run == THIS_RUN ? x->f.last.run_id : run == OTHER_RUN ? 0x1234567 : 0;
}

static void make_case(extra_t *x)
{
  const said_t *pre = &g_case->pre, *said = &g_case->said;
  if (pre->instance)
    x->pre_len = mission_status_of(x->pre, sizeof x->pre, pre->outcome, run_of(x, pre->run),
                                   pre->instance);
  x->extra_len = mission_status_of(x->extra, sizeof x->extra, said->outcome,
                                   run_of(x, said->run), said->instance);
  ck_assert_int_gt(x->extra_len, 0);
}

START_TEST(plant_node_end_after_mission)
{
  const int8_t done = FIRAS_MISSION_STATUS_T_OUTCOME_DONE;
  const int8_t running = FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING;
  static const mission_case_t cases[] = {
      {"DONE, its last op ended at 20 ms: 20 ms + 15 ms", {0}, {done, NO_RUN, 0xdec1}, 0.015,
       35},
      {"HELD: when decision said so (the message's utime, 29 ms), not at the last op's end",
       {0}, {FIRAS_MISSION_STATUS_T_OUTCOME_HELD, NO_RUN, 0xdec1}, 0.015, 44},
      {"still running: no end", {0}, {running, NO_RUN, 0xdec1}, 0.015, 100},
      {"not asked to end the run", {0}, {done, NO_RUN, 0xdec1}, 0, 100},
      {"another run's DONE (a replayed log's)", {0}, {done, OTHER_RUN, 0xdec1}, 0.015, 100},
      {"a decision of no run (a replayed log's first seconds) heard first takes no binding",
       {running, NO_RUN, 0xdec0}, {done, THIS_RUN, 0xdec1}, 0.015, 35},
      {"this run's decision heard: a second's FAILED of no run (never addressed)",
       {running, THIS_RUN, 0xdec1}, {FIRAS_MISSION_STATUS_T_OUTCOME_FAILED, NO_RUN, 0xdec2},
       0.015, 100},
  };
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    static extra_t x;
    memset(&x, 0, sizeof x);
    g_case = &cases[k];
    x.at = 30, x.intake = plant_node_on_mission, x.make = make_case;
    run_extra(&x, cases[k].end_after_s);
    ck_assert_int_eq(x.sent, 1);
    ck_assert_msg(x.f.last.tick == cases[k].tick, "%s: stopped at tick %lld, not %lld",
                  cases[k].what, (long long)x.f.last.tick, (long long)cases[k].tick);
  }
}
END_TEST

/* A SCENARIO_REQUEST at state 5 (60 ms after the start's SCENARIO, past
 * the answer gap): a second SCENARIO in a run far shorter than the 1 s
 * period; a malformed request is dropped and answers nothing. */
START_TEST(plant_node_scenario_on_request)
{
  static extra_t x;
  memset(&x, 0, sizeof x);
  x.at = 5, x.pause_ns = 60000000, x.intake = plant_node_on_scenario_request;
  firas_scenario_request_t rq = {.utime = 0, .requester = "test"};
  x.extra_len = firas_scenario_request_t_encode(x.extra, 0, sizeof x.extra, &rq);
  ck_assert_int_gt(x.extra_len, 0);
  run_extra(&x, 0);
  ck_assert_int_eq(x.sent, 1);
  ck_assert_int_eq(x.f.scenarios, 2);
  memset(&x, 0, sizeof x);
  x.at = 5, x.pause_ns = 60000000, x.intake = plant_node_on_scenario_request;
  x.extra_len = firas_scenario_request_t_encode(x.extra, 0, sizeof x.extra, &rq) - 1;
  run_extra(&x, 0);
  ck_assert_int_eq(x.f.scenarios, 1);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"plant_node", "plant_node", 60, NULL, NULL,
     {FIRAS_TEST(plant_node_lockstep), FIRAS_TEST(plant_node_duplicate_answer),
      FIRAS_TEST(plant_node_resends_lost_state), FIRAS_TEST(plant_node_silence_ends_run),
      FIRAS_TEST(plant_node_objects_rate), FIRAS_TEST(plant_node_end_after_mission),
      FIRAS_TEST(plant_node_scenario_on_request)}},
    {NULL}};
