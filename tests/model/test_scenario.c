/*
 * Scenario loading: the shipped files, the default (capsule) inertia, and
 * the one-line error for every kind of broken file in tests/data/bad/.
 *
 * usage: test_scenario [shipped|values|inertia|errors]   (no argument: all)
 */
#include "check_main.h"
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "firas/scenario.h"

#ifndef FIRAS_SCENARIO_DIR
#error "FIRAS_SCENARIO_DIR must name the scenarios/ directory"
#endif
#ifndef FIRAS_TEST_DATA_DIR
#error "FIRAS_TEST_DATA_DIR must name tests/data"
#endif

#define MINIMAL FIRAS_TEST_DATA_DIR "/minimal.json"
#define BAD_DIR FIRAS_TEST_DATA_DIR "/bad"

static const double PI = 3.14159265358979323846;

/* ---- helpers ------------------------------------------------------------- */

static char *read_text(const char *path)
{
  FILE *f = fopen(path, "rb");
  ck_assert_msg(f != NULL, "cannot open %s: %s", path, strerror(errno));
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  ck_assert_ptr_nonnull(s);
  ck_assert_uint_eq(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = '\0';
  fclose(f);
  return s;
}

/* text with its only occurrence of `from` replaced by `to` (caller frees). */
static char *variant(const char *text, const char *from, const char *to)
{
  const char *at = strstr(text, from);
  ck_assert_msg(at != NULL, "'%s' not in the template", from);
  ck_assert_msg(strstr(at + 1, from) == NULL, "'%s' not unique", from);
  size_t head = (size_t)(at - text), lf = strlen(from), lt = strlen(to);
  char *s = malloc(strlen(text) - lf + lt + 1);
  ck_assert_ptr_nonnull(s);
  memcpy(s, text, head);
  memcpy(s + head, to, lt);
  strcpy(s + head + lt, at + lf);
  return s;
}

/* The minimal valid scenario with one edit, parsed; returns the status. */
static firas_status_t parse_edit(const char *from, const char *to,
                                 firas_scenario_t *sc, char *err)
{
  char *base = read_text(MINIMAL);
  char *text = variant(base, from, to);
  firas_status_t st =
      firas_scenario_parse(text, "edit.json", sc, err, FIRAS_ERR_LEN);
  free(text);
  free(base);
  return st;
}

static void parse_edit_ok(const char *from, const char *to,
                          firas_scenario_t *sc)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st = parse_edit(from, to, sc, err);
  ck_assert_msg(st == FIRAS_OK, "edit '%s' -> '%s': %s", from, to, err);
}

static int ends_with(const char *s, const char *suffix)
{
  size_t a = strlen(s), b = strlen(suffix);
  return a >= b && strcmp(s + a - b, suffix) == 0;
}

#define ck_assert_close(a, b, tol)                                             \
  ck_assert_msg(fabs((a) - (b)) <= (tol), "%s = %.12g, expected %.12g (+-%g)", \
                #a, (double)(a), (double)(b), (double)(tol))

/* ---- shipped scenarios --------------------------------------------------- */

static firas_scenario_t sc; /* large; one per process is enough */

START_TEST(test_shipped_all_load)
{
  DIR *d = opendir(FIRAS_SCENARIO_DIR);
  ck_assert_ptr_nonnull(d);
  int count = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!ends_with(e->d_name, ".json")) continue;
    char path[1024], err[FIRAS_ERR_LEN];
    snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, e->d_name);
    firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
    ck_assert_msg(st == FIRAS_OK, "%s", err);
    /* the name is the file's stem, so a run's outputs are recognisable */
    ck_assert_uint_eq(strlen(sc.name) + 5, strlen(e->d_name));
    ck_assert_int_eq(strncmp(sc.name, e->d_name, strlen(sc.name)), 0);
    for (int i = 0; i < sc.num_joints; i++) {
      ck_assert(sc.q0[i] > sc.joints[i].lower);
      ck_assert(sc.q0[i] < sc.joints[i].upper);
    }
    count++;
  }
  closedir(d);
  ck_assert_int_ge(count, 3);
}
END_TEST

static void load_shipped(const char *name)
{
  char path[1024], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s.json", FIRAS_SCENARIO_DIR, name);
  ck_assert_msg(firas_scenario_load(path, &sc, err, sizeof err) == FIRAS_OK,
                "%s", err);
}

static int count_type(firas_joint_type_t t)
{
  int n = 0;
  for (int i = 0; i < sc.num_joints; i++) n += sc.joints[i].type == t;
  return n;
}

START_TEST(test_shipped_arms)
{
  load_shipped("theta4");
  ck_assert_int_eq(sc.num_joints, 4);
  ck_assert_int_eq(count_type(FIRAS_JOINT_REVOLUTE), 4);
  ck_assert_int_eq(sc.num_ops, 1);

  load_shipped("rotheta2");
  ck_assert_int_eq(sc.num_joints, 3);
  ck_assert_int_eq(count_type(FIRAS_JOINT_REVOLUTE), 2);
  ck_assert_int_eq(count_type(FIRAS_JOINT_PRISMATIC), 1);
  for (int i = 0; i < sc.num_joints; i++) /* OXZ plane: rotations about y */
    if (sc.joints[i].type == FIRAS_JOINT_REVOLUTE)
      ck_assert_close(fabs(sc.joints[i].axis[1]), 1.0, 1e-12);
  ck_assert_int_eq(sc.num_ops, 1);

  load_shipped("ram");
  ck_assert_int_eq(sc.num_joints, 6);
  ck_assert_int_eq(sc.num_ops, 1);
  const firas_joint_spec_t *hand = &sc.joints[5];
  ck_assert_int_eq(hand->inertia_given, 1);
  ck_assert(hand->inertia[2] < 1e-3); /* the light distal link */
}
END_TEST

START_TEST(test_theta4_values)
{
  load_shipped("theta4");
  ck_assert_str_eq(sc.name, "theta4");
  ck_assert_close(sc.gravity[2], -9.81, 0);
  const firas_joint_spec_t *j = &sc.joints[1];
  ck_assert_str_eq(j->name, "j2");
  ck_assert_int_eq(j->type, FIRAS_JOINT_REVOLUTE);
  ck_assert_close(j->origin.xyz[2], 0.4, 0);
  ck_assert_close(j->axis[1], 1.0, 0);
  ck_assert_close(j->lower, -2.6, 0);
  ck_assert_close(j->upper, 2.6, 0);
  ck_assert_close(j->effort, 50, 0);
  ck_assert_close(j->velocity, 4, 0);
  ck_assert_close(j->mass, 2.0, 0);
  ck_assert_close(j->com[2], 0.175, 0);
  ck_assert_close(j->tip[2], 0.35, 0);
  ck_assert_close(j->radius, 0.035, 0);
  ck_assert_int_eq(j->inertia_given, 0);
  ck_assert_close(sc.tool[2], 0.25, 0);
  ck_assert_close(sc.q0[2], 0.4, 0);
  ck_assert_close(sc.control.kp[0], 60, 0);
  ck_assert_close(sc.control.xi1, 2.0, 0);
  ck_assert_close(sc.control.xi2, 30.0, 0);
  ck_assert_int_eq(sc.plan[0].op, FIRAS_OP_MOVE);
  ck_assert_close(sc.plan[0].goal[0], 0.7, 0);
  ck_assert_close(sc.plan[0].tolerance, 0.005, 0);
  ck_assert_close(sc.plan[0].timeout_s, 8, 0);
  ck_assert_close(sc.sim.dt_s, 0.001, 0);
  /* defaults of the optional keys */
  ck_assert_close(sc.control.stall_time_s, 0.5, 0);
  ck_assert_close(sc.plan[0].rest_speed, 0.002, 0);
  ck_assert_close(sc.sim.watchdog_s, 0.02, 0);
}
END_TEST

/* ---- values: what the loader makes of valid input ------------------------ */

START_TEST(test_kp_scalar)
{
  parse_edit_ok("\"kp\": [60, 60, 60]", "\"kp\": 25", &sc);
  for (int k = 0; k < 3; k++) ck_assert_close(sc.control.kp[k], 25, 0);
  parse_edit_ok("\"kp\": [60, 60, 60]", "\"kp\": [0, 10, 20]", &sc);
  ck_assert_close(sc.control.kp[0], 0, 0);
  ck_assert_close(sc.control.kp[2], 20, 0);
}
END_TEST

