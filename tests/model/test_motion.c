/*
 * The evolving world in model/ (motion.h): each motion's displacement and
 * velocity, presence, rigid translation of built objects (f0 kept and
 * pose-invariant), and the loader's "motion", "appears_at",
 * "disappears_at" keys with every refusal naming its JSON path.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check_main.h"
#include "firas/motion.h"
#include "firas/scenario.h"
#include "firas/world.h"

#define BASE FIRAS_SCENARIO_DIR "/obstacle.json"
#define OBJ "\"name\": \"block\","

#define ck_close(a, b, tol)                                                    \
  ck_assert_msg(fabs((a) - (b)) <= (tol), "%s = %.12g, expected %.12g", #a,   \
                (double)(a), (double)(b))

static firas_scenario_t sc;
static char err[FIRAS_ERR_LEN];

/* obstacle.json with `extra` inserted after the block's name; the status. */
static firas_status_t parse_with(const char *extra)
{
  FILE *f = fopen(BASE, "rb");
  ck_assert_ptr_nonnull(f);
  static char text[65536], out[70000];
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = '\0';
  const char *at = strstr(text, OBJ);
  ck_assert_ptr_nonnull(at);
  size_t head = (size_t)(at - text) + strlen(OBJ);
  snprintf(out, sizeof out, "%.*s %s %s", (int)head, text, extra, text + head);
  err[0] = '\0';
  return firas_scenario_parse(out, "m.json", &sc, err, sizeof err);
}

static void refused(const char *extra, const char *line)
{
  firas_status_t st = parse_with(extra);
  ck_assert_msg(st == FIRAS_ERR_SCENARIO, "'%s' accepted", extra);
  ck_assert_msg(strstr(err, line) != NULL, "'%s': got '%s', expected '%s'",
                extra, err, line);
}

START_TEST(test_linear)
{
  ck_assert_int_eq(parse_with("\"motion\": {\"type\": \"linear\", \"velocity\": "
                              "[0.1, 0, -0.2], \"start\": 1, \"duration\": 2},"),
                   FIRAS_OK);
  const firas_object_spec_t *o = &sc.objects[0];
  ck_assert_int_eq(o->motion.kind, FIRAS_MOTION_LINEAR);
  double d[3], v[3];
  int pr;
  ck_assert_int_eq(firas_object_motion_at(o, 0.5, d, v, &pr), FIRAS_OK);
  ck_close(d[0], 0, 0); ck_close(v[0], 0, 0); ck_assert_int_eq(pr, 1);
  firas_object_motion_at(o, 2.0, d, v, &pr);
  ck_close(d[0], 0.1, 1e-15); ck_close(d[2], -0.2, 1e-15); ck_close(v[2], -0.2, 0);
  firas_object_motion_at(o, 10.0, d, v, &pr); /* held at the end */
  ck_close(d[0], 0.2, 1e-15); ck_close(v[0], 0, 0);
  ck_assert_int_eq(firas_object_evolves(o), 1);
  /* duration defaults to for ever, start to 0 */
  ck_assert_int_eq(parse_with("\"motion\": {\"type\": \"linear\", \"velocity\": [0, 1, 0]},"),
                   FIRAS_OK);
  firas_object_motion_at(&sc.objects[0], 100.0, d, v, NULL);
  ck_close(d[1], 100.0, 1e-12); ck_close(v[1], 1, 0);
}
END_TEST

START_TEST(test_periodic)
{
  ck_assert_int_eq(parse_with("\"motion\": {\"type\": \"periodic\", \"axis\": [0, 2, 0], "
                              "\"amplitude\": 0.1, \"period\": 4, \"phase\": 0.5},"),
                   FIRAS_OK);
  const firas_object_spec_t *o = &sc.objects[0];
  ck_close(o->motion.axis[1], 1.0, 1e-15); /* normalised */
  const double w = 2 * M_PI / 4;
  for (double t = 0; t < 8; t += 0.37) {
    double d[3], v[3], dp[3], dm[3];
    firas_object_motion_at(o, t, d, v, NULL);
    ck_close(d[1], 0.1 * sin(w * t + 0.5), 1e-15);
    firas_object_motion_at(o, t + 1e-6, dp, NULL, NULL);
    firas_object_motion_at(o, t - 1e-6, dm, NULL, NULL);
    ck_close(v[1], (dp[1] - dm[1]) / 2e-6, 1e-8); /* v = dd/dt */
    ck_close(d[0], 0, 0);
  }
}
END_TEST

