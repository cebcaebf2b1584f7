/* The bus library's no-allocation decoders against lcm-gen's own: random
 * messages encoded by lcm-gen decode to the same fields, truncated and
 * garbled buffers are refused, nothing allocates. Also the skeleton's
 * pieces that need no process: channels, state names, exit codes, flag
 * table, drop-log rule. Linked with --wrap=malloc/calloc/realloc. */
#include "check_main.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/guard.h"
#include "firas/proc.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_action_status_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

extern long alloc_counter; /* tests/alloc_counter.c */

#define TRIALS 2000

static uint64_t rnd64(void)
{
  return ((uint64_t)mrand48() << 32) ^ (uint32_t)mrand48();
}

/* Any bit pattern: NaNs, infinities, subnormals too. */
static double rnd_double(void)
{
  uint64_t u = rnd64();
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

static int same_doubles(const double *a, const double *b, int n)
{
  return n == 0 || memcmp(a, b, sizeof(double) * (size_t)n) == 0;
}

static int same_double(double a, double b) { return same_doubles(&a, &b, 1); }

static double g_q[FIRAS_MAX_JOINTS], g_qd[FIRAS_MAX_JOINTS],
    g_tau[FIRAS_MAX_JOINTS];

static firas_arm_state_t random_state(void)
{
  int n = (int)(lrand48() % (FIRAS_MAX_JOINTS + 1));
  for (int i = 0; i < n; i++) {
    g_q[i] = rnd_double();
    g_qd[i] = rnd_double();
    g_tau[i] = rnd_double();
  }
  firas_arm_state_t m = {
      .utime = (int64_t)rnd64(), .tick = (int64_t)rnd64(), .num_joints = n,
      .q = g_q, .qd = g_qd, .tau = g_tau, .faults = (int32_t)mrand48(),
      .commands_applied = (int64_t)rnd64(),
      .commands_dropped = (int64_t)rnd64(),
      .deadline_misses = (int64_t)rnd64(),
      .num_contacts = (int32_t)mrand48(), .max_penetration = rnd_double(),
      .min_distance = rnd_double(), .closest_link = (int32_t)mrand48(),
      .closest_object = (int32_t)mrand48(), .run_id = (int64_t)rnd64(),
      .holder_id = (int64_t)rnd64(), .foreign_commands = (int64_t)rnd64()};
  return m;
}

static void assert_state_eq(const firas_arm_state_t *a,
                            const firas_arm_state_fixed_t *b)
{
  ck_assert_int_eq(a->utime, b->utime);
  ck_assert_int_eq(a->tick, b->tick);
  ck_assert_int_eq(a->num_joints, b->num_joints);
  ck_assert(same_doubles(a->q, b->q, a->num_joints));
  ck_assert(same_doubles(a->qd, b->qd, a->num_joints));
  ck_assert(same_doubles(a->tau, b->tau, a->num_joints));
  ck_assert_int_eq(a->faults, b->faults);
  ck_assert_int_eq(a->commands_applied, b->commands_applied);
  ck_assert_int_eq(a->commands_dropped, b->commands_dropped);
  ck_assert_int_eq(a->deadline_misses, b->deadline_misses);
  ck_assert_int_eq(a->num_contacts, b->num_contacts);
  ck_assert(same_double(a->max_penetration, b->max_penetration));
  ck_assert(same_double(a->min_distance, b->min_distance));
  ck_assert_int_eq(a->closest_link, b->closest_link);
  ck_assert_int_eq(a->closest_object, b->closest_object);
  ck_assert_int_eq(a->run_id, b->run_id);
  ck_assert_int_eq(a->holder_id, b->holder_id);
  ck_assert_int_eq(a->foreign_commands, b->foreign_commands);
}

START_TEST(arm_state_matches_lcm_gen)
{
  srand48(11);
  static uint8_t buf[4096];
  for (int t = 0; t < TRIALS; t++) {
    firas_arm_state_t m = random_state();
    int len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m);
    ck_assert_int_gt(len, 0);
    firas_arm_state_t ref;
    ck_assert_int_eq(firas_arm_state_t_decode(buf, 0, len, &ref), len);
    firas_arm_state_fixed_t got;
    long a0 = alloc_counter;
    firas_status_t st0 = firas_arm_state_decode_fixed(buf, len, &got);
    long allocs = alloc_counter - a0; /* before any ck_assert: they allocate */
    ck_assert_int_eq(st0, FIRAS_OK);
    ck_assert_int_eq(allocs, 0);
    assert_state_eq(&ref, &got);
    firas_arm_state_t_decode_cleanup(&ref);
    /* Trailing bytes are ignored, as lcm-gen does. */
    ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len + 3, &got), FIRAS_OK);
    /* Every truncation is refused, by both. */
    for (int cut = 0; cut < len; cut++) {
      ck_assert_int_lt(firas_arm_state_t_decode(buf, 0, cut, &ref), 0);
      firas_status_t st = firas_arm_state_decode_fixed(buf, cut, &got);
      ck_assert_int_eq(st, FIRAS_ERR_SIZE);
    }
  }
}
END_TEST