START_TEST(test_axis_normalised)
{
  parse_edit_ok("\"axis\": [0, 1, 0]", "\"axis\": [0, 2.5, 0]", &sc);
  ck_assert_close(sc.joints[0].axis[1], 1.0, 1e-15);
  parse_edit_ok("\"axis\": [0, 1, 0]", "\"axis\": [1, 1, 0]", &sc);
  ck_assert_close(sc.joints[0].axis[0], sqrt(0.5), 1e-15);
  ck_assert_close(sc.joints[0].axis[1], sqrt(0.5), 1e-15);
  ck_assert_close(sc.joints[0].axis[2], 0.0, 0);
}
END_TEST

START_TEST(test_optional_keys)
{
  parse_edit_ok("\"xi2\": 30", "\"xi2\": 30, \"stall_time\": 1.25", &sc);
  ck_assert_close(sc.control.stall_time_s, 1.25, 0);
  parse_edit_ok("\"timeout\": 8", "\"timeout\": 8, \"rest_speed\": 0.004", &sc);
  ck_assert_close(sc.plan[0].rest_speed, 0.004, 0);
  parse_edit_ok("\"dt\": 0.001", "\"dt\": 0.01, \"watchdog\": 0.1", &sc);
  ck_assert_close(sc.sim.dt_s, 0.01, 0);
  ck_assert_close(sc.sim.watchdog_s, 0.1, 0);
  /* kp 0 and xi 0 are legitimate: floating arm, undamped arm */
  parse_edit_ok("\"kp\": [60, 60, 60], \"xi1\": 2, \"xi2\": 30",
                "\"kp\": 0, \"xi1\": 0, \"xi2\": 0", &sc);
  ck_assert_close(sc.control.kp[1], 0, 0);
}
END_TEST

/* The plan's ops: move (an old file's, unchanged), path, hold, with an
 * attitude (normalised), via-points with postures and the unlocking budget. */
#define MOVE_OP "{\"op\": \"move\", \"goal\": [0.2, 0, 0.2], \"tolerance\": 0.005, \"timeout\": 8}"
/* The mission's keys: an op's retry budget, the plan's failure policy
 * and the replanner's settings, with their documented defaults. */
START_TEST(test_mission_keys)
{
  firas_scenario_t *s = &sc;
  parse_edit_ok("\"xi2\": 30", "\"xi2\": 30", s);
  ck_assert_int_eq(s->plan[0].retries, 2);
  ck_assert_int_eq(s->mission.on_failure, FIRAS_ON_FAILURE_STOP);
  ck_assert_close(s->mission.hold_s, 2, 0);
  ck_assert_close(s->mission.plan_time_s, 2, 0);
  ck_assert_close(s->mission.plan_margin_m, 0.05, 0);
  ck_assert_close(s->mission.posture_gain, 5, 0);
  ck_assert_int_eq(s->mission.plan_seed, 1);
  parse_edit_ok("\"timeout\": 8}", "\"timeout\": 8, \"retries\": 0}", s);
  ck_assert_int_eq(s->plan[0].retries, 0);
  parse_edit_ok("\"plan\": [", "\"mission\": {\"on_failure\": \"hold\", \"hold_time\": 3, "
                "\"plan_time\": 0.5, \"plan_margin\": 0, \"posture_gain\": 2, \"plan_seed\": 7}, "
                "\"plan\": [", s);
  ck_assert_int_eq(s->mission.plan_seed, 7);
  ck_assert_int_eq(s->mission.on_failure, FIRAS_ON_FAILURE_HOLD);
  ck_assert_close(s->mission.hold_s, 3, 0);
  ck_assert_close(s->mission.plan_time_s, 0.5, 0);
  ck_assert_close(s->mission.plan_margin_m, 0, 0);
  ck_assert_close(s->mission.posture_gain, 2, 0);
  parse_edit_ok("\"plan\": [", "\"mission\": {\"on_failure\": \"skip\"}, \"plan\": [", s);
  ck_assert_int_eq(s->mission.on_failure, FIRAS_ON_FAILURE_SKIP);
  ck_assert_close(s->mission.hold_s, 2, 0);
}
END_TEST

START_TEST(test_plan_ops)
{
  firas_scenario_t *s = &sc;
  parse_edit_ok("\"xi2\": 30", "\"xi2\": 30", s); /* the file as it is */
  const firas_plan_op_t *op = &s->plan[0];
  ck_assert_int_eq(op->op, FIRAS_OP_MOVE);
  ck_assert_int_eq(op->num_path, 0);
  ck_assert_int_eq(op->num_via, 0);
  ck_assert_int_eq(op->attitude.kind, FIRAS_ATTITUDE_NONE);
  ck_assert_close(op->hold_s, 0, 0);
  ck_assert_close(op->posture_gain, 0, 0);
  ck_assert_int_eq(op->unlock_attempts, 6); /* documented defaults */
  ck_assert_close(op->unlock_time_s, 30, 0);

  parse_edit_ok(MOVE_OP,
                "{\"op\": \"path\", \"points\": [{\"point\": [0.3, 0, 0.1], "
                "\"tolerance\": 0.02}, {\"point\": [0.25, 0, 0.15]}, "
                "{\"point\": [0.2, 0, 0.2]}], \"tolerance\": 0.004, "
                "\"timeout\": 9, \"rest_speed\": 0.003, "
                "\"unlock\": {\"attempts\": 0}}", s);
  ck_assert_int_eq(op->op, FIRAS_OP_PATH);
  ck_assert_int_eq(op->num_path, 3);
  ck_assert_close(op->path[0][0], 0.3, 0);
  ck_assert_close(op->path[1][2], 0.15, 0);
  ck_assert_close(op->path_tolerance[0], 0.02, 0);
  ck_assert_close(op->path_tolerance[1], 0.004, 0); /* the op's */
  ck_assert_close(op->path_tolerance[2], 0.004, 0);
  for (int k = 0; k < 3; k++) ck_assert_close(op->goal[k], op->path[2][k], 0);
  ck_assert_close(op->rest_speed, 0.003, 0);
  ck_assert_int_eq(op->unlock_attempts, 0);
  ck_assert_close(op->unlock_time_s, 30, 0);

  parse_edit_ok(MOVE_OP,
                "{\"op\": \"hold\", \"goal\": [0.2, 0, 0.2], \"duration\": 2.5, "
                "\"tolerance\": 0.01, \"timeout\": 4, "
                "\"attitude\": {\"axis\": [0, 0, 2], \"direction\": [1, 0, 1], "
                "\"angle\": 0.1, \"gain\": 3}, "
                "\"unlock\": {\"attempts\": 3, \"time\": 0}}", s);
  ck_assert_int_eq(op->op, FIRAS_OP_HOLD);
  ck_assert_close(op->hold_s, 2.5, 0);
  ck_assert_close(op->timeout_s, 4, 0);
  ck_assert_int_eq(op->attitude.kind, FIRAS_ATTITUDE_AXIS);
  ck_assert_close(op->attitude.tool_axis[2], 1, 1e-15);
  ck_assert_close(op->attitude.direction[0], sqrt(0.5), 1e-15);
  ck_assert_close(op->attitude.direction[2], sqrt(0.5), 1e-15);
  ck_assert_close(op->attitude.angle, 0.1, 0);
  ck_assert_close(op->attitude.gain, 3, 0);
  ck_assert_int_eq(op->unlock_attempts, 3);
  ck_assert_close(op->unlock_time_s, 0, 0);

  parse_edit_ok(MOVE_OP,
                "{\"op\": \"move\", \"goal\": [0.2, 0, 0.2], \"tolerance\": 0.005, "
                "\"timeout\": 8, \"attitude\": {\"rpy\": [0.1, 0.2, 0.3], "
                "\"angle\": 0.2, \"gain\": 1}, \"via\": [{\"point\": [0.28, 0, 0.1]}, "
                "{\"point\": [0.2, 0, 0.2], \"q\": [-1.5]}], \"posture_gain\": 4}", s);
  ck_assert_int_eq(op->attitude.kind, FIRAS_ATTITUDE_FRAME);
  ck_assert_close(op->attitude.rpy[1], 0.2, 0);
  ck_assert_int_eq(op->num_via, 2);
  ck_assert_int_eq(op->via[0].has_q, 0);
  ck_assert_close(op->via[0].point[0], 0.28, 0);
  ck_assert_int_eq(op->via[1].has_q, 1);
  ck_assert_close(op->via[1].q[0], -1.5, 0);
  ck_assert_close(op->posture_gain, 4, 0);
}
END_TEST

START_TEST(test_comments_and_description)
{
  parse_edit_ok("\"gravity\"",
                "\"description\": \"free text\", \"_todo\": [1, {\"x\": 2}],\n"
                "  \"gravity\"", &sc);
  parse_edit_ok("\"mass\": 1.0", "\"_why\": \"a comment\", \"mass\": 1.0", &sc);
  ck_assert_close(sc.joints[0].mass, 1.0, 0);
}
END_TEST

