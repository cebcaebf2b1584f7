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
} fake_t;

static int fake_publish(void *ctx, const char *ch, const void *buf, int len)
{
  fake_t *f = ctx;
  if (strcmp(ch, "T/ARM_STATE") == 0) {
    ck_assert_int_eq(firas_arm_state_decode_fixed(buf, len, &f->last), FIRAS_OK);
    f->states++;
    f->answer_tick = f->last.tick;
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
                           .tau = tau};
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
  firas_arm_command_t c = {.tick = tick, .num_joints = sc.num_joints, .tau = tau};
  uint8_t buf[512];
  int len = firas_arm_command_t_encode(buf, 0, sizeof buf, &c);
  plant_node_on_command(f->node, buf, len);
}

static int fake_wait_duplicate(void *ctx, int64_t timeout_ns)
{
  (void)timeout_ns;
  fake_t *f = ctx;
  if (f->waits++ < 2) { /* silent past the plant's wait for a first command */
    struct timespec t = {0, (long)(PLANT_WAITING_REPUBLISH_NS + 5000000)};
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
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.010};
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

/* OBJECTS: every 10 ticks while nothing moves, every tick while an object
 * moves (ticks 51..70: linear from 0.05 s for 0.02 s), the true poses. */
START_TEST(plant_node_objects_rate)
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
  o->motion = (firas_motion_spec_t){.kind = FIRAS_MOTION_LINEAR, .velocity = {0, 0.5, 0},
                                    .start_s = 0.05, .duration_s = 0.02};
  static fake_t f;
  f.answer_tick = -1;
  firas_channels_t ch;
  ck_assert_int_eq(firas_channels_make(&ch, "T/"), FIRAS_OK);
  const plant_io_t io = {.ctx = &f, .wait = fake_wait,
                         .publish = fake_publish, .stopping = never};
  plant_node_options_t opt = {.scenario_path = FIRAS_SCENARIO_DIR "/theta4.json",
                              .lockstep = 1, .duration_s = 0.100};
  ck_assert_int_eq(plant_node_create(&sc, &opt, &ch, &io, stderr, &f.node), FIRAS_OK);
  ck_assert_int_eq(plant_node_run(f.node), FIRAS_OK);
  plant_node_destroy(f.node);
  int moving = 0, max_gap = 0;
  for (int k = 0; k < f.objects; k++) {
    const int64_t t = f.objects_tick[k];
    moving += t >= 51 && t <= 70;
    if (k > 0)
      max_gap = (int)fmax(max_gap, (double)(t - f.objects_tick[k - 1]));
  }
  printf("OBJECTS: %d messages in 100 ticks, %d while moving, largest gap %d ticks\n",
         f.objects, moving, max_gap);
  ck_assert_int_eq(f.objects_tick[0], 0);
  ck_assert_int_eq(moving, 20);
  ck_assert_int_le(max_gap, 10);
  ck_assert_int_le(f.objects, 20 + 12);
  ck_assert(f.max_pose_error == 0.0);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"plant_node", "plant_node", 60, NULL, NULL,
     {FIRAS_TEST(plant_node_lockstep), FIRAS_TEST(plant_node_duplicate_answer),
      FIRAS_TEST(plant_node_objects_rate)}},
    {NULL}};