/* Moved from tests/execution/test_exec.c (exec_decode_arm_state is now the bus
 * library's decoder): one hand-made state, NaN and extremes included. */
START_TEST(arm_state_example)
{
  double q[4] = {0.1, -0.2, 0.3, 1e300}, qd[4] = {1, 2, 3, 4},
         tau[4] = {-1, -2, -3, NAN};
  firas_arm_state_t m = {.utime = 123456, .tick = 789, .num_joints = 4, .q = q,
                         .qd = qd, .tau = tau, .faults = 3, .commands_applied = 11,
                         .commands_dropped = 22, .deadline_misses = 33,
                         .num_contacts = 2, .max_penetration = 0.0015,
                         .min_distance = -0.001, .closest_link = 3,
                         .closest_object = 1};
  unsigned char buf[4096];
  int len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m);
  ck_assert_int_gt(len, 0);
  firas_arm_state_fixed_t s;
  const long allocs0 = alloc_counter;
  firas_status_t rc = firas_arm_state_decode_fixed(buf, len, &s);
  const long allocs = alloc_counter - allocs0;
  ck_assert_int_eq(rc, FIRAS_OK);
  ck_assert_int_eq(allocs, 0);
  ck_assert_int_eq(s.utime, 123456);
  ck_assert_int_eq(s.tick, 789);
  ck_assert_int_eq(s.num_joints, 4);
  for (int j = 0; j < 3; j++) {
    ck_assert_double_eq(s.q[j], q[j]);
    ck_assert_double_eq(s.qd[j], qd[j]);
    ck_assert_double_eq(s.tau[j], tau[j]);
  }
  ck_assert(isnan(s.tau[3]));
  ck_assert_int_eq(s.faults, 3);
  ck_assert_int_eq(s.commands_applied, 11);
  ck_assert_int_eq(s.commands_dropped, 22);
  ck_assert_int_eq(s.deadline_misses, 33);
  ck_assert_int_eq(s.num_contacts, 2);
  ck_assert_double_eq(s.max_penetration, 0.0015);
  ck_assert_double_eq(s.min_distance, -0.001);
  ck_assert_int_eq(s.closest_link, 3);
  ck_assert_int_eq(s.closest_object, 1);
  /* truncated anywhere: rejected */
  for (int l = 0; l < len; l++)
    ck_assert_int_eq(firas_arm_state_decode_fixed(buf, l, &s), FIRAS_ERR_SIZE);
  /* another type: fingerprint mismatch */
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  int tl = firas_exec_task_t_encode(buf, 0, sizeof buf, &t);
  ck_assert_int_eq(firas_arm_state_decode_fixed(buf, tl, &s), FIRAS_ERR_INVALID_ARG);
  /* too many joints for fixed storage */
  double big[40] = {0};
  firas_arm_state_t m2 = {.utime = 1, .tick = 1, .num_joints = 40, .q = big,
                          .qd = big, .tau = big};
  len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m2);
  ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &s), FIRAS_ERR_SIZE);
  ck_assert_int_eq(s.num_joints, 40);
}
END_TEST