START_TEST(test_limits_range)
{
  /* revolute limits exactly at +-pi are allowed, beyond are not */
  parse_edit_ok("\"lower\": -2, \"upper\": 2",
                "\"lower\": -3.141592653589793, \"upper\": 3.141592653589793",
                &sc);
  ck_assert_close(sc.joints[0].upper, PI, 0);
  /* a prismatic joint's limits are lengths: no pi bound */
  char *base = read_text(MINIMAL);
  char *a = variant(base, "\"type\": \"revolute\"", "\"type\": \"prismatic\"");
  char *b0 = variant(a, "\"lower\": -2, \"upper\": 2",
                     "\"lower\": -5, \"upper\": 5");
  /* the tool slides along y at x = 0, z = 0.3: a goal on that line */
  char *b = variant(b0, "\"goal\": [0.2, 0, 0.2]", "\"goal\": [0, 1.5, 0.3]");
  free(b0);
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_parse(b, "p.json", &sc, err, sizeof err) ==
                    FIRAS_OK, "%s", err);
  ck_assert_int_eq(sc.joints[0].type, FIRAS_JOINT_PRISMATIC);
  ck_assert_close(sc.joints[0].upper, 5, 0);
  free(b);
  free(a);
  free(base);
}
END_TEST

/* A chain of n copies of the minimal joint (names j0 .. j{n-1}). */
static char *chain_text(int n)
{
  char *base = read_text(MINIMAL);
  const char *start = strstr(base, "      {\"name\": \"j1\"");
  const char *stop = strstr(base, "\n    ],");
  ck_assert(start != NULL && stop != NULL);
  size_t jl = (size_t)(stop - start);
  size_t cap = strlen(base) + (size_t)n * (jl + 16) + (size_t)n * 8 + 64;
  char *s = malloc(cap);
  ck_assert_ptr_nonnull(s);
  size_t len = (size_t)(start - base);
  memcpy(s, base, len);
  for (int i = 0; i < n; i++) {
    char *joint = malloc(jl + 1), name[32];
    memcpy(joint, start, jl);
    joint[jl] = '\0';
    snprintf(name, sizeof name, "\"j%d\"", i);
    char *renamed = variant(joint, "\"j1\"", name);
    len += (size_t)sprintf(s + len, "%s%s", i ? ",\n" : "", renamed);
    free(renamed);
    free(joint);
  }
  const char *q = strstr(stop, "\"q\": [0.5]");
  ck_assert_ptr_nonnull(q);
  memcpy(s + len, stop, (size_t)(q - stop));
  len += (size_t)(q - stop);
  len += (size_t)sprintf(s + len, "\"q\": [");
  for (int i = 0; i < n; i++) len += (size_t)sprintf(s + len, "%s0.5", i ? ", " : "");
  strcpy(s + len, q + strlen("\"q\": [0.5"));
  free(base);
  return s;
}