START_TEST(test_waypoints)
{
  ck_assert_int_eq(parse_with("\"motion\": {\"type\": \"waypoints\", \"waypoints\": ["
                              "{\"t\": 1, \"xyz\": [0, 0, 0]}, {\"t\": 2, \"xyz\": [0.2, 0, 0]},"
                              "{\"t\": 4, \"xyz\": [0.2, 0.4, 0]}]},"),
                   FIRAS_OK);
  const firas_object_spec_t *o = &sc.objects[0];
  ck_assert_int_eq(o->motion.num_waypoints, 3);
  double d[3], v[3];
  firas_object_motion_at(o, 0.0, d, v, NULL);
  ck_close(d[0], 0, 0); ck_close(v[0], 0, 0);
  firas_object_motion_at(o, 1.5, d, v, NULL);
  ck_close(d[0], 0.1, 1e-15); ck_close(v[0], 0.2, 1e-15);
  firas_object_motion_at(o, 3.0, d, v, NULL);
  ck_close(d[0], 0.2, 1e-15); ck_close(d[1], 0.2, 1e-15); ck_close(v[1], 0.2, 1e-15);
  ck_close(v[0], 0, 1e-15);
  firas_object_motion_at(o, 9.0, d, v, NULL);
  ck_close(d[1], 0.4, 0); ck_close(v[1], 0, 0);
}
END_TEST

START_TEST(test_presence)
{
  ck_assert_int_eq(parse_with(""), FIRAS_OK);
  const firas_object_spec_t *o = &sc.objects[0];
  ck_assert_int_eq(firas_object_evolves(o), 0);
  ck_assert(o->disappears_at == 0); /* never */
  int pr;
  ck_assert_int_eq(firas_object_motion_at(o, 1e6, NULL, NULL, &pr), FIRAS_OK);
  ck_assert_int_eq(pr, 1);
  ck_assert_int_eq(parse_with("\"appears_at\": 1.5, \"disappears_at\": 3,"), FIRAS_OK);
  ck_assert_int_eq(firas_object_evolves(o), 1);
  firas_object_motion_at(o, 1.49, NULL, NULL, &pr); ck_assert_int_eq(pr, 0);
  firas_object_motion_at(o, 1.5, NULL, NULL, &pr); ck_assert_int_eq(pr, 1);
  firas_object_motion_at(o, 3.0, NULL, NULL, &pr); ck_assert_int_eq(pr, 0);
  double d[3] = {9, 9, 9};
  ck_assert_int_eq(firas_object_motion_at(o, NAN, d, NULL, &pr), FIRAS_ERR_NONFINITE);
  ck_close(d[0], 0, 0); ck_assert_int_eq(pr, 0);
  ck_assert_int_eq(firas_object_motion_at(NULL, 0, d, NULL, &pr), FIRAS_ERR_INVALID_ARG);
}
END_TEST

START_TEST(test_refusals)
{
  refused("\"motion\": 3,", "m.json: objects[0].motion: expected an object (a motion), got");
  refused("\"motion\": {\"type\": \"spin\"},", "m.json: objects[0].motion.type: expected");
  refused("\"motion\": {\"velocity\": [0, 0, 0]},", "m.json: objects[0].motion.type:");
  refused("\"motion\": {\"type\": \"linear\"},", "m.json: objects[0].motion.velocity:");
  refused("\"motion\": {\"type\": \"linear\", \"velocity\": [0, 0]},",
          "m.json: objects[0].motion.velocity: expected an array of 3");
  refused("\"motion\": {\"type\": \"linear\", \"velocity\": [0, 0, 0], \"start\": -1},",
          "m.json: objects[0].motion.start: expected a number >= 0");
  refused("\"motion\": {\"type\": \"linear\", \"velocity\": [0, 0, 0], \"duration\": 0},",
          "m.json: objects[0].motion.duration: expected a number > 0");
  refused("\"motion\": {\"type\": \"linear\", \"velocity\": [0, 0, 0], \"amplitude\": 1},",
          "m.json: objects[0].motion.amplitude: expected no amplitude for a linear motion");
  refused("\"motion\": {\"type\": \"periodic\", \"axis\": [0, 0, 0], \"amplitude\": 1, "
          "\"period\": 1},", "m.json: objects[0].motion.axis: expected a non-zero vector");
  refused("\"motion\": {\"type\": \"periodic\", \"axis\": [0, 0, 1], \"period\": 1},",
          "m.json: objects[0].motion.amplitude: expected a number > 0");
  refused("\"motion\": {\"type\": \"periodic\", \"axis\": [0, 0, 1], \"amplitude\": 1, "
          "\"period\": -2},", "m.json: objects[0].motion.period: expected a number > 0");
  refused("\"motion\": {\"type\": \"periodic\", \"axis\": [0, 0, 1], \"amplitude\": 1, "
          "\"period\": 1, \"velocity\": [1, 0, 0]},",
          "m.json: objects[0].motion.velocity: expected no velocity for a periodic motion");
  refused("\"motion\": {\"type\": \"waypoints\", \"waypoints\": []},",
          "m.json: objects[0].motion.waypoints: expected an array of 1 to 16 waypoints");
  refused("\"motion\": {\"type\": \"waypoints\", \"waypoints\": [{\"t\": 1, \"xyz\": [0, 0, 0]},"
          "{\"t\": 1, \"xyz\": [0, 0, 0]}]},",
          "m.json: objects[0].motion.waypoints[1].t: expected a number > 1 (waypoint times "
          "strictly increase)");
  refused("\"motion\": {\"type\": \"waypoints\", \"waypoints\": [{\"t\": 1}]},",
          "m.json: objects[0].motion.waypoints[0].xyz:");
  refused("\"motion\": {\"type\": \"waypoints\", \"waypoints\": [{\"t\": 1, \"xyz\": [0, 0, 0], "
          "\"v\": 1}]},", "m.json: objects[0].motion.waypoints[0].v:");
  refused("\"motion\": {\"type\": \"waypoints\", \"waypoints\": [3]},",
          "m.json: objects[0].motion.waypoints[0]: expected an object (a waypoint)");
  refused("\"appears_at\": -1,", "m.json: objects[0].appears_at: expected a number >= 0");
  refused("\"appears_at\": 2, \"disappears_at\": 2,",
          "m.json: objects[0].disappears_at: expected a number > 2 (after appears_at = 2)");
  refused("\"disappears_at\": \"soon\",", "m.json: objects[0].disappears_at: expected a number");
}
END_TEST