START_TEST(arm_command_matches_lcm_gen)
{
  srand48(12);
  static uint8_t buf[4096];
  for (int t = 0; t < TRIALS; t++) {
    int n = (int)(lrand48() % (FIRAS_MAX_JOINTS + 1));
    for (int i = 0; i < n; i++)
      g_tau[i] = rnd_double();
    firas_arm_command_t m = {.utime = (int64_t)rnd64(), .tick = (int64_t)rnd64(),
                             .num_joints = n, .tau = g_tau,
                             .task_id = (int64_t)rnd64(), .run_id = (int64_t)rnd64(),
                             .instance_id = (int64_t)rnd64()};
    int len = firas_arm_command_t_encode(buf, 0, sizeof buf, &m);
    firas_arm_command_t ref;
    ck_assert_int_eq(firas_arm_command_t_decode(buf, 0, len, &ref), len);
    firas_arm_command_fixed_t got;
    long a0 = alloc_counter;
    firas_status_t st0 = firas_arm_command_decode_fixed(buf, len, &got);
    long allocs = alloc_counter - a0;
    ck_assert_int_eq(st0, FIRAS_OK);
    ck_assert_int_eq(allocs, 0);
    ck_assert_int_eq(got.utime, ref.utime);
    ck_assert_int_eq(got.tick, ref.tick);
    ck_assert_int_eq(got.num_joints, ref.num_joints);
    ck_assert(same_doubles(got.tau, ref.tau, n));
    ck_assert_int_eq(got.task_id, ref.task_id);
    ck_assert_int_eq(got.run_id, ref.run_id);
    ck_assert_int_eq(got.instance_id, ref.instance_id);
    firas_arm_command_t_decode_cleanup(&ref);
    for (int cut = 0; cut < len; cut++) {
      ck_assert_int_lt(firas_arm_command_t_decode(buf, 0, cut, &ref), 0);
      ck_assert_int_eq(firas_arm_command_decode_fixed(buf, cut, &got),
                       FIRAS_ERR_SIZE);
      /* Fields before the cut are there, the unreached ones marked. */
      if (cut < 24)
        ck_assert_int_eq(got.tick, FIRAS_DECODE_NO_TICK);
      else
        ck_assert_int_eq(got.tick, m.tick);
      if (cut < 28)
        ck_assert_int_eq(got.num_joints, FIRAS_DECODE_NO_JOINTS);
      else
        ck_assert_int_eq(got.num_joints, n);
    }
  }
}
END_TEST

START_TEST(garbled_refused)
{
  srand48(13);
  static uint8_t buf[4096];
  firas_arm_state_t m = random_state();
  int len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m);
  firas_arm_state_fixed_t got;
  firas_arm_command_fixed_t cmd;
  /* An arm_state_t is not an arm_command_t, and the reverse. */
  ck_assert_int_eq(firas_arm_command_decode_fixed(buf, len, &cmd),
                   FIRAS_ERR_INVALID_ARG);
  for (int bit = 0; bit < 64; bit++) {
    buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    firas_arm_state_t ref;
    ck_assert_int_lt(firas_arm_state_t_decode(buf, 0, len, &ref), 0);
    ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &got),
                     FIRAS_ERR_INVALID_ARG);
    buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
  }
  ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &got), FIRAS_OK);
  ck_assert_int_eq(firas_arm_state_decode_fixed(NULL, len, &got),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_arm_state_decode_fixed(buf, -1, &got),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, NULL),
                   FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* A count beyond the fixed storage: lcm-gen would malloc it; here it is
 * refused with num_joints set, even when the buffer holds the arrays. */
START_TEST(num_joints_out_of_range)
{
  static double big[64];
  static uint8_t buf[8192];
  const int32_t counts[] = {FIRAS_MAX_JOINTS + 1, 64, -1};
  for (int k = 0; k < 3; k++) {
    firas_arm_state_t m = {.num_joints = counts[k] < 0 ? 0 : counts[k],
                           .q = big, .qd = big, .tau = big, .tick = 42};
    int len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m);
    int32_t be = (int32_t)__builtin_bswap32((uint32_t)counts[k]);
    memcpy(buf + 24, &be, 4); /* num_joints after hash, utime, tick */
    firas_arm_state_fixed_t got;
    ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &got),
                     FIRAS_ERR_SIZE);
    ck_assert_int_eq(got.num_joints, counts[k]);
    ck_assert_int_eq(got.tick, 42);
  }
}
END_TEST