START_TEST(test_max_joints)
{
  char err[FIRAS_ERR_LEN];
  char *text = chain_text(FIRAS_MAX_JOINTS);
  ck_assert_msg(firas_scenario_parse(text, "chain.json", &sc, err,
                                     sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(sc.num_joints, FIRAS_MAX_JOINTS);
  ck_assert_str_eq(sc.joints[FIRAS_MAX_JOINTS - 1].name, "j15");
  free(text);
  text = chain_text(FIRAS_MAX_JOINTS + 1);
  ck_assert_int_eq(firas_scenario_parse(text, "chain.json", &sc, err,
                                        sizeof err), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strncmp(err, "chain.json: arm.joints: expected", 32) == 0,
                "%s", err);
  free(text);
}
END_TEST

START_TEST(test_given_inertia)
{
  parse_edit_ok("\"mass\": 1.0, ",
                "\"mass\": 1.0, \"inertia\": [0.02, 0.03, 0.04, 0.001, "
                "-0.002, 0.003], ", &sc);
  const firas_joint_spec_t *j = &sc.joints[0];
  ck_assert_int_eq(j->inertia_given, 1);
  const double want[6] = {0.02, 0.03, 0.04, 0.001, -0.002, 0.003};
  for (int k = 0; k < 6; k++) ck_assert_close(j->inertia[k], want[k], 0);
}
END_TEST

START_TEST(test_failure_leaves_zeroes)
{
  char err[FIRAS_ERR_LEN];
  static const firas_scenario_t zero;
  ck_assert_int_eq(parse_edit("\"dt\": 0.001", "\"dt\": -1", &sc, err),
                   FIRAS_ERR_SCENARIO);
  ck_assert_int_eq(memcmp(&sc, &zero, sizeof sc), 0);
}
END_TEST

/* ---- objects, barriers, PSPs --------------------------------------------- */

#define OBJECTS FIRAS_TEST_DATA_DIR "/objects.json"

/* tests/data/objects.json with one edit (to == NULL: none), parsed. */
static firas_status_t parse_objects_edit(const char *from, const char *to,
                                         firas_scenario_t *out, char *err)
{
  char *base = read_text(OBJECTS);
  char *text = to != NULL ? variant(base, from, to) : base;
  firas_status_t st =
      firas_scenario_parse(text, "edit.json", out, err, FIRAS_ERR_LEN);
  if (text != base) free(text);
  free(base);
  return st;
}

static void objects_edit_ok(const char *from, const char *to)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st = parse_objects_edit(from, to, &sc, err);
  ck_assert_msg(st == FIRAS_OK, "edit '%s' -> '%s': %s", from ? from : "",
                to ? to : "", err);
}

static void assert_vec(const double *got, double a, double b, double c)
{
  ck_assert_close(got[0], a, 0);
  ck_assert_close(got[1], b, 0);
  ck_assert_close(got[2], c, 0);
}

START_TEST(test_objects_values)
{
  objects_edit_ok(NULL, NULL);
  ck_assert_int_eq(sc.num_objects, 3);

  const firas_object_spec_t *o = &sc.objects[0];
  ck_assert_str_eq(o->name, "block");
  ck_assert_int_eq(o->num_primitives, 2);
  ck_assert_int_eq(o->num_voids, 0);
  ck_assert_int_eq(o->primitives[0].type, FIRAS_PRIM_BOX);
  assert_vec(o->primitives[0].pose.xyz, 0.6, 0, 0.1);
  assert_vec(o->primitives[0].pose.rpy, 0, 0, 0.3);
  assert_vec(o->primitives[0].size, 0.05, 0.1, 0.15);
  assert_vec(o->primitives[0].exponents, 0, 0, 0);
  ck_assert_int_eq(o->primitives[1].type, FIRAS_PRIM_CYLINDER);
  assert_vec(o->primitives[1].pose.rpy, 0, 0, 0); /* rpy's default */
  /* [radius, half_height]; the third repeats the radius */
  assert_vec(o->primitives[1].size, 0.04, 0.05, 0.04);
  ck_assert_close(o->eta, 1.5, 0); /* control's */
  ck_assert_close(o->influence, 0.1, 0);
  ck_assert_int_eq(o->contact, FIRAS_CONTACT_PHYSICAL); /* the default */

  o = &sc.objects[1];
  ck_assert_str_eq(o->name, "shell");
  ck_assert_int_eq(o->num_voids, 1);
  ck_assert_int_eq(o->voids[0].type, FIRAS_PRIM_SPHERE);
  assert_vec(o->voids[0].size, 0.15, 0.15, 0.15); /* radius copied */
  assert_vec(o->voids[0].pose.xyz, -0.6, 0, 0.2);
  ck_assert_close(o->eta, 2.5, 0); /* its own */
  ck_assert_close(o->influence, 0.08, 0);
  ck_assert_int_eq(o->contact, FIRAS_CONTACT_SENSED);

  o = &sc.objects[2];
  ck_assert_int_eq(o->num_primitives, 4);
  ck_assert_int_eq(o->primitives[0].type, FIRAS_PRIM_CONE);
  assert_vec(o->primitives[0].size, 0.1, 0.2, 0.1);
  ck_assert_int_eq(o->primitives[1].type, FIRAS_PRIM_ELLIPSOID);
  assert_vec(o->primitives[1].size, 0.1, 0.05, 0.08);
  assert_vec(o->primitives[1].exponents, 0, 0, 0);
  ck_assert_int_eq(o->primitives[2].type, FIRAS_PRIM_SUPERQUADRIC);
  assert_vec(o->primitives[2].size, 0.1, 0.1, 0.05);
  assert_vec(o->primitives[2].exponents, 4, 4, 2);
  assert_vec(o->primitives[2].pose.rpy, 0.1, 0.2, 0.3);
  ck_assert_int_eq(o->primitives[3].type, FIRAS_PRIM_SPHERE);
  assert_vec(o->primitives[3].size, 0.07, 0.07, 0.07);
  ck_assert_int_eq(o->contact, FIRAS_CONTACT_PHYSICAL);

  const firas_control_spec_t *ctl = &sc.control;
  ck_assert_int_eq(ctl->potential, FIRAS_POTENTIAL_DISTANCE);
  ck_assert_close(ctl->eta, 1.5, 0);
  ck_assert_close(ctl->influence, 0.1, 0);
  ck_assert_close(ctl->eta_q, 0.05, 0);
  ck_assert_close(ctl->rho_q[0], 0.3, 0); /* the joint's own beats control's */
  ck_assert_close(ctl->approach_speed, 0.3, 0);

  ck_assert_int_eq(sc.psps_given, 1);
  ck_assert_int_eq(sc.num_psps, 2);
  ck_assert_int_eq(sc.psps[0].link, 0);
  assert_vec(sc.psps[0].point, 0, 0, 0.15);
  ck_assert_close(sc.psps[0].radius, 0.03, 0);
  ck_assert_int_eq(sc.psps[1].link, 0); /* given by the joint's name */
  assert_vec(sc.psps[1].point, 0, 0, 0.3);
}
END_TEST

START_TEST(test_barrier_defaults)
{
  /* no objects, no new keys: the loader's defaults */
  parse_edit_ok("\"xi2\": 30", "\"xi2\": 30", &sc);
  const firas_control_spec_t *ctl = &sc.control;
  ck_assert_int_eq(sc.num_objects, 0);
  ck_assert_int_eq(ctl->potential, FIRAS_POTENTIAL_PAPER);
  ck_assert_close(ctl->eta, 0, 0);       /* unused without objects */
  ck_assert_close(ctl->influence, 0, 0);
  ck_assert_close(ctl->eta_q, 0, 0);     /* no barrier unless asked for */
  ck_assert_close(ctl->rho_q[0], 0.2, 0); /* range 4: min(0.2, 4/4) */
  ck_assert_close(ctl->approach_speed, 0.25, 0);
  ck_assert_close(ctl->goal_radius, 0.1, 0); /* the goal-aware repulsion on */
  ck_assert_int_eq(sc.psps_given, 0);
  /* the automatic PSPs: 0.3 m at radius 0.03, spacing <= 0.03: 10
   * intervals, 11 spheres, each covering its 0.03 m of capsule; the tool is
   * the tip, so the last one serves it */
  ck_assert_int_eq(sc.num_psps, 11);
  ck_assert_close(sc.psps[10].point[2], 0.3, 1e-15);
  ck_assert_close(sc.psps[4].point[2], 0.12, 1e-15);
  ck_assert_close(sc.psps[4].radius, sqrt(0.03 * 0.03 + 0.015 * 0.015), 1e-15);

  /* a short range caps the default reach at a quarter of it */
  parse_edit_ok("\"lower\": -2, \"upper\": 2", "\"lower\": 0.3, \"upper\": 0.7",
                &sc);
  ck_assert_close(sc.control.rho_q[0], 0.1, 1e-15);
  /* "objects": [] is no object: eta and influence stay optional */
  parse_edit_ok("\"initial\"", "\"objects\": [], \"initial\"", &sc);
  ck_assert_int_eq(sc.num_objects, 0);
  /* control's rho_q applies to a joint without its own */
  objects_edit_ok(", \"rho_q\": 0.3}", "}");
  ck_assert_close(sc.control.rho_q[0], 0.25, 0);
  /* the paper's form by name; eta_q 0 and the largest rho_q are accepted */
  objects_edit_ok("\"potential\": \"distance\"", "\"potential\": \"paper\"");
  ck_assert_int_eq(sc.control.potential, FIRAS_POTENTIAL_PAPER);
  objects_edit_ok("\"eta_q\": 0.05, \"rho_q\": 0.25",
                  "\"eta_q\": 0, \"rho_q\": 2");
  ck_assert_close(sc.control.eta_q, 0, 0);
  objects_edit_ok("\"rho_q\": 0.3}", "\"rho_q\": 2}");
  ck_assert_close(sc.control.rho_q[0], 2, 0);
  /* without "psps" the objects' scenario gets automatic ones too */
  objects_edit_ok("\"psps\": [\n    {\"link\": 0, \"point\": [0, 0, 0.15], "
                  "\"radius\": 0.03},\n    {\"link\": \"j1\", \"point\": "
                  "[0, 0, 0.3], \"radius\": 0.03}\n  ],\n", "");
  ck_assert_int_eq(sc.psps_given, 0);
  ck_assert_int_eq(sc.num_psps, 11);
}
END_TEST

/* A sphere obstacle of radius 0.05 on the link's axis beyond its tip: the
 * start clearance of the link is `gap` (m); the given PSP at the tip has
 * radius psp_r. The check must fire exactly at contact. */
static firas_status_t sphere_beyond_tip(double gap, double psp_r, char *err)
{
  double u[3] = {sin(0.5), 0, cos(0.5)}, d = 0.3 + 0.03 + 0.05 + gap;
  char to[160], psp[96];
  snprintf(to, sizeof to, "{\"type\": \"sphere\", \"xyz\": [%.17g, 0, %.17g], "
           "\"size\": [0.05]}", u[0] * d, u[2] * d);
  snprintf(psp, sizeof psp, "\"point\": [0, 0, 0.3], \"radius\": %.17g", psp_r);
  char *base = read_text(OBJECTS);
  char *a = variant(base, "{\"type\": \"sphere\", \"xyz\": [0, 0.6, 1.0], "
                          "\"size\": [0.07]}", to);
  char *b = variant(a, "\"point\": [0, 0, 0.3], \"radius\": 0.03", psp);
  firas_status_t st = firas_scenario_parse(b, "edit.json", &sc, err,
                                           FIRAS_ERR_LEN);
  free(b);
  free(a);
  free(base);
  return st;
}

/* A void may open through its object's primitives (tests/data/open_box.json:
 * a box minus an inner box poking 0.1 m out of its top face), and a void
 * touching them from inside still loads; one barely apart does not. */
START_TEST(test_open_void)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(FIRAS_TEST_DATA_DIR "/open_box.json",
                                          &sc, err, sizeof err);
  ck_assert_msg(st == FIRAS_OK, "%s", err);
  ck_assert_int_eq(sc.objects[1].num_voids, 1);
  ck_assert_int_eq(sc.objects[1].voids[0].type, FIRAS_PRIM_BOX);
  assert_vec(sc.objects[1].voids[0].pose.xyz, -0.6, 0, 0.3);
  /* a void through the floor too: a tube, open at both ends */
  objects_edit_ok("\"voids\": [{\"type\": \"sphere\", \"xyz\": [-0.6, 0, 0.2], "
                  "\"size\": [0.15]}]",
                  "\"voids\": [{\"type\": \"box\", \"xyz\": [-0.6, 0, 0.2], "
                  "\"size\": [0.15, 0.15, 0.3]}]");
  /* a sphere just off the top face: apart (1 mm) */
  ck_assert_int_eq(
      parse_objects_edit("\"voids\": [{\"type\": \"sphere\", \"xyz\": [-0.6, 0, "
                         "0.2], \"size\": [0.15]}]",
                         "\"voids\": [{\"type\": \"sphere\", \"xyz\": [-0.6, 0, "
                         "0.551], \"size\": [0.15]}]", &sc, err),
      FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "objects[1].voids[0]: expected a void that cuts "
                       "into") != NULL, "%s", err);
  /* ... and 1 mm into it: an opening */
  objects_edit_ok("\"voids\": [{\"type\": \"sphere\", \"xyz\": [-0.6, 0, 0.2], "
                  "\"size\": [0.15]}]",
                  "\"voids\": [{\"type\": \"sphere\", \"xyz\": [-0.6, 0, "
                  "0.549], \"size\": [0.15]}]");
}
END_TEST

