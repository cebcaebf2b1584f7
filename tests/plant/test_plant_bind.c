/* The plant's binding of one controller to the arm (plant/node.h), driven
 * through a fake plant_io_t and judged from the ARM_STATEs it published:
 * the first controller is granted the arm; another instance's or another
 * run's commands are dropped, counted (foreign_commands, FAULT_FOREIGN)
 * and change nothing; a newcomer takes over only once the holder has been
 * silent for the watchdog time and the arm braked; each plant its own run
 * id. */
#include "check_main.h"
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "firas/bus.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "node.h"

#define HOLDER 0x1111
#define INTRUDER 0x2222
#define TICKS 40

static firas_scenario_t sc;

typedef struct {
  plant_node_t *node;
  firas_arm_state_fixed_t last;
  int64_t answer_tick;     /* state to answer (-1: answered) */
  double q[TICKS + 1][FIRAS_MAX_JOINTS];
  int64_t holder[TICKS + 1];
  int32_t faults[TICKS + 1];
  int states, foreign_flags, braked_states;
  /* the intruder: 0 none, 1 same run other instance, 2 other run id */
  int intruder;
  int64_t holder_silent_from; /* the holder answers ticks below this */
} fake_t;

static void load(void)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(firas_scenario_load(FIRAS_SCENARIO_DIR "/theta4.json", &sc,
                                       err, sizeof err), FIRAS_OK);
}

static int fake_publish(void *ctx, const char *ch, const void *buf, int len)
{
  fake_t *f = ctx;
  if (strcmp(ch, "T/ARM_STATE") != 0)
    return 0;
  ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &f->last), FIRAS_OK);
  const int64_t t = f->last.tick;
  ck_assert_int_le(t, TICKS);
  memcpy(f->q[t], f->last.q, sizeof(double) * (size_t)sc.num_joints);
  f->holder[t] = f->last.holder_id;
  f->faults[t] = f->last.faults;
  f->states++;
  f->foreign_flags += (f->last.faults & FIRAS_ARM_STATE_T_FAULT_FOREIGN) != 0;
  f->braked_states += (f->last.faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG) != 0;
  f->answer_tick = t;
  return 0;
}

static void send(fake_t *f, int64_t instance, int64_t run_id, double tau0)
{
  double tau[FIRAS_MAX_JOINTS] = {tau0};
  firas_arm_command_t c = {.tick = f->last.tick, .num_joints = sc.num_joints,
                           .tau = tau, .run_id = run_id, .instance_id = instance};
  uint8_t buf[512];
  int len = firas_arm_command_t_encode(buf, 0, sizeof buf, &c);
  plant_node_on_command(f->node, buf, len);
}

/* The holder answers each state with 0 N.m (until holder_silent_from),
 * then the intruder its own 40 N.m on joint 1 with the right tick: sent
 * after the holder's, it would replace it if the plant took it. */
static int fake_wait(void *ctx, int64_t timeout_ns)
{
  fake_t *f = ctx;
  if (f->answer_tick < 0) {
    struct timespec ts = {0, (long)(timeout_ns < 1000000 ? timeout_ns : 1000000)};
    nanosleep(&ts, NULL);
    return 0;
  }
  if (f->last.tick < f->holder_silent_from)
    send(f, HOLDER, f->last.run_id, 0.0);
  if (f->intruder == 1)
    send(f, INTRUDER, f->last.run_id, 40.0);
  else if (f->intruder == 2)
    send(f, HOLDER, f->last.run_id ^ 0x5a5a, 40.0); /* an old run's */
  f->answer_tick = -1;
  return 1;
}

/* A lockstep plant no valid command reaches never steps: the test stops it
 * after a few copies of state 0. */
static int g_stop_after; /* states (0: never) */
static fake_t *g_fake;
static int stop_after(void) { return g_stop_after > 0 && g_fake->states >= g_stop_after; }

/* A lockstep run of the node, `silence_s` (0: the default) its silence
 * limit, `want` what plant_node_run must return. */
static void run_until(fake_t *f, int intruder, int64_t silent_from, double silence_s,
                      firas_status_t want)
{
  memset(f, 0, sizeof *f);
  g_fake = f;
  g_stop_after = silent_from == 0 ? 5 : 0;
  f->answer_tick = -1;
  f->intruder = intruder;
  f->holder_silent_from = silent_from;
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = f, .wait = fake_wait, .publish = fake_publish,
                         .stopping = stop_after};
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = TICKS * 0.001,
                              .silence_s = silence_s};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &f->node), FIRAS_OK);
  ck_assert_int_eq(plant_node_run(f->node), want);
  ck_assert_int_eq(f->last.run_id, plant_node_run_id(f->node));
  plant_node_destroy(f->node);
}