START_TEST(channels_and_names)
{
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "run1/"), FIRAS_OK);
  ck_assert_str_eq(ch.arm_state, "run1/ARM_STATE");
  ck_assert_str_eq(ch.arm_command, "run1/ARM_COMMAND");
  ck_assert_str_eq(ch.exec_task, "run1/EXEC_TASK");
  ck_assert_str_eq(ch.exec_status, "run1/EXEC_STATUS");
  ck_assert_str_eq(ch.scenario, "run1/SCENARIO");
  ck_assert_str_eq(ch.action, "run1/ACTION");
  ck_assert_str_eq(ch.action_status, "run1/ACTION_STATUS");
  ck_assert_int_eq(firas_channels_make(&ch, NULL), FIRAS_OK);
  ck_assert_str_eq(ch.arm_state, "ARM_STATE");
  char longp[200];
  memset(longp, 'x', sizeof longp - 1);
  longp[sizeof longp - 1] = '\0';
  ck_assert_int_eq(firas_channels_make(&ch, longp), FIRAS_ERR_INVALID_ARG);
  ck_assert_str_eq(ch.arm_state, "");
  ck_assert_str_eq(firas_exec_state_name(FIRAS_EXEC_STATUS_T_IDLE), "IDLE");
  ck_assert_str_eq(firas_exec_state_name(FIRAS_EXEC_STATUS_T_MOVING), "MOVING");
  ck_assert_str_eq(firas_exec_state_name(FIRAS_EXEC_STATUS_T_REACHED), "REACHED");
  ck_assert_str_eq(firas_exec_state_name(FIRAS_EXEC_STATUS_T_STALLED), "STALLED");
  ck_assert_str_eq(firas_exec_state_name(FIRAS_EXEC_STATUS_T_FAULT), "FAULT");
  ck_assert_str_eq(firas_action_state_name(FIRAS_ACTION_STATUS_T_STATE_LOCKED), "LOCKED");
  ck_assert_str_eq(firas_action_state_name(99), "?");
  ck_assert_str_eq(firas_action_reason_name(FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED),
                   "STALLED_UNRESOLVED");
  ck_assert_str_eq(firas_action_reason_name(FIRAS_ACTION_STATUS_T_REASON_SUPERSEDED),
                   "SUPERSEDED");
  ck_assert_str_eq(firas_action_reason_name(-1), "?");
  ck_assert_str_eq(firas_exec_state_name(FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL),
                   "NOT_IN_CONTROL");
  ck_assert_str_eq(firas_exec_state_name(6), "?");
  ck_assert_str_eq(firas_exec_state_name(-1), "?");
}
END_TEST

START_TEST(exit_codes)
{
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_OK), 0);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_INVALID_ARG), 2);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_SCENARIO), 2);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_IO), 2);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_UNSTABLE), 3);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_LCM), 1);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_NOMEM), 1);
}
END_TEST

/* Parses argv (a NULL-ended list) against a small program. */
static firas_status_t parse(firas_proc_t *p, long *every, double *wd, int *sw,
                            const char **name, char **argv)
{
  const firas_flag_t flags[] = {
      {.name = "every", .kind = FIRAS_FLAG_INT, .out = every, .min = 1,
       .max = 100, .expected = "an integer in 1..100"},
      {.name = "watchdog-ms", .kind = FIRAS_FLAG_DOUBLE, .out = wd, .min = 0,
       .max = HUGE_VAL, .min_exclusive = 1, .expected = "a positive number"},
      {.name = "plain", .kind = FIRAS_FLAG_SWITCH, .out = sw, .value = 7},
      {.name = "name", .kind = FIRAS_FLAG_STRING, .out = name},
      {0}};
  const firas_proc_spec_t spec = {.program = "test-bus", .usage = "usage\n",
                                  .common = FIRAS_PROC_SCENARIO_REQUIRED |
                                            FIRAS_PROC_BUS,
                                  .flags = flags, .max_args = 1};
  int argc = 0;
  while (argv[argc])
    argc++;
  return firas_proc_parse(&spec, argc, argv, p);
}