START_TEST(test_start_clearance)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(sphere_beyond_tip(1e-4, 0.03, err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(sphere_beyond_tip(-1e-4, 0.03, err), FIRAS_ERR_SCENARIO);
  const char *want = "edit.json: initial.q: expected a start configuration "
                     "clear of every object, got link 0 (joint \"j1\")";
  ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "%s", err);
  ck_assert_msg(strstr(err, "into object \"odd\"") != NULL, "%s", err);
  /* a PSP sphere wider than the link counts too */
  ck_assert_msg(sphere_beyond_tip(0.02, 0.0499, err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(sphere_beyond_tip(0.02, 0.0501, err), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "initial.q: expected a start configuration clear "
                       "of every object, got PSP 1 on link 0") != NULL,
                "%s", err);
  /* inside a void is free space: a void around the whole arm is fine */
  objects_edit_ok("\"xyz\": [-0.6, 0, 0.2], \"size\": [0.2, 0.2, 0.2]}],\n"
                  "     \"voids\": [{\"type\": \"sphere\", \"xyz\": [-0.6, 0, "
                  "0.2], \"size\": [0.15]}]",
                  "\"xyz\": [0, 0, 0], \"size\": [0.5, 0.5, 0.5]}],\n"
                  "     \"voids\": [{\"type\": \"box\", \"xyz\": [0, 0, 0], "
                  "\"size\": [0.4, 0.4, 0.4]}]");
  /* ... but not a void too small for it */
  ck_assert_int_eq(
      parse_objects_edit("\"xyz\": [-0.6, 0, 0.2], \"size\": [0.2, 0.2, 0.2]}],\n"
                         "     \"voids\": [{\"type\": \"sphere\", \"xyz\": "
                         "[-0.6, 0, 0.2], \"size\": [0.15]}]",
                         "\"xyz\": [0, 0, 0], \"size\": [0.5, 0.5, 0.5]}],\n"
                         "     \"voids\": [{\"type\": \"box\", \"xyz\": [0, 0, "
                         "0.1], \"size\": [0.4, 0.4, 0.15]}]", &sc, err),
      FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "initial.q") != NULL &&
                strstr(err, "object \"shell\"") != NULL, "%s", err);
}
END_TEST

/* ---- inertia ------------------------------------------------------------- */

/* Capsule along +z from 0 to L: principal moments about its centre, from
 * the textbook cylinder and hemisphere formulas. */
static void capsule_reference(double m, double r, double L, double *axial,
                              double *transverse)
{
  double v_cyl = PI * r * r * L, v_hemi = 2.0 / 3.0 * PI * r * r * r;
  double rho = m / (v_cyl + 2 * v_hemi);
  double m_cyl = rho * v_cyl, m_hemi = rho * v_hemi;
  double d = L / 2 + 3 * r / 8; /* hemisphere com from the capsule centre */
  *axial = m_cyl * r * r / 2 + 2 * (2.0 / 5.0) * m_hemi * r * r;
  *transverse = m_cyl * (3 * r * r + L * L) / 12 +
                2 * (83.0 / 320.0 * m_hemi * r * r + m_hemi * d * d);
}

static const firas_joint_spec_t *capsule_link(const char *mass, const char *com,
                                              const char *tip,
                                              const char *radius)
{
  char link[256];
  snprintf(link, sizeof link,
           "\"link\": {\"mass\": %s, \"com\": %s,\n"
           "                \"shape\": {\"tip\": %s, \"radius\": %s}}",
           mass, com, tip, radius);
  parse_edit_ok("\"link\": {\"mass\": 1.0, \"com\": [0, 0, 0.15],\n"
                "                \"shape\": {\"tip\": [0, 0, 0.3], \"radius\": 0.03}}",
                link, &sc);
  ck_assert_int_eq(sc.joints[0].inertia_given, 0);
  return &sc.joints[0];
}

START_TEST(test_capsule_along_z)
{
  const firas_joint_spec_t *j =
      capsule_link("2.0", "[0, 0, 0.2]", "[0, 0, 0.4]", "0.05");
  double axial, transverse;
  capsule_reference(2.0, 0.05, 0.4, &axial, &transverse);
  ck_assert_close(j->inertia[0], transverse, 1e-12);
  ck_assert_close(j->inertia[1], transverse, 1e-12);
  ck_assert_close(j->inertia[2], axial, 1e-12);
  for (int k = 3; k < 6; k++) ck_assert_close(j->inertia[k], 0, 1e-15);
  /* sanity of the reference itself: between a bare rod and a long cylinder */
  ck_assert(transverse > 2.0 * 0.4 * 0.4 / 12);
}
END_TEST

START_TEST(test_capsule_along_x_offset_com)
{
  /* along x: ixx is the axial moment; com moved 0.1 off the centre along y
   * adds m d^2 to ixx and izz (parallel axes), not to iyy */
  const firas_joint_spec_t *j =
      capsule_link("1.5", "[0.15, 0.1, 0]", "[0.3, 0, 0]", "0.04");
  double axial, transverse;
  capsule_reference(1.5, 0.04, 0.3, &axial, &transverse);
  ck_assert_close(j->inertia[0], axial + 1.5 * 0.01, 1e-12);
  ck_assert_close(j->inertia[1], transverse, 1e-12);
  ck_assert_close(j->inertia[2], transverse + 1.5 * 0.01, 1e-12);
  for (int k = 3; k < 6; k++) ck_assert_close(j->inertia[k], 0, 1e-15);
}
END_TEST

START_TEST(test_capsule_sphere)
{
  /* tip at the origin: the capsule degenerates to a solid sphere */
  const firas_joint_spec_t *j =
      capsule_link("3.0", "[0, 0, 0]", "[0, 0, 0]", "0.1");
  for (int k = 0; k < 3; k++)
    ck_assert_close(j->inertia[k], 2.0 / 5.0 * 3.0 * 0.01, 1e-15);
  for (int k = 3; k < 6; k++) ck_assert_close(j->inertia[k], 0, 0);
}
END_TEST

/* Oblique capsule, com off its centre: against a direct numerical
 * integration of (|r|^2 E - r r') dm over the solid, r from the com. */
START_TEST(test_capsule_numerical)
{
  const double m = 2.0, rad = 0.05, tip[3] = {0.2, 0.1, 0.25};
  const double com[3] = {0.12, 0.03, 0.1};
  const firas_joint_spec_t *j =
      capsule_link("2.0", "[0.12, 0.03, 0.1]", "[0.2, 0.1, 0.25]", "0.05");
  const int N = 160;
  double lo[3], hi[3], h[3], S[6] = {0}, L2 = 0;
  for (int a = 0; a < 3; a++) {
    lo[a] = fmin(0, tip[a]) - rad;
    hi[a] = fmax(0, tip[a]) + rad;
    h[a] = (hi[a] - lo[a]) / N;
    L2 += tip[a] * tip[a];
  }
  long inside = 0;
  for (int i = 0; i < N; i++)
    for (int k = 0; k < N; k++)
      for (int l = 0; l < N; l++) {
        double p[3] = {lo[0] + (i + 0.5) * h[0], lo[1] + (k + 0.5) * h[1],
                       lo[2] + (l + 0.5) * h[2]};
        double t = (p[0] * tip[0] + p[1] * tip[1] + p[2] * tip[2]) / L2;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double dx = p[0] - t * tip[0], dy = p[1] - t * tip[1],
               dz = p[2] - t * tip[2];
        if (dx * dx + dy * dy + dz * dz > rad * rad) continue;
        double x = p[0] - com[0], y = p[1] - com[1], z = p[2] - com[2];
        S[0] += y * y + z * z;
        S[1] += x * x + z * z;
        S[2] += x * x + y * y;
        S[3] -= x * y;
        S[4] -= x * z;
        S[5] -= y * z;
        inside++;
      }
  double tr = 0;
  for (int k = 0; k < 6; k++) S[k] *= m / (double)inside;
  tr = S[0] + S[1] + S[2];
  for (int k = 0; k < 6; k++)
    ck_assert_close(j->inertia[k], S[k], 2e-3 * tr);
  /* the check has teeth: the com offset changes the answer far more */
  ck_assert(fabs(S[3]) > 2e-2 * tr);
}
END_TEST

/* shape.start: read as given, [0, 0, 0] without it; the default inertia
 * is that of the capsule [start, tip] (the same as [0, tip - start] about
 * com - start); a bad vector is refused naming the key. */