/* A rigid translation keeps f0 and moves the distance field with it; f0
 * of the same spec built elsewhere is the same (pose-invariant). */
START_TEST(test_translate)
{
  const firas_prim_type_t types[] = {FIRAS_PRIM_BOX, FIRAS_PRIM_ELLIPSOID, FIRAS_PRIM_CONE};
  ck_assert_int_eq(parse_with(""), FIRAS_OK);
  for (int s = 0; s < 3; s++) {
    firas_object_spec_t spec = sc.objects[0];
    spec.primitives[0].type = types[s];
    spec.primitives[0].pose.rpy[0] = 0.3;
    spec.primitives[0].pose.rpy[1] = 0.2;
    static firas_object_t a, b, moved;
    ck_assert_int_eq(firas_object_init(&spec, &a), FIRAS_OK);
    const double delta[3] = {0.31, -0.12, 0.05};
    moved = a;
    ck_assert_int_eq(firas_object_translate(&moved, delta), FIRAS_OK);
    firas_object_spec_t spec2 = spec;
    ck_assert_int_eq(firas_object_spec_translate(&spec2, delta), FIRAS_OK);
    ck_assert_int_eq(firas_object_init(&spec2, &b), FIRAS_OK);
    for (int j = 0; j < a.num_primitives; j++) {
      ck_close(moved.f0[j], a.f0[j], 0);   /* kept */
      ck_close(b.f0[j], a.f0[j], 1e-12 * a.f0[j]); /* pose-invariant */
      for (int i = 0; i < 3; i++) ck_close(moved.primitives[j].p[i], b.primitives[j].p[i], 1e-15);
    }
    for (double x = 0.5; x < 1.5; x += 0.23) {
      const double p[3] = {x, 0.1, 0.3}, q[3] = {x + delta[0], 0.1 + delta[1], 0.3 + delta[2]};
      ck_close(firas_object_distance(&moved, q, NULL), firas_object_distance(&a, p, NULL), 1e-12);
      ck_close(firas_primitive_f(&moved.primitives[0], q, NULL),
               firas_primitive_f(&a.primitives[0], p, NULL), 1e-9);
    }
    const double bad[3] = {NAN, 0, 0};
    ck_assert_int_eq(firas_object_translate(&moved, bad), FIRAS_ERR_NONFINITE);
    ck_assert_int_eq(firas_object_translate(NULL, delta), FIRAS_ERR_INVALID_ARG);
  }
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"motion", "motion", 30, NULL, NULL,
     {FIRAS_TEST(test_linear), FIRAS_TEST(test_periodic), FIRAS_TEST(test_waypoints),
      FIRAS_TEST(test_presence), FIRAS_TEST(test_refusals), FIRAS_TEST(test_translate), {NULL}}},
    {NULL}};