#define ARGV(...) ((char *[]){"test-bus", __VA_ARGS__, NULL})

START_TEST(flag_table)
{
  firas_proc_t p;
  long every = 10;
  double wd = -1;
  int sw = 0;
  const char *name = NULL;
  ck_assert_int_eq(parse(&p, &every, &wd, &sw, &name,
                         ARGV("--scenario", "s.json", "--every=5",
                              "--watchdog-ms", "2.5", "--plain", "--name", "x",
                              "--prefix", "P/", "--lcm-url", "memq://", "arg")),
                   FIRAS_OK);
  ck_assert_str_eq(p.scenario, "s.json");
  ck_assert_int_eq(every, 5);
  ck_assert(wd == 2.5);
  ck_assert_int_eq(sw, 7);
  ck_assert_str_eq(name, "x");
  ck_assert_str_eq(p.ch.exec_status, "P/EXEC_STATUS");
  ck_assert_str_eq(p.lcm_url, "memq://");
  ck_assert_int_eq(p.num_args, 1);
  ck_assert_str_eq(p.args[0], "arg");
  ck_assert_int_eq(p.exit_now, 0);
  /* Errors (one line on stderr each). */
  const char *bad[][3] = {{"--every", "0", NULL},     {"--every", "1.5", NULL},
                          {"--every", "101", NULL},   {"--watchdog-ms", "0", NULL},
                          {"--watchdog-ms", "nan", NULL},
                          {"--watchdog-ms", "1s", NULL},
                          {"--bogus", NULL, NULL},    {"--every", NULL, NULL},
                          {"a", "b", NULL}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    char *argv[] = {"test-bus", "--scenario", "s", (char *)bad[k][0],
                    (char *)bad[k][1], NULL};
    int argc = bad[k][1] ? 5 : 4;
    argv[argc] = NULL;
    ck_assert_msg(parse(&p, &every, &wd, &sw, &name, argv) ==
                      FIRAS_ERR_INVALID_ARG, "accepted %s %s", bad[k][0],
                  bad[k][1] ? bad[k][1] : "");
  }
  ck_assert_int_eq(parse(&p, &every, &wd, &sw, &name, ARGV("--every", "3")),
                   FIRAS_ERR_INVALID_ARG); /* no --scenario */
  ck_assert_int_eq(parse(&p, &every, &wd, &sw, &name, ARGV("--version")),
                   FIRAS_OK);
  ck_assert_int_eq(p.exit_now, 1);
}
END_TEST

START_TEST(drop_log_one_line_a_second)
{
  char text[4096];
  FILE *f = fmemopen(text, sizeof text, "w");
  ck_assert_ptr_nonnull(f);
  firas_drop_log_t d = {.program = "test-bus", .log = f};
  for (int i = 0; i < 500; i++)
    firas_drop(&d, "ARM_STATE tick %d: bad", i);
  fflush(f);
  ck_assert_int_eq(d.dropped, 500);
  ck_assert_int_eq(d.unlogged, 499);
  ck_assert_str_eq(text, "test-bus: dropped: ARM_STATE tick 0: bad (1 in all)\n");
  d.last_ns -= 1000000000LL; /* a second later */
  firas_drop(&d, "again");
  fclose(f);
  ck_assert_str_eq(text, "test-bus: dropped: ARM_STATE tick 0: bad (1 in all)\n"
                         "test-bus: dropped: again (499 more dropped since the "
                         "last line; 501 in all)\n");
  firas_drop_log_t quiet = {0};
  firas_drop(&quiet, "x");
  ck_assert_int_eq(quiet.dropped, 1);
}
END_TEST

/* OBJECTS and WORLD: the fixed encoders and decoders against lcm-gen's
 * guarded decoder, truncation and counts refused, nothing lost. */