START_TEST(test_shape_start)
{
  const char *from = "\"shape\": {\"tip\": [0, 0, 0.3], \"radius\": 0.03}";
  parse_edit_ok(from, "\"shape\": {\"start\": [0.01, -0.02, 0.05], \"tip\": [0.1, 0, 0.4], "
                "\"radius\": 0.03}", &sc);
  const double want[3] = {0.01, -0.02, 0.05};
  for (int k = 0; k < 3; k++) ck_assert_close(sc.joints[0].start[k], want[k], 0);
  double I[6];
  memcpy(I, sc.joints[0].inertia, sizeof I);
  parse_edit_ok("\"com\": [0, 0, 0.15],\n                \"shape\": {\"tip\": [0, 0, 0.3], "
                "\"radius\": 0.03}",
                "\"com\": [-0.01, 0.02, 0.1],\n                \"shape\": {\"tip\": [0.09, "
                "0.02, 0.35], \"radius\": 0.03}", &sc);
  for (int k = 0; k < 6; k++) ck_assert_close(sc.joints[0].inertia[k], I[k], 1e-15);
  ck_assert(fabs(I[4]) > 1e-6); /* the oblique axis shows in ixz */
  parse_edit_ok(from, from, &sc);
  for (int k = 0; k < 3; k++) ck_assert_close(sc.joints[0].start[k], 0, 0);
  char err[FIRAS_ERR_LEN];
  const char *bad[][2] = {
      {"\"shape\": {\"start\": [0, 0], \"tip\": [0, 0, 0.3], \"radius\": 0.03}", "array of 3"},
      {"\"shape\": {\"start\": \"origin\", \"tip\": [0, 0, 0.3], \"radius\": 0.03}", "array of 3"},
      {"\"shape\": {\"start\": [0, \"a\", 0], \"tip\": [0, 0, 0.3], \"radius\": 0.03}", ""},
      {"\"shape\": {\"begin\": [0, 0, 0], \"tip\": [0, 0, 0.3], \"radius\": 0.03}", "unknown key"}};
  for (int i = 0; i < 4; i++) {
    ck_assert_int_eq(parse_edit(from, bad[i][0], &sc, err), FIRAS_ERR_SCENARIO);
    const char *path = i == 3 ? "edit.json: arm.joints[0].link.shape.begin: expected"
                              : "edit.json: arm.joints[0].link.shape.start";
    ck_assert_msg(strncmp(err, path, strlen(path)) == 0 && strstr(err, bad[i][1]) != NULL,
                  "%s", err);
  }
}
END_TEST

/* control.goal_radius: 0 turns the goal-aware repulsion off, a value is
 * read as given, a negative one is refused naming the key. */
START_TEST(test_goal_radius)
{
  parse_edit_ok("\"xi2\": 30", "\"xi2\": 30, \"goal_radius\": 0", &sc);
  ck_assert_close(sc.control.goal_radius, 0, 0);
  parse_edit_ok("\"xi2\": 30", "\"xi2\": 30, \"goal_radius\": 0.25", &sc);
  ck_assert_close(sc.control.goal_radius, 0.25, 0);
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(parse_edit("\"xi2\": 30", "\"xi2\": 30, \"goal_radius\": -1", &sc, err),
                   FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "control.goal_radius") && strstr(err, ">= 0"), "%s", err);
}
END_TEST

/* The reach bound is tight and never refuses a reachable point: the
 * minimal arm (one joint, tool 0.3 m out) stretched sideways reaches
 * [0.3, 0, 0] (q = pi/2, inside its limits); 2 mm past it is within the
 * tolerance, 6 mm past is refused; a prismatic joint's travel counts. */
