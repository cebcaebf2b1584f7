/* Judges a run of an evolving world from its log (issue 9): the plant's
 * OBJECTS are the scenario's motions and presence events, execution's field
 * followed WORLD within a few ticks (the latency, world_latency.h), and with
 * --expect-contact OBJECT (the run with execution ignoring WORLD) the arm
 * did touch OBJECT. Usage: test_evolving_world SCENARIO RUN.lcmlog [--expect-contact
 * OBJECT] [--max-median-age TICKS] [--max-error-mm MM]. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/motion.h"
#include "firas/world_latency.h"
#include "run_fixture.h"

static const char *scenario_path, *log_path, *expect_contact;
/* A few ticks; the error's tail is a corner of a waypoint motion met with
 * an observation that old (1 m/s x 25 ticks): the median is the rule. */
static double max_median_age = 3, max_p95_age = 15, max_error_mm = 25, max_median_error_mm = 1;
RUN_FIXTURE_DEFINE(0)

/* Every OBJECTS is the scenario's motion at its tick, exactly; every object
 * that evolves did (it moved, or it was both present and absent). */
START_TEST(truth_follows_the_scenario)
{
  ck_assert_int_gt(lg->num_objects_msgs, 100);
  double moved[FIRAS_MAX_OBJECTS] = {0};
  int seen[FIRAS_MAX_OBJECTS][2] = {{0}};
  for (int k = 0; k < lg->num_objects_msgs; k++) {
    const firas_objects_t *o = &lg->objects[k];
    ck_assert_int_eq(o->num_objects, sc.num_objects);
    for (int i = 0; i < sc.num_objects; i++) {
      double d[3], v[3];
      int present;
      firas_object_motion_at(&sc.objects[i], (double)o->tick * sc.sim.dt_s, d, v, &present);
      ck_assert_msg(o->present[i] == present, "tick %lld: object %d present %d, expected %d",
                    (long long)o->tick, i, o->present[i], present);
      for (int a = 0; a < 3; a++) {
        ck_assert_msg(fabs(o->displacement[i][a] - d[a]) < 1e-12 &&
                          fabs(o->velocity[i][a] - v[a]) < 1e-12,
                      "tick %lld: object %d's pose is not its motion's", (long long)o->tick, i);
      }
      moved[i] = fmax(moved[i], sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      seen[i][present] = 1;
    }
  }
  for (int i = 0; i < sc.num_objects; i++) {
    if (sc.objects[i].motion.kind != FIRAS_MOTION_NONE)
      ck_assert_msg(moved[i] > 0.05, "%s never moved", sc.objects[i].name);
    if (sc.objects[i].appears_at > 0 || sc.objects[i].disappears_at > 0)
      ck_assert_msg(seen[i][0] && seen[i][1], "%s was not both present and absent",
                    sc.objects[i].name);
  }
}
END_TEST

/* WORLD: the observations relayed, versions never going back. */
START_TEST(world_relays_the_observations)
{
  ck_assert_int_gt(lg->num_worlds, lg->num_objects_msgs / 2);
  for (int k = 1; k < lg->num_worlds; k++) {
    ck_assert(lg->worlds[k].version >= lg->worlds[k - 1].version);
    ck_assert(lg->worlds[k].tick >= lg->worlds[k - 1].tick);
  }
}
END_TEST

/* Execution's field followed the moving world: the observation it used was
 * a few ticks old, and the poses it applied (extrapolated) were right. */
START_TEST(field_follows_the_world)
{
  if (expect_contact)
    return; /* the run that ignores WORLD: judged by arm_touched_the_object */
  firas_world_latency_t w;
  ck_assert_int_eq(firas_world_latency(lg, sc.sim.dt_s, 0.05, &w), FIRAS_OK);
  printf("world latency: %d samples, age median %.1f ticks, p95 %.0f, max %.0f; field pose "
         "error median %.3f mm, max %.3f mm\n", w.samples, w.age_median, w.age_p95,
         w.age_max, w.error_median_m * 1e3, w.error_max_m * 1e3);
  ck_assert_int_gt(w.samples, 50);
  ck_assert_int_eq(w.moving_statuses_without_world, 0);
  ck_assert_int_eq(w.unmatched, 0);
  ck_assert_msg(w.age_median <= max_median_age, "median age %.1f ticks", w.age_median);
  ck_assert_msg(w.age_p95 <= max_p95_age, "95th percentile of the age %.0f ticks", w.age_p95);
  ck_assert_msg(w.error_median_m * 1e3 <= max_median_error_mm, "median field pose error %.3f mm",
                w.error_median_m * 1e3);
  ck_assert_msg(w.error_max_m * 1e3 <= max_error_mm, "field pose error %.3f mm",
                w.error_max_m * 1e3);
}
END_TEST

/* An object that appears and disappears near the arm is in strategic's
 * active set only while present (ACTION_STATUS), and is in it for a while:
 * the presence reached the level that selects. */
START_TEST(presence_reaches_the_active_set)
{
  if (expect_contact)
    return;
  const double slack_s = 0.2; /* WORLD, a selection period, a status period */
  const double early_s = 0.01; /* a status stamped with the state before the WORLD */
  for (int i = 0; i < sc.num_objects; i++) {
    const firas_object_spec_t *o = &sc.objects[i];
    if (o->appears_at <= 0 || o->disappears_at <= 0)
      continue;
    int active_inside = 0;
    for (int k = 0; k < lg->num_action_statuses; k++) {
      const firas_action_status_t *st = &lg->action_statuses[k];
      const double t = st->utime * 1e-6;
      for (int a = 0; a < st->num_active; a++) {
        if (st->active[a] != i)
          continue;
        ck_assert_msg(t >= o->appears_at - early_s && t <= o->disappears_at + slack_s,
                      "%s active at %.3f s, present [%g, %g) s", o->name, t, o->appears_at,
                      o->disappears_at);
        active_inside++;
      }
    }
    printf("%s: active in %d ACTION_STATUS while present\n", o->name, active_inside);
    ck_assert_msg(active_inside > 0, "%s never active while present", o->name);
  }
}
END_TEST

/* --expect-contact OBJECT: the plant saw the arm touch OBJECT. */
START_TEST(arm_touched_the_object)
{
  if (!expect_contact)
    return;
  int i = -1;
  for (int j = 0; j < sc.num_objects; j++)
    if (!strcmp(sc.objects[j].name, expect_contact))
      i = j;
  ck_assert_msg(i >= 0, "no object \"%s\"", expect_contact);
  int touching = 0;
  for (int k = 0; k < lg->num_states; k++)
    touching += lg->states[k].num_contacts > 0 && lg->states[k].closest_object == i;
  printf("%d states with the arm touching %s\n", touching, expect_contact);
  ck_assert_msg(touching > 0, "the arm never touched %s", expect_contact);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc < 3 || argc % 2 == 0) {
    fprintf(stderr, "usage: test_evolving_world SCENARIO RUN.lcmlog [--expect-contact OBJECT]\n"
                    "                          [--max-median-age TICKS] [--max-error-mm MM]\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  for (int i = 3; i + 1 < argc; i += 2)
    if (!strcmp(argv[i], "--expect-contact"))
      expect_contact = argv[i + 1];
    else if (!strcmp(argv[i], "--max-median-age"))
      max_median_age = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--max-error-mm"))
      max_error_mm = atof(argv[i + 1]);
    else {
      fprintf(stderr, "test_evolving_world: unknown option %s\n", argv[i]);
      return 2;
    }
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"world", "from_log", 60, setup, teardown,
     {FIRAS_TEST(truth_follows_the_scenario), FIRAS_TEST(world_relays_the_observations),
      FIRAS_TEST(field_follows_the_world), FIRAS_TEST(presence_reaches_the_active_set),
      FIRAS_TEST(arm_touched_the_object)}},
    {NULL}};
