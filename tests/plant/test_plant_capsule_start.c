/*
 * A link capsule that does not start at the link origin (shape.start):
 * arm A writes its link as the capsule [s, t] from a joint at the base,
 * arm B writes the same geometry with its joint moved up its own axis to s
 * and the capsule [0, t - s]. Both must be one arm to every consumer: the
 * PSPs (world positions at several q), the start-pose check at load and
 * the plant's ODE capsule and ground truth, the planner's clearance and
 * strategic's link capsules, against a sphere placed on
 * the capsule's axis just beyond s (clear by 5 mm, or 5 mm into it).
 * A consumer that took the capsule from the link origin would see A's
 * link reach down to the base, and the sphere 16 mm clear.
 *
 * usage: test_plant_capsule_start   (no argument)
 */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firas/model.h"
#include "firas/planner.h"
#include "firas/scenario.h"
#include "firas/world.h"
#include "geometry.h" /* strategic's */
#include "plant.h"

#define ck_assert_close(a, b, tol)                                             \
  ck_assert_msg(fabs((a) - (b)) <= (tol), "%s = %.12g, expected %.12g (+-%g)", \
                #a, (double)(a), (double)(b), (double)(tol))

static const double LINK_R = 0.03, BALL_R = 0.02, S_Z = 0.1;

/* The ball's centre: on the capsule's axis, below its start s = (0, 0,
 * S_Z), gap m clear of the capsule (negative: into it). */
static void ball_centre(double gap, double c[3])
{
  double u = sqrt(0.5), k = LINK_R + BALL_R + gap; /* axis (1, 0, 1)/sqrt 2 */
  c[0] = -u * k;
  c[1] = 0;
  c[2] = S_Z - u * k;
}

/* which 'A' or 'B' (see the file comment), the ball gap m clear; 'a' is
 * A with one PSP only, at its tip (the link capsule alone near the ball). */
static firas_status_t load(char which, double gap, firas_scenario_t *sc, char *err)
{
  const char *psps = which == 'a' ? " \"psps\": [{\"link\": 0, \"point\": [0.2, 0, 0.3], "
                                    "\"radius\": 0.03}],\n"
                                  : "";
  which = which == 'a' ? 'A' : which;
  double c[3];
  ball_centre(gap, c);
  const char *origin = which == 'A' ? "[0, 0, 0]" : "[0, 0, 0.1]";
  const char *shape = which == 'A' ? "\"start\": [0, 0, 0.1], \"tip\": [0.2, 0, 0.3]"
                                   : "\"tip\": [0.2, 0, 0.2]";
  const char *com = which == 'A' ? "[0.05, 0, 0.2]" : "[0.05, 0, 0.1]";
  const char *tool = which == 'A' ? "[0.2, 0, 0.3]" : "[0.2, 0, 0.2]";
  char json[2048];
  snprintf(json, sizeof json,
           "{\"name\": \"start_%c\", \"gravity\": [0, 0, -9.81],\n"
           " \"arm\": {\"base\": {\"xyz\": [0, 0, 0], \"rpy\": [0, 0, 0]},\n"
           "  \"joints\": [{\"name\": \"j1\", \"type\": \"revolute\",\n"
           "    \"origin\": {\"xyz\": %s, \"rpy\": [0, 0, 0]}, \"axis\": [0, 0, 1],\n"
           "    \"limits\": {\"lower\": -2, \"upper\": 2, \"effort\": 50, \"velocity\": 4},\n"
           "    \"link\": {\"mass\": 1.0, \"com\": %s,\n"
           "             \"shape\": {%s, \"radius\": %g}}}],\n"
           "  \"tool\": %s},\n"
           " \"initial\": {\"q\": [0]},\n"
           " \"control\": {\"kp\": [60, 60, 60], \"xi1\": 2, \"xi2\": 30, \"eta\": 1.5,\n"
           "  \"influence\": 0.1},\n%s"
           " \"objects\": [{\"name\": \"ball\", \"primitives\": [{\"type\": \"sphere\",\n"
           "    \"xyz\": [%.17g, %.17g, %.17g], \"size\": [%g]}]}],\n"
           " \"plan\": [{\"op\": \"move\", \"goal\": [0.1, 0.1, 0.2], \"tolerance\": 0.005, "
           "\"timeout\": 8}],\n"
           " \"sim\": {\"dt\": 0.001}}\n",
           which, origin, com, shape, LINK_R, tool, psps, c[0], c[1], c[2], BALL_R);
  return firas_scenario_parse(json, which == 'A' ? "a.json" : "b.json", sc, err, FIRAS_ERR_LEN);
}

static firas_scenario_t a, b;

START_TEST(test_psps_same)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(load('A', 0.005, &a, err) == FIRAS_OK, "%s", err);
  ck_assert_msg(load('B', 0.005, &b, err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(a.num_psps, b.num_psps);
  firas_model_t *ma, *mb;
  firas_data_t *da, *db;
  ck_assert_int_eq(firas_model_create(&a, &ma), FIRAS_OK);
  ck_assert_int_eq(firas_model_create(&b, &mb), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(ma, &da), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(mb, &db), FIRAS_OK);
  for (double q = -1.5; q <= 1.5; q += 0.5) {
    ck_assert_int_eq(firas_fk(ma, da, &q), FIRAS_OK);
    ck_assert_int_eq(firas_fk(mb, db, &q), FIRAS_OK);
    for (int k = 0; k < a.num_psps; k++) {
      double pa[3], pb[3];
      firas_point_position(ma, da, a.psps[k].link, a.psps[k].point, pa);
      firas_point_position(mb, db, b.psps[k].link, b.psps[k].point, pb);
      for (int i = 0; i < 3; i++) ck_assert_close(pa[i], pb[i], 1e-12);
      ck_assert_close(a.psps[k].radius, b.psps[k].radius, 1e-12);
    }
  }
  /* the first PSP is at s, the link's start */
  ck_assert_close(a.psps[0].point[2], S_Z, 1e-15);
  /* and the default inertia is the same solid capsule */
  for (int i = 0; i < 6; i++) ck_assert_close(a.joints[0].inertia[i], b.joints[0].inertia[i], 1e-15);
  firas_data_destroy(da);
  firas_data_destroy(db);
  firas_model_destroy(ma);
  firas_model_destroy(mb);
}
END_TEST

/* The start-pose check sees the capsule's start: 5 mm clear loads, 5 mm
 * into it is refused, for A as for B. */
START_TEST(test_load_check_same)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(load('A', 0.005, &a, err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(load('A', -0.005, &a, err), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "a.json: initial.q: expected a start configuration clear") == err &&
                    strstr(err, "object \"ball\"") != NULL,
                "%s", err);
  ck_assert_int_eq(load('B', -0.005, &b, err), FIRAS_ERR_SCENARIO);
  /* the link capsule's own check, without PSPs near the ball */
  ck_assert_msg(load('a', 0.005, &a, err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(load('a', -0.005, &a, err), FIRAS_ERR_SCENARIO);
  ck_assert_msg(strstr(err, "got link 0 (joint \"j1\")") != NULL, "%s", err);
}
END_TEST

/* The plant's capsule (ODE geom) and its ground truth: the same contacts
 * and distances for A and B, the ball placed after loading (the loader
 * refuses a start in contact). */
START_TEST(test_plant_same)
{
  char err[FIRAS_ERR_LEN];
  for (int into = 0; into < 2; into++) {
    double gap = into ? -0.005 : 0.005;
    firas_plant_truth_t t[2];
    for (int w = 0; w < 2; w++) {
      firas_scenario_t *sc = w ? &b : &a;
      ck_assert_msg(load(w ? 'B' : 'A', 0.005, sc, err) == FIRAS_OK, "%s", err);
      ball_centre(gap, sc->objects[0].primitives[0].pose.xyz);
      firas_plant_t *p = NULL;
      ck_assert_msg(firas_plant_create(sc, &p, err, sizeof err) == FIRAS_OK, "%s", err);
      firas_plant_ground_truth(p, &t[w]);
      firas_plant_destroy(p);
    }
    ck_assert_int_eq(t[0].num_contacts, t[1].num_contacts);
    ck_assert_close(t[0].max_penetration, t[1].max_penetration, 1e-9);
    ck_assert_close(t[0].min_distance, t[1].min_distance, 1e-9);
    if (into) {
      ck_assert_int_gt(t[0].num_contacts, 0);
      ck_assert_close(t[0].max_penetration, 0.005, 1e-6);
    } else {
      ck_assert_int_eq(t[0].num_contacts, 0);
      ck_assert_close(t[0].min_distance, 0.005, FIRAS_PLANT_DISTANCE_SPACING / 2);
    }
  }
}
END_TEST

/* The planner's state clearance and strategic's link capsules, at several q. */
START_TEST(test_planner_strategic_same)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(load('A', 0.005, &a, err) == FIRAS_OK, "%s", err);
  ck_assert_msg(load('B', 0.005, &b, err) == FIRAS_OK, "%s", err);
  firas_planner_t *pa, *pb;
  ck_assert_int_eq(firas_planner_create(&a, &pa), FIRAS_OK);
  ck_assert_int_eq(firas_planner_create(&b, &pb), FIRAS_OK);
  firas_model_t *ma, *mb;
  firas_data_t *da, *db;
  ck_assert_int_eq(firas_model_create(&a, &ma), FIRAS_OK);
  ck_assert_int_eq(firas_model_create(&b, &mb), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(ma, &da), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(mb, &db), FIRAS_OK);
  for (double q = -1.5; q <= 1.5; q += 0.5) {
    int va, vb;
    double ca, cb;
    ck_assert_int_eq(firas_planner_state_valid(pa, &q, NULL, &va, &ca), FIRAS_OK);
    ck_assert_int_eq(firas_planner_state_valid(pb, &q, NULL, &vb, &cb), FIRAS_OK);
    ck_assert_int_eq(va, vb);
    ck_assert_close(ca, cb, 1e-9);
    if (q == 0) ck_assert_close(ca, 0.005, FIRAS_PLANT_DISTANCE_SPACING);
    firas_capsule_t capa[FIRAS_MAX_JOINTS], capb[FIRAS_MAX_JOINTS];
    firas_fk(ma, da, &q);
    firas_fk(mb, db, &q);
    strat_arm_capsules(ma, da, &a, capa);
    strat_arm_capsules(mb, db, &b, capb);
    for (int i = 0; i < 3; i++) {
      ck_assert_close(capa[0].a[i], capb[0].a[i], 1e-12);
      ck_assert_close(capa[0].b[i], capb[0].b[i], 1e-12);
    }
  }
  firas_data_destroy(da);
  firas_data_destroy(db);
  firas_model_destroy(ma);
  firas_model_destroy(mb);
  firas_planner_destroy(pa);
  firas_planner_destroy(pb);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"capsule_start", "same_arm", 30, NULL, NULL,
     {FIRAS_TEST(test_psps_same), FIRAS_TEST(test_load_check_same), FIRAS_TEST(test_plant_same),
      FIRAS_TEST(test_planner_strategic_same)}},
    {NULL}};