START_TEST(test_reach_bound)
{
  const char *goal = "\"goal\": [0.2, 0, 0.2]";
  parse_edit_ok(goal, "\"goal\": [0.3, 0, 0]", &sc);
  parse_edit_ok(goal, "\"goal\": [0.302, 0, 0]", &sc);
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(parse_edit(goal, "\"goal\": [0.306, 0, 0]", &sc, err), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "plan[0].goal: expected a point within the arm's reach (0.3 m"),
                "%s", err);
  /* the joint made prismatic along z, travel 0.5: the tool reaches 0.8 m up */
  char *base = read_text(MINIMAL);
  char *a = variant(base, "\"type\": \"revolute\"", "\"type\": \"prismatic\"");
  char *b = variant(a, "\"axis\": [0, 1, 0]", "\"axis\": [0, 0, 1]");
  char *c = variant(b, "\"lower\": -2, \"upper\": 2", "\"lower\": -0.2, \"upper\": 0.5");
  char *d = variant(c, "\"q\": [0.5]", "\"q\": [0.1]");
  char *e = variant(d, goal, "\"goal\": [0, 0, 0.8]");
  ck_assert_msg(firas_scenario_parse(e, "p.json", &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  free(e), free(d), free(c), free(b), free(a), free(base);
}
END_TEST

/* ---- errors -------------------------------------------------------------- */

/* Each broken file, the location its error must name, and a fragment of
 * what it must say. A location starting with ':' is LINE:COL of a syntax
 * error; otherwise it is the JSON path. */
static const struct {
  const char *file, *where, *says;
} bad_files[] = {
    {"com_short.json", "arm.joints[0].link.com", "array of 3"},
    {"ctl_approach_speed_zero.json", "control.approach_speed", "> 0"},
    {"ctl_eta_missing.json", "control.eta", "required when there are objects"},
    {"ctl_eta_q_negative.json", "control.eta_q", ">= 0"},
    {"ctl_eta_zero.json", "control.eta", "> 0"},
    {"ctl_influence_missing.json", "control.influence", "required when there are objects"},
    {"ctl_influence_negative.json", "control.influence", "> 0"},
    {"ctl_rho_q_too_large.json", "control.rho_q", "half the range 4 of joint \"j1\""},
    {"ctl_unknown_potential.json", "control.potential", "\"paper\" or \"distance\""},
    {"description_number.json", "description", "a string"},
    {"dt_too_large.json", "sim.dt", "(0, 0.01]"},
    {"duplicate_joint_name.json", "arm.joints[1].name", "unique"},
    {"effort_string.json", "arm.joints[0].limits.effort", "got the string"},
    {"empty_file.json", ":1:1", "end of input"},
    {"empty_plan.json", "plan", "1 to 32 operations"},
    {"gravity_element_string.json", "gravity[1]", "finite number"},
    {"gravity_short.json", "gravity", "array of 3"},
    {"gravity_string.json", "gravity", "array of 3"},
    {"huge_negative_com.json", "arm.joints[0].link.com[1]", "-inf"},
    {"huge_number.json", "arm.joints[0].limits.effort", "inf"},
    {"inertia_negative.json", "arm.joints[0].link.inertia", "positive-definite"},
    {"inertia_not_pd.json", "arm.joints[0].link.inertia", "positive-definite"},
    {"inertia_short.json", "arm.joints[0].link.inertia", "array of 6"},
    {"inertia_triangle.json", "arm.joints[0].link.inertia", "physically"},
    {"initial_in_obstacle.json", "initial.q", "link 0 (joint \"j1\")"},
    {"initial_psp_in_obstacle.json", "initial.q", "PSP 1 on link 0"},
    {"initial_touching_obstacle.json", "initial.q", "into object \"odd\""},
    {"joint_not_object.json", "arm.joints[0]", "an object"},
    {"joint_rho_q_zero.json", "arm.joints[0].limits.rho_q", "in (0, 2]"},
    {"kp_negative.json", "control.kp[1]", ">= 0"},
    {"kp_object.json", "control.kp", "or an array"},
    {"kp_scalar_negative.json", "control.kp", ">= 0"},
    {"lower_ge_upper.json", "arm.joints[0].limits.upper", "above lower"},
    {"mass_negative.json", "arm.joints[0].link.mass", "> 0, got -1"},
    {"mass_zero.json", "arm.joints[0].link.mass", "> 0, got 0"},
    {"missing_mass.json", "arm.joints[0].link.mass", "missing"},
    {"missing_rpy.json", "arm.base.rpy", "missing"},
    {"missing_sim.json", "sim", "missing"},
    {"missing_velocity.json", "arm.joints[0].limits.velocity", "missing"},
    {"name_empty.json", "name", "1 to 63"},
    {"name_too_long.json", "name", "70 characters"},
    {"no_joints.json", "arm.joints", "1 to 16 joints"},
    {"obj_duplicate_name.json", "objects[2].name", "unique object name"},
    {"obj_eta_negative.json", "objects[1].eta", "> 0"},
    {"obj_exponent_small.json", "objects[2].primitives[2].exponents[1]", "in [2, 100]"},
    {"obj_exponents_for_box.json", "objects[0].primitives[0].exponents", "only a superquadric"},
    {"obj_exponents_missing.json", "objects[2].primitives[2].exponents", "missing"},
    {"obj_influence_zero.json", "objects[1].influence", "> 0, got 0"},
    {"obj_missing_xyz.json", "objects[2].primitives[0].xyz", "missing"},
    {"obj_no_primitives.json", "objects[1].primitives", "1 to 8 primitives"},
    {"obj_not_array.json", "objects", "an array of 0 to 32 objects"},
    {"obj_size_length_box.json", "objects[0].primitives[0].size", "half-extents for a box"},
    {"obj_size_length_cylinder.json", "objects[0].primitives[1].size", "[radius, half_height] for a cylinder"},
    {"obj_size_length_sphere.json", "objects[2].primitives[3].size", "[radius] for a sphere"},
    {"obj_size_negative.json", "objects[2].primitives[3].size[0]", "in (0, 100], got -0.07"},
    {"obj_size_zero.json", "objects[0].primitives[0].size[1]", "in (0, 100], got 0"},
    {"obj_size_huge.json", "objects[2].primitives[2].size[0]", "in (0, 100], got 401"},
    {"obj_too_elongated.json", "objects[2].primitives[2]", "too elongated for its search"},
    {"obj_too_many.json", "objects", "33 elements"},
    {"obj_too_many_primitives.json", "objects[0].primitives", "9 elements"},
    {"obj_too_many_voids.json", "objects[1].voids", "0 to 8 voids"},
    {"obj_type_missing.json", "objects[2].primitives[0].type", "missing"},
    {"obj_unknown_contact.json", "objects[1].contact", "\"physical\" or \"sensed\""},
    {"obj_unknown_key_primitive.json", "objects[0].primitives[1].sizes", "unknown key"},
    {"obj_unknown_type.json", "objects[2].primitives[0].type", "\"superquadric\", got the string \"pyramid\""},
    {"obj_void_apart.json", "objects[1].voids[0]", "a void that cuts into object \"shell\"'s primitives, got one 0.3 m clear of them"},
    {"obj_void_swallows.json", "objects[1].voids[0]", "a void that leaves material of object \"shell\", got one holding its whole primitive 0"},
    {"plan_goal_off_plane.json", "plan[0].goal", "in the plane the arm's tool moves in (normal [0, 1, 0] through [0.3963, 0, 0.4254]), within the op's tolerance 0.005 m, got one 0.1 m off it"},
    {"plan_goal_out_of_reach.json", "plan[0].goal", "within the arm's reach (0.3 m from its first joint at [0, 0, 0], with the op's tolerance 0.005 m), got one 0.5385 m from that joint"},
    {"plan_path_point_off_plane.json", "plan[0].points[1].point", "got one 0.03 m off it"},
    {"plan_via_out_of_reach.json", "plan[0].via[1].point", "got one 0.9 m from that joint"},
    {"psp_link_fraction.json", "psps[0].link", "got 0.5"},
    {"psp_link_negative.json", "psps[0].link", "0 to 0"},
    {"psp_link_out_of_range.json", "psps[0].link", "0 to 0"},
    {"psp_link_unknown_name.json", "psps[1].link", "no such joint"},
    {"psp_point_short.json", "psps[0].point", "array of 3"},
    {"psp_radius_negative.json", "psps[0].radius", ">= 0"},
    {"psps_auto_too_many.json", "arm.joints", "at most 256 PSPs"},
    {"psps_empty.json", "psps", "1 to 256 PSPs"},
    {"psps_too_many.json", "psps", "257 elements"},
    {"q_on_limit.json", "initial.q[0]", "strictly inside"},
    {"q_outside_limits.json", "initial.q[0]", "strictly inside"},
    {"q_wrong_length.json", "initial.q", "one per joint"},
    {"radius_zero.json", "arm.joints[0].link.shape.radius", "> 0"},
    {"repeated_key.json", "arm.joints[0].link.mass", "once"},
    {"rest_speed_negative.json", "plan[0].rest_speed", "> 0"},
    {"op_path_no_points.json", "plan[0].points", "missing"},
    {"op_path_empty.json", "plan[0].points", "1 to 32 points, got an array of 0"},
    {"op_path_too_many.json", "plan[0].points", "33 elements"},
    {"op_path_point_not_object.json", "plan[0].points[0]", "a point of the path"},
    {"op_path_tolerance_zero.json", "plan[0].points[0].tolerance", "> 0 (m), got 0"},
    {"op_path_last_tolerance.json", "plan[0].points[1].tolerance", "no tolerance on the last point"},
    {"op_path_goal_key.json", "plan[0].goal", "unknown key"},
    {"op_path_point_short.json", "plan[0].points[0].point", "array of 3"},
    {"op_hold_no_duration.json", "plan[1].duration", "missing"},
    {"op_hold_duration_zero.json", "plan[1].duration", "> 0 (s of sim time), got 0"},
    {"op_hold_timeout_short.json", "plan[1].timeout", "> duration (8 s), got 8"},
    {"op_move_duration.json", "plan[0].duration", "unknown key"},
    {"op_not_string.json", "plan[0].op", "\"move\", \"path\" or \"hold\", got 1"},
    {"att_both_forms.json", "plan[0].attitude", "got both"},
    {"att_neither.json", "plan[0].attitude", "got neither"},
    {"att_axis_zero.json", "plan[0].attitude.axis", "non-zero vector (tool frame)"},
    {"att_direction_missing.json", "plan[0].attitude.direction", "missing"},
    {"att_direction_zero.json", "plan[0].attitude.direction", "non-zero vector (world frame)"},
    {"att_angle_zero.json", "plan[0].attitude.angle", "in (0, 3.14159"},
    {"att_angle_beyond_pi.json", "plan[0].attitude.angle", "got 4"},
    {"att_gain_missing.json", "plan[0].attitude.gain", "missing"},
    {"att_gain_negative.json", "plan[0].attitude.gain", "> 0 (N.m/rad), got -2"},
    {"att_unknown_key.json", "plan[0].attitude.gains", "unknown key"},
    {"att_not_object.json", "plan[0].attitude", "an object"},
    {"via_not_array.json", "plan[1].via", "0 to 16 via-points, got an object"},
    {"via_too_many.json", "plan[1].via", "17 elements"},
    {"via_point_missing.json", "plan[1].via[1].point", "missing"},
    {"via_q_outside.json", "plan[1].via[1].q[0]", "strictly inside the limits of joint \"j1\""},
    {"via_q_wrong_length.json", "plan[1].via[0].q", "one per joint"},
    {"via_posture_gain_missing.json", "plan[1].posture_gain", "required when a via gives q"},
    {"via_posture_gain_without_q.json", "plan[1].posture_gain", "no via gives one"},
    {"via_posture_gain_zero.json", "plan[1].posture_gain", "> 0"},
    {"via_unknown_key.json", "plan[1].via[0].posture", "unknown key"},
    {"unlock_attempts_fraction.json", "plan[0].unlock.attempts", "an integer in [0, 1000], got 2.5"},
    {"unlock_attempts_negative.json", "plan[0].unlock.attempts", "got -1"},
    {"unlock_time_negative.json", "plan[0].unlock.time", ">= 0"},
    {"unlock_unknown_key.json", "plan[0].unlock.attempt", "unknown key"},
    {"retries_fraction.json", "plan[0].retries", "an integer in [0, 100] (ACTIONs decision may send for this op after the first), got 1.5"},
    {"retries_too_many.json", "plan[0].retries", "got 101"},
    {"mission_policy_unknown.json", "mission.on_failure", "\"stop\", \"skip\" or \"hold\", got the string \"retry\""},
    {"mission_hold_time_zero.json", "mission.hold_time", "> 0 (s of sim time), got 0"},
    {"mission_unknown_key.json", "mission.policy", "unknown key"},
    {"mission_not_object.json", "mission", "an object"},
    {"mission_plan_seed_zero.json", "mission.plan_seed", "an integer in [1, 2147483647], got 0"},
    {"camera_eye_short.json", "camera.eye", "array of 3"},
    {"camera_fov_180.json", "camera.fov", "degrees"},
    {"camera_same_points.json", "camera.target", "other than camera.eye"},
    {"camera_unknown_key.json", "camera.up", ""},
    {"camera_not_object.json", "camera", "an object"},
    {"revolute_lower_beyond_pi.json", "arm.joints[0].limits.lower", "[-pi, pi]"},
    {"revolute_upper_beyond_pi.json", "arm.joints[0].limits.upper", "[-pi, pi]"},
    {"second_joint_mass.json", "arm.joints[1].link.mass", "> 0"},
    {"stall_time_zero.json", "control.stall_time", "> 0"},
    {"syntax_missing_comma.json", ":15:3", "syntax error"},
    {"syntax_nan.json", ":10:41", "near 'NaN"},
    {"syntax_trailing.json", ":20:1", "syntax error"},
    {"syntax_truncated.json", ":16:1", "end of input"},
    {"tolerance_zero.json", "plan[0].tolerance", "> 0"},
    {"too_many_joints.json", "arm.joints", "17 elements"},
    {"too_many_ops.json", "plan", "33 elements"},
    {"top_level_array.json", "(top level)", "an object"},
    {"unknown_joint_type.json", "arm.joints[0].type", "\"prismatic\""},
    {"unknown_key_link.json", "arm.joints[0].link.masss", "unknown key"},
    {"unknown_key_plan.json", "plan[0].timout", "unknown key"},
    {"unknown_key_top.json", "obstacles", "unknown key"},
    {"unknown_op.json", "plan[0].op", "\"move\", \"path\" or \"hold\", got the string \"grasp\""},
    {"watchdog_negative.json", "sim.watchdog", "> 0"},
    {"xi1_negative.json", "control.xi1", ">= 0"},
    {"zero_axis.json", "arm.joints[0].axis", "non-zero"},
};
#define NUM_BAD ((int)(sizeof bad_files / sizeof bad_files[0]))

START_TEST(test_bad_file)
{
  const char *file = bad_files[_i].file;
  char path[1024], err[FIRAS_ERR_LEN], want[1400];
  snprintf(path, sizeof path, "%s/%s", BAD_DIR, file);
  memset(err, 'x', sizeof err);
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  ck_assert_msg(st == FIRAS_ERR_SCENARIO, "%s: status %d, err '%s'", file,
                (int)st, st == FIRAS_OK ? "" : err);
  ck_assert_msg(strchr(err, '\n') == NULL, "%s: not one line: %s", file, err);
  ck_assert_msg(strlen(err) < sizeof err - 1, "%s: truncated: %s", file, err);
  /* FILE: PATH: expected ...   or   FILE:LINE:COL: expected ... */
  if (bad_files[_i].where[0] == ':')
    snprintf(want, sizeof want, "%s%s: expected ", path, bad_files[_i].where);
  else
    snprintf(want, sizeof want, "%s: %s: expected ", path, bad_files[_i].where);
  ck_assert_msg(strncmp(err, want, strlen(want)) == 0,
                "%s:\n  got  '%s'\n  want '%s...'", file, err, want);
  ck_assert_msg(strstr(err, bad_files[_i].says) != NULL,
                "%s: '%s' does not say '%s'", file, err, bad_files[_i].says);
}
END_TEST

/* Every file in tests/data/bad/ is in the table, and vice versa. */
START_TEST(test_bad_dir_matches_table)
{
  DIR *d = opendir(BAD_DIR);
  ck_assert_ptr_nonnull(d);
  int seen = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.') continue;
    int found = 0;
    for (int i = 0; i < NUM_BAD; i++)
      found |= strcmp(bad_files[i].file, e->d_name) == 0;
    ck_assert_msg(found, "%s/%s has no entry in bad_files[]", BAD_DIR,
                  e->d_name);
    seen++;
  }
  closedir(d);
  ck_assert_int_eq(seen, NUM_BAD);
  ck_assert_int_ge(NUM_BAD, 15);
}
END_TEST