static void run(fake_t *f, int intruder, int64_t silent_from)
{
  run_until(f, intruder, silent_from, 0, FIRAS_OK);
}

/* Another instance answering every state, 40 N.m on joint 1: the same q at
 * every tick as without it, each of its commands counted and flagged. */
START_TEST(plant_bind_foreign_instance)
{
  load();
  static fake_t alone, with;
  run(&alone, 0, TICKS + 1);
  run(&with, 1, TICKS + 1);
  ck_assert_int_eq(with.states, TICKS + 1);
  for (int t = 0; t <= TICKS; t++)
    ck_assert_msg(memcmp(alone.q[t], with.q[t], sizeof(double) * (size_t)sc.num_joints) == 0,
                  "tick %d: q differs with the intruder", t);
  ck_assert_int_eq(with.holder[0], 0); /* none before the first command */
  for (int t = 1; t <= TICKS; t++) {
    ck_assert_int_eq(with.holder[t], HOLDER);
    ck_assert(with.faults[t] & FIRAS_ARM_STATE_T_FAULT_FOREIGN);
  }
  ck_assert_int_eq(with.last.foreign_commands, TICKS);
  ck_assert_int_eq(with.last.commands_dropped, 0);
  ck_assert_int_eq(with.last.commands_applied, TICKS);
  ck_assert_int_eq(alone.foreign_flags, 0);
  ck_assert_int_eq(alone.last.foreign_commands, 0);
}
END_TEST

/* Another run's commands (a replayed log's run id) change nothing either. */
START_TEST(plant_bind_foreign_run)
{
  load();
  static fake_t alone, with;
  run(&alone, 0, TICKS + 1);
  run(&with, 2, TICKS + 1);
  for (int t = 0; t <= TICKS; t++)
    ck_assert(memcmp(alone.q[t], with.q[t], sizeof(double) * (size_t)sc.num_joints) == 0);
  ck_assert_int_eq(with.last.foreign_commands, TICKS);
  ck_assert_int_eq(with.last.holder_id, HOLDER);
  ck_assert_int_eq(with.last.commands_dropped, 0);
}
END_TEST

/* The holder goes silent after tick 10 while the intruder keeps answering.
 * In lockstep sim time waits for the holder and the arm is never braked,
 * so nobody takes over by racing it: the intruder stays refused, state 10
 * is offered again, and the holder's silence ends the run (the silence
 * limit). In real time a new controller takes over after the watchdog's
 * brake: run.kill_execution restarts execution and judges that from the
 * log. */
START_TEST(plant_bind_no_takeover_in_lockstep)
{
  load();
  static fake_t f;
  run_until(&f, 1, 10, 0.3, FIRAS_ERR_TIMEOUT);
  ck_assert_int_eq(f.last.tick, 10);
  for (int t = 1; t <= 10; t++)
    ck_assert_int_eq(f.holder[t], HOLDER);
  ck_assert_int_eq(f.last.holder_id, HOLDER);
  ck_assert_int_eq(f.last.commands_applied, 10);
  ck_assert_int_ge(f.last.foreign_commands, 1 + 10); /* ticks 0..10, refused */
  ck_assert_int_eq(f.last.faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG, 0);
}
END_TEST

/* A restarted plant is another run: a new run id, never 0. */
START_TEST(plant_bind_new_run_id)
{
  load();
  static fake_t a, b;
  run(&a, 0, TICKS + 1);
  run(&b, 0, TICKS + 1);
  ck_assert(a.last.run_id != 0 && b.last.run_id != 0);
  ck_assert(a.last.run_id != b.last.run_id);
  /* the old run's holder cannot drive the new plant with the old run id */
  static fake_t c;
  run(&c, 2, 0);
  ck_assert_int_eq(c.last.holder_id, 0);
  ck_assert_int_eq(c.last.commands_applied, 0);
  ck_assert_int_eq(c.last.tick, 0); /* never stepped */
  ck_assert_int_ge(c.last.foreign_commands, c.states - 1);
  ck_assert_int_gt(c.last.foreign_commands, 0);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"plant_bind", "plant_bind", 60, NULL, NULL,
     {FIRAS_TEST(plant_bind_foreign_instance), FIRAS_TEST(plant_bind_foreign_run),
      FIRAS_TEST(plant_bind_no_takeover_in_lockstep), FIRAS_TEST(plant_bind_new_run_id)}},
    {NULL}};
