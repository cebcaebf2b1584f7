/* --set KEY=VALUE (firas_scenario_override, firas_scenario_load_set): the
 * overrides land where their key says, into objects and arrays; a key they
 * create is judged by the loader like one in the file; a malformed one is
 * one line naming the --set. */
#include "check_main.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/scenario.h"

static firas_scenario_t sc;
static char err[FIRAS_ERR_LEN];

#define THETA4 FIRAS_SCENARIO_DIR "/theta4.json"
#define OBJECTS FIRAS_TEST_DATA_DIR "/objects.json"

static firas_status_t load_with(const char *path, const char *a, const char *b)
{
  const char *sets[2] = {a, b};
  int n = a == NULL ? 0 : b == NULL ? 1 : 2;
  return firas_scenario_load_set(path, sets, n, &sc, NULL, err, sizeof err);
}

static void ok_with(const char *path, const char *a, const char *b)
{
  firas_status_t st = load_with(path, a, b);
  ck_assert_msg(st == FIRAS_OK, "%s: %s", a, err);
}

START_TEST(test_paths_into_objects_and_arrays)
{
  ok_with(THETA4, NULL, NULL);
  ck_assert_double_eq(sc.control.kp[0], 60);
  ok_with(THETA4, "control.kp=80", "plan[0].goal=[0.6,0,0.4]");
  for (int i = 0; i < 3; i++)
    ck_assert_double_eq(sc.control.kp[i], 80);
  ck_assert_double_eq(sc.plan[0].goal[0], 0.6);
  ck_assert_double_eq(sc.plan[0].goal[2], 0.4);
  ck_assert_double_eq(sc.control.xi2, 30); /* its neighbours untouched */
  ok_with(THETA4, "arm.joints[1].limits.effort=40", "plan[0].goal[2]=0.45");
  ck_assert_double_eq(sc.joints[1].effort, 40);
  ck_assert_double_eq(sc.joints[0].effort, 80);
  ck_assert_double_eq(sc.plan[0].goal[2], 0.45);
  ck_assert_double_eq(sc.plan[0].goal[0], 0.7);
  ok_with(OBJECTS, "objects[0].primitives[1].xyz=[0.7,0,0.35]", "objects[2].eta=3");
  ck_assert_double_eq(sc.objects[0].primitives[1].pose.xyz[0], 0.7);
  ck_assert_double_eq(sc.objects[0].primitives[0].pose.xyz[0], 0.6);
  ck_assert_double_eq(sc.objects[2].eta, 3);
  /* in order: the last of two on one key wins */
  ok_with(THETA4, "control.xi1=5", "control.xi1=7");
  ck_assert_double_eq(sc.control.xi1, 7);
  /* a value of any JSON kind: a string, an object */
  ok_with(OBJECTS, "control.potential=\"paper\"", "objects[1].contact=\"physical\"");
  ck_assert_int_eq(sc.control.potential, FIRAS_POTENTIAL_PAPER);
  ck_assert_int_eq(sc.objects[1].contact, FIRAS_CONTACT_PHYSICAL);
  ok_with(THETA4, "initial={\"q\":[0.1,0.2,0.3,0.4]}", NULL);
  ck_assert_double_eq(sc.q0[3], 0.4);
}
END_TEST

START_TEST(test_created_keys_judged_by_the_loader)
{
  /* a key theta4 does not have, and a section it does not have */
  ok_with(THETA4, "sim.watchdog=0.05", "mission.on_failure=\"skip\"");
  ck_assert_double_eq(sc.sim.watchdog_s, 0.05);
  ck_assert_int_eq(sc.mission.on_failure, FIRAS_ON_FAILURE_SKIP);
  /* a key the loader does not know: refused, the --set named */
  ck_assert_int_eq(load_with(THETA4, "control.kq=3", NULL), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "theta4.json with --set control.kq=3: control.kq: expected one of the keys") != NULL,
                "%s", err);
  /* a bad value: the loader's own message, naming the path */
  ck_assert_int_eq(load_with(THETA4, "control.kp=-1", NULL), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "with --set control.kp=-1: control.kp: expected") != NULL, "%s", err);
  ck_assert_int_eq(load_with(THETA4, "plan[0].goal=[0.6,0]", NULL), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, ": plan[0].goal: expected") != NULL, "%s", err);
  ck_assert_int_eq(sc.num_joints, 0); /* zeroed on failure, as a file */
}
END_TEST