START_TEST(test_minimal_is_valid)
{
  /* the template every bad file derives from is itself fine */
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(MINIMAL, &sc, err, sizeof err) == FIRAS_OK,
                "%s", err);
  ck_assert_str_eq(err, "");
}
END_TEST

START_TEST(test_io_errors)
{
  char err[FIRAS_ERR_LEN];
  const char *missing = BAD_DIR "/no-such-file.json";
  ck_assert_int_eq(firas_scenario_load(missing, &sc, err, sizeof err),
                   FIRAS_ERR_IO);
  ck_assert_msg(strncmp(err, missing, strlen(missing)) == 0, "%s", err);
  ck_assert_msg(strstr(err, strerror(ENOENT)) != NULL, "%s", err);
  /* Neither a folder, a device nor a FIFO is read (a FIFO without a
   * writer would block the open, /dev/zero never ends). */
  const char *odd[] = {BAD_DIR, "/dev/zero", NULL};
  char fifo[] = "/tmp/firas-scenario-fifo-XXXXXX";
  ck_assert_ptr_nonnull(mkdtemp(fifo));
  char fifo_path[sizeof fifo + 8];
  snprintf(fifo_path, sizeof fifo_path, "%s/f", fifo);
  ck_assert_int_eq(mkfifo(fifo_path, 0600), 0);
  odd[2] = fifo_path;
  for (int i = 0; i < 3; i++) {
    ck_assert_int_eq(firas_scenario_load(odd[i], &sc, err, sizeof err),
                     FIRAS_ERR_IO);
    ck_assert_msg(strstr(err, odd[i]) == err && strstr(err, "not a regular file"),
                  "%s", err);
  }
  unlink(fifo_path);
  rmdir(fifo);
}
END_TEST

START_TEST(test_too_large)
{
  /* One byte over the bound is refused before it is read. */
  char path[] = "/tmp/firas-scenario-XXXXXX";
  int fd = mkstemp(path);
  ck_assert_int_ge(fd, 0);
  ck_assert_int_eq(ftruncate(fd, FIRAS_SCENARIO_MAX_BYTES + 1), 0);
  close(fd);
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  unlink(path);
  ck_assert_int_eq(st, FIRAS_ERR_IO);
  ck_assert_msg(strstr(err, "larger than") != NULL, "%s", err);
}
END_TEST

START_TEST(test_nul_byte)
{
  char path[] = "/tmp/firas-scenario-XXXXXX";
  int fd = mkstemp(path);
  ck_assert_int_ge(fd, 0);
  ck_assert_int_eq(write(fd, "{}\0{\"x\": 1}", 11), 11);
  close(fd);
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  unlink(path);
  ck_assert_int_eq(st, FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "NUL byte") != NULL, "%s", err);
}
END_TEST

START_TEST(test_api_arguments)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(firas_scenario_load(NULL, &sc, err, sizeof err),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_scenario_load(MINIMAL, NULL, err, sizeof err),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_scenario_parse(NULL, "x", &sc, err, sizeof err),
                   FIRAS_ERR_INVALID_ARG);
  /* no error buffer: still a status, no crash */
  ck_assert_int_eq(firas_scenario_parse("[]", "x", &sc, NULL, 0),
                   FIRAS_ERR_SCENARIO);
  ck_assert_int_eq(firas_scenario_load(MINIMAL, &sc, NULL, 0), FIRAS_OK);
  /* a short buffer is truncated, never overrun */
  char small[12];
  memset(small, 'x', sizeof small);
  ck_assert_int_eq(firas_scenario_parse("[]", "source.json", &sc, small, 8),
                   FIRAS_ERR_SCENARIO);
  ck_assert_str_eq(small, "source.");
  ck_assert_int_eq(small[8], 'x');
  /* an unnamed source */
  ck_assert_int_eq(firas_scenario_parse("{", NULL, &sc, err, sizeof err),
                   FIRAS_ERR_SCENARIO);
  ck_assert_msg(strncmp(err, "<string>:1:2: expected valid JSON", 33) == 0,
                "%s", err);
}
END_TEST

START_TEST(test_message_stays_one_line)
{
  /* a key with a newline in it (JSON escape) must not break the line */
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(parse_edit("\"mass\": 1.0", "\"ma\\nss\": 1.0", &sc, err),
                   FIRAS_ERR_SCENARIO);
  ck_assert_msg(strchr(err, '\n') == NULL, "%s", err);
  ck_assert_msg(strncmp(err, "edit.json: arm.joints[0].link.ma?ss: ", 37) == 0,
                "%s", err);
}
END_TEST

/* ---- runner -------------------------------------------------------------- */

const firas_tcase_t firas_tcases[] = {
    {"scenario", "shipped", 0, NULL, NULL,
     {FIRAS_TEST(test_shipped_all_load), FIRAS_TEST(test_shipped_arms), FIRAS_TEST(test_theta4_values)}},
    /* world distances are slow in a Debug build */
    {"scenario", "values", 60, NULL, NULL,
     {FIRAS_TEST(test_kp_scalar), FIRAS_TEST(test_axis_normalised), FIRAS_TEST(test_optional_keys), FIRAS_TEST(test_plan_ops), FIRAS_TEST(test_mission_keys), FIRAS_TEST(test_comments_and_description), FIRAS_TEST(test_limits_range), FIRAS_TEST(test_max_joints), FIRAS_TEST(test_given_inertia), FIRAS_TEST(test_failure_leaves_zeroes), FIRAS_TEST(test_objects_values), FIRAS_TEST(test_barrier_defaults), FIRAS_TEST(test_goal_radius), FIRAS_TEST(test_reach_bound), FIRAS_TEST(test_start_clearance), FIRAS_TEST(test_open_void)}},
    {"scenario", "inertia", 60, NULL, NULL,
     {FIRAS_TEST(test_capsule_along_z), FIRAS_TEST(test_capsule_along_x_offset_com), FIRAS_TEST(test_capsule_sphere), FIRAS_TEST(test_capsule_numerical), FIRAS_TEST(test_shape_start)}},
    {"scenario", "errors", 60, NULL, NULL,
     {FIRAS_TEST(test_minimal_is_valid), FIRAS_TEST_LOOP(test_bad_file, 0, NUM_BAD),
      FIRAS_TEST(test_bad_dir_matches_table), FIRAS_TEST(test_io_errors), FIRAS_TEST(test_too_large), FIRAS_TEST(test_nul_byte), FIRAS_TEST(test_api_arguments), FIRAS_TEST(test_message_stays_one_line)}},
    {NULL}};