START_TEST(poses_round_trip)
{
  static firas_poses_msg_t m, back;
  static unsigned char buf[FIRAS_POSES_MSG_MAX_BYTES];
  memset(&m, 0, sizeof m);
  m.utime = 123456, m.tick = 123, m.version = 77;
  m.poses.num_objects = FIRAS_MAX_OBJECTS;
  for (int i = 0; i < FIRAS_MAX_OBJECTS; i++) {
    m.poses.present[i] = i % 3 != 0;
    for (int k = 0; k < 3; k++) {
      m.poses.displacement[i][k] = 0.01 * i + k;
      m.poses.velocity[i][k] = -0.5 * i + k;
      m.poses.angular_velocity[i][k] = 1e-3 * k;
    }
    m.poses.quaternion[i][0] = 1, m.poses.quaternion[i][3] = 0.25 * i;
  }
  for (int world = 0; world < 2; world++) {
    const int len = world ? firas_world_encode_fixed(&m, buf, sizeof buf)
                          : firas_objects_encode_fixed(&m, buf, sizeof buf);
    ck_assert_int_gt(len, 0);
    ck_assert_int_le(len, FIRAS_POSES_MSG_MAX_BYTES);
    memset(&back, 0xff, sizeof back);
    firas_status_t st = world ? firas_world_decode_fixed(buf, len, &back)
                              : firas_objects_decode_fixed(buf, len, &back);
    ck_assert_int_eq(st, FIRAS_OK);
    ck_assert_int_eq(back.tick, 123);
    ck_assert_int_eq(back.version, world ? 77 : 0);
    ck_assert_int_eq(back.poses.num_objects, FIRAS_MAX_OBJECTS);
    for (int i = 0; i < FIRAS_MAX_OBJECTS; i++) {
      ck_assert_int_eq(back.poses.present[i], m.poses.present[i]);
      ck_assert(memcmp(back.poses.displacement[i], m.poses.displacement[i], 24) == 0);
      ck_assert(memcmp(back.poses.quaternion[i], m.poses.quaternion[i], 32) == 0);
      ck_assert(memcmp(back.poses.velocity[i], m.poses.velocity[i], 24) == 0);
      ck_assert(memcmp(back.poses.angular_velocity[i], m.poses.angular_velocity[i], 24) == 0);
    }
    char why[200];
    if (world) { /* lcm-gen reads the same */
      firas_world_t w;
      ck_assert_int_eq(firas_world_decode_guarded(buf, len, &w, why, sizeof why), FIRAS_OK);
      ck_assert(w.displacement[5][1] == m.poses.displacement[5][1] && w.version == 77);
      firas_world_t_decode_cleanup(&w);
    } else {
      firas_objects_t o;
      ck_assert_int_eq(firas_objects_decode_guarded(buf, len, &o, why, sizeof why), FIRAS_OK);
      ck_assert(o.velocity[7][2] == m.poses.velocity[7][2] && o.present[3] == 0);
      firas_objects_t_decode_cleanup(&o);
    }
    for (int l = 0; l < len; l += 7)
      ck_assert_int_eq(world ? firas_world_decode_fixed(buf, l, &back)
                             : firas_objects_decode_fixed(buf, l, &back),
                       FIRAS_ERR_SIZE);
    /* the other type's fingerprint */
    ck_assert_int_eq(world ? firas_objects_decode_fixed(buf, len, &back)
                           : firas_world_decode_fixed(buf, len, &back),
                     FIRAS_ERR_INVALID_ARG);
  }
  m.poses.num_objects = FIRAS_MAX_OBJECTS + 1;
  ck_assert_int_eq(firas_world_encode_fixed(&m, buf, sizeof buf), -1);
  m.poses.num_objects = 2;
  ck_assert_int_eq(firas_world_encode_fixed(&m, buf, 20), -1);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"bus", "bus", 60, NULL, NULL,
     {FIRAS_TEST(arm_state_matches_lcm_gen), FIRAS_TEST(arm_state_example), FIRAS_TEST(arm_command_matches_lcm_gen), FIRAS_TEST(garbled_refused), FIRAS_TEST(num_joints_out_of_range), FIRAS_TEST(channels_and_names), FIRAS_TEST(exit_codes), FIRAS_TEST(flag_table), FIRAS_TEST(drop_log_one_line_a_second), FIRAS_TEST(poses_round_trip)}},
    {NULL}};
