/* decision/world_model.c: observations taken, checked, versioned; WORLD
 * due on every new observation and at least every 100 ms. */
#include "check_main.h"
#include <math.h>
#include <string.h>

#include "world_model.h"

static firas_poses_msg_t obs(int64_t tick, double x)
{
  firas_poses_msg_t m;
  memset(&m, 0, sizeof m);
  m.tick = tick, m.utime = tick * 1000;
  m.poses.num_objects = 2;
  for (int i = 0; i < 2; i++)
    m.poses.present[i] = 1, m.poses.quaternion[i][0] = 1;
  m.poses.displacement[1][0] = x;
  m.poses.velocity[1][0] = 0.5;
  return m;
}

START_TEST(observations_and_versions)
{
  static world_model_t w;
  world_model_init(&w, 2);
  ck_assert_int_eq(w.world.version, 0);
  ck_assert_int_eq(world_model_due(&w, 1000000000LL), 0); /* nothing observed */
  firas_poses_msg_t m = obs(0, 0.0);
  char why[160] = "";
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_NEW);
  ck_assert_int_eq(w.world.version, 1);
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REPEAT);
  m = obs(10, 0.0); /* the same world later: new, same version */
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_NEW);
  ck_assert_int_eq(w.world.version, 1);
  ck_assert_int_eq(world_model_world(&w)->tick, 10);
  m = obs(11, 0.0005); /* moved */
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_NEW);
  ck_assert_int_eq(w.world.version, 2);
  ck_assert(world_model_world(&w)->poses.displacement[1][0] == 0.0005);
  m = obs(12, 0.0005);
  m.poses.present[0] = 0; /* gone */
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_NEW);
  ck_assert_int_eq(w.world.version, 3);
  ck_assert_int_eq(world_model_world(&w)->poses.present[0], 0);
}
END_TEST

START_TEST(refusals_keep_the_world)
{
  static world_model_t w;
  world_model_init(&w, 2);
  firas_poses_msg_t good = obs(20, 0.1);
  ck_assert_int_eq(world_model_on_objects(&w, &good, NULL, 0), WORLD_NEW);
  char why[160];
  firas_poses_msg_t m = obs(21, 0.2);
  m.poses.num_objects = 3;
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REFUSED);
  ck_assert_str_eq(why, "OBJECTS num_objects 3, expected 2 (the scenario's)");
  m = obs(19, 0.2);
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REFUSED);
  ck_assert_str_eq(why, "OBJECTS tick 19 older than the last (20)");
  m = obs(21, 0.2);
  m.poses.present[1] = 2;
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REFUSED);
  ck_assert_str_eq(why, "OBJECTS present[1] = 2, expected 0 or 1");
  m = obs(21, NAN);
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REFUSED);
  ck_assert_str_eq(why, "OBJECTS displacement[1] not finite (nan)");
  m = obs(21, 0.2);
  m.poses.velocity[0][2] = INFINITY;
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REFUSED);
  ck_assert_str_eq(why, "OBJECTS velocity[0] not finite (0)");
  m = obs(21, 0.2);
  m.poses.quaternion[1][0] = 0.5;
  ck_assert_int_eq(world_model_on_objects(&w, &m, why, sizeof why), WORLD_REFUSED);
  ck_assert_str_eq(why, "OBJECTS quaternion[1] of length 0.5, expected 1");
  /* nothing of them was taken */
  ck_assert_int_eq(w.world.tick, 20);
  ck_assert_int_eq(w.world.version, 1);
  ck_assert(w.world.poses.displacement[1][0] == 0.1);
}
END_TEST

START_TEST(due_every_100_ms)
{
  static world_model_t w;
  world_model_init(&w, 2);
  firas_poses_msg_t m = obs(1, 0);
  ck_assert_int_eq(world_model_on_objects(&w, &m, NULL, 0), WORLD_NEW);
  world_model_published(&w, 5000000000LL);
  ck_assert_int_eq(world_model_due(&w, 5000000000LL + WORLD_PERIOD_NS - 1), 0);
  ck_assert_int_eq(world_model_due(&w, 5000000000LL + WORLD_PERIOD_NS), 1);
  world_model_published(&w, 5100000000LL);
  ck_assert_int_eq(world_model_due(&w, 5150000000LL), 0);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"world_model", "world_model", 10, NULL, NULL,
     {FIRAS_TEST(observations_and_versions), FIRAS_TEST(refusals_keep_the_world),
      FIRAS_TEST(due_every_100_ms)}},
    {NULL}};