static void malformed(const char *set, const char *why)
{
  ck_assert_int_eq(load_with(THETA4, set, NULL), FIRAS_ERR_INVALID_ARG);
  char head[300];
  snprintf(head, sizeof head, "--set %s: ", set);
  ck_assert_msg(strncmp(err, head, strlen(head)) == 0, "%s: %s", set, err);
  ck_assert_msg(strstr(err, why) != NULL, "%s: expected '%s' in: %s", set, why, err);
  ck_assert_msg(strchr(err, '\n') == NULL, "%s", err);
  ck_assert_int_eq(sc.num_joints, 0);
}

START_TEST(test_malformed)
{
  malformed("control.kp", "expected KEY=VALUE");
  malformed("=3", "expected a KEY");
  malformed("control..kp=1", "expected a key name");
  malformed("control.=1", "expected a key name after '.'");
  malformed("plan[x].goal=1", "expected an index [N]");
  malformed("plan[0.goal=1", "expected an index [N]");
  malformed("control-kp=1", "expected '.', '[' or '='");
  malformed("plan[5].goal=[0,0,0]", "plan has 1 element: no [5]");
  malformed("control.kp.x=1", "control.kp is an array, not an object");
  malformed("control.xi1.x=1", "control.xi1 is a number, not an object");
  malformed("plan.goal=1", "plan is an array, not an object");
  malformed("control[0]=1", "control is an object, not an array");
  malformed("control.kp=abc", "the VALUE is not JSON");
  malformed("control.kp=80 90", "the VALUE is not JSON");
  malformed("control.kp=", "the VALUE is not JSON");
}
END_TEST

START_TEST(test_effective_text)
{
  const char *sets[1] = {"plan[0].goal=[0.6,0,0.4]"};
  char *text = NULL;
  ck_assert_int_eq(firas_scenario_load_set(THETA4, sets, 1, &sc, &text, err, sizeof err), FIRAS_OK);
  ck_assert_ptr_nonnull(text);
  /* the text is a scenario in the file's syntax that loads to the same */
  static firas_scenario_t again;
  ck_assert_int_eq(firas_scenario_parse(text, "effective", &again, err, sizeof err), FIRAS_OK);
  ck_assert_double_eq(again.plan[0].goal[0], 0.6);
  /* field by field (the structs' padding may differ) */
  ck_assert_int_eq(again.num_joints, sc.num_joints);
  ck_assert_int_eq(again.num_psps, sc.num_psps);
  for (int i = 0; i < sc.num_psps; i++) {
    ck_assert_int_eq(again.psps[i].link, sc.psps[i].link);
    ck_assert_int_eq(memcmp(again.psps[i].point, sc.psps[i].point, sizeof sc.psps[i].point), 0);
  }
  ck_assert_int_eq(memcmp(again.q0, sc.q0, sizeof sc.q0), 0);
  ck_assert_int_eq(memcmp(&again.control, &sc.control, sizeof sc.control), 0);
  ck_assert_int_eq(memcmp(again.plan[0].goal, sc.plan[0].goal, sizeof sc.plan[0].goal), 0);
  free(text);
  /* nothing on a failure */
  const char *bad[1] = {"control.kp=-1"};
  text = (char *)1;
  ck_assert_int_ne(firas_scenario_load_set(THETA4, bad, 1, &sc, &text, err, sizeof err), FIRAS_OK);
  ck_assert_ptr_null(text);
  /* the text alone, and a text that is not JSON */
  ck_assert_int_eq(firas_scenario_override("{\"a\": {\"b\": 1}}", sets, 0, &text, err, sizeof err), FIRAS_OK);
  ck_assert_ptr_nonnull(strstr(text, "\"b\":\t1"));
  free(text);
  ck_assert_int_eq(firas_scenario_override("{", sets, 1, &text, err, sizeof err), FIRAS_ERR_SCENARIO);
  ck_assert_ptr_null(text);
  ck_assert_int_eq(firas_scenario_override(NULL, sets, 1, &text, err, sizeof err), FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* A file the loader refuses as it is: its own message (line, column), not
 * the override's. */
START_TEST(test_bad_file_keeps_its_message)
{
  ck_assert_int_eq(load_with(FIRAS_TEST_DATA_DIR "/bad/empty_file.json", "control.kp=80", NULL),
                   FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "empty_file.json:") != NULL && strstr(err, "--set") == NULL, "%s", err);
  ck_assert_int_eq(load_with(FIRAS_TEST_DATA_DIR "/no_such.json", "control.kp=80", NULL), FIRAS_ERR_IO);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"scenario", "override", 60, NULL, NULL,
     {FIRAS_TEST(test_paths_into_objects_and_arrays),
      FIRAS_TEST(test_created_keys_judged_by_the_loader), FIRAS_TEST(test_malformed),
      FIRAS_TEST(test_effective_text), FIRAS_TEST(test_bad_file_keeps_its_message)}},
    {NULL}};
