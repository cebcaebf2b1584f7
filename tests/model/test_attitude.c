/* model/: firas_attitude_check (include/firas/model.h), the rank test that
 * decides whether an arm can hold an attitude of its tool frame beyond its
 * tool point: the planar Theta 4 and Rotheta 2 refuse a FRAME and an axis
 * leaving their plane but hold an in-plane axis, RAM (6 joints) holds both
 * kinds except at a singular q, a 12-joint chain both; bad arguments; no
 * allocation.
 * Linked with --wrap=malloc/calloc/realloc to count allocations. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "model_fixtures.h"

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;

static void load(int which, const double *q)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(fixture_scenario(which, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  ck_assert_int_eq(firas_fk(model, data, q ? q : sc.q0), FIRAS_OK);
}

static void unload(void)
{
  firas_data_destroy(data);
  firas_model_destroy(model);
  data = NULL;
  model = NULL;
}

/* The verdict, with its reason printed when refused. */
static firas_attitude_rank_t check(firas_attitude_kind_t kind, const double t[3],
                                   const double d[3], char *why, size_t len)
{
  firas_attitude_rank_t r;
  why[0] = '\0';
  ck_assert_int_eq(firas_attitude_check(model, data, kind, t, d, &r, why, len), FIRAS_OK);
  if (!r.holds)
    printf("%s: %s\n", sc.name, why);
  return r;
}

static const double Z[3] = {0, 0, 1};

START_TEST(theta4_holds_an_axis_in_its_plane_only)
{
  load(0, NULL);
  char why[300];
  /* FRAME: one rotation (about y) beyond the tool point, three needed */
  firas_attitude_rank_t r = check(FIRAS_ATTITUDE_FRAME, NULL, NULL, why, sizeof why);
  ck_assert_int_eq(r.holds, 0);
  ck_assert_int_eq(r.needed, 3);
  ck_assert_int_eq(r.tool_rank, 2); /* planar: x and z */
  ck_assert_int_eq(r.extra, 1);
  ck_assert_str_eq(why, "attitude FRAME needs 3 tool frame rotations beyond the tool "
                        "point, the arm has 1 at this q (rank 3, tool point 2)");
  /* AXIS in the plane, toward directions in the plane: the plain rank says
   * 1 < 2, the cone about y holds them */
  const double in_plane[][3] = {{1, 0, 0}, {0, 0, -1}, {0.6, 0, 0.8}, {-1, 0, 0}};
  for (int i = 0; i < 4; i++) {
    r = check(FIRAS_ATTITUDE_AXIS, Z, in_plane[i], why, sizeof why);
    ck_assert_int_eq(r.extra, 1);
    ck_assert_int_eq(r.needed, 2);
    ck_assert_msg(r.holds && r.on_cone, "direction %d refused: %s", i, why);
  }
  /* directions leaving the plane: refused, with the cone in the reason */
  const double off[][3] = {{0, 1, 0}, {0.6, 0.8, 0}, {0, 1e-3, 1}};
  for (int i = 0; i < 3; i++) {
    r = check(FIRAS_ATTITUDE_AXIS, Z, off[i], why, sizeof why);
    ck_assert_msg(!r.holds && !r.on_cone, "direction %d held", i);
    ck_assert_msg(strstr(why, "off the cone its axis sweeps about [0 1 0]") ||
                      strstr(why, "off the cone its axis sweeps about [0 -1 0]"),
                  "reason: %s", why);
  }
  /* a tool axis out of the plane sweeps a cone about y: a direction on
   * that cone is held, one off it is not */
  const double t[3] = {0, 0.6, 0.8}, on[3] = {0.8, 0.6, 0}, not_on[3] = {0.8, 0, 0.6};
  ck_assert(check(FIRAS_ATTITUDE_AXIS, t, on, why, sizeof why).holds);
  ck_assert(!check(FIRAS_ATTITUDE_AXIS, t, not_on, why, sizeof why).holds);
  /* the same at other configurations */
  const double q[4] = {-1.0, 1.2, -0.7, 2.0};
  firas_fk(model, data, q);
  ck_assert(check(FIRAS_ATTITUDE_AXIS, Z, in_plane[2], why, sizeof why).holds);
  ck_assert(!check(FIRAS_ATTITUDE_AXIS, Z, off[1], why, sizeof why).holds);
  ck_assert(!check(FIRAS_ATTITUDE_FRAME, NULL, NULL, why, sizeof why).holds);
  /* NONE is always held */
  r = check(FIRAS_ATTITUDE_NONE, NULL, NULL, why, sizeof why);
  ck_assert(r.holds && r.needed == 0);
  unload();
}
END_TEST

START_TEST(ram_holds_axis_and_frame)
{
  const double qs[][6] = {{0.2, 0.4, 0.1, 0.9, 0.5, 0.0},
                          {-1.0, -0.6, 1.5, 1.8, -1.2, 2.0},
                          {0.7, 1.1, -2.0, -0.4, 0.9, -1.0}};
  char why[300];
  for (int k = 0; k < 3; k++) {
    load(2, qs[k]);
    const double down[3] = {0, 0, -1}, side[3] = {0, 1, 0};
    firas_attitude_rank_t r = check(FIRAS_ATTITUDE_AXIS, Z, down, why, sizeof why);
    ck_assert_msg(r.holds && r.extra == 2 && r.tool_rank == 3, "q %d: %s", k, why);
    ck_assert(check(FIRAS_ATTITUDE_AXIS, Z, side, why, sizeof why).holds);
    r = check(FIRAS_ATTITUDE_FRAME, NULL, NULL, why, sizeof why);
    ck_assert_msg(r.holds && r.extra == 3 && r.needed == 3, "q %d: %s", k, why);
    unload();
  }
  /* at a singular q (the arm stretched along z: shoulder and wrist yaw
   * axes aligned, the pitch axes parallel) the rank drops: refused */
  const double stretched[6] = {0, 0, 0, 0, 0, 0};
  load(2, stretched);
  firas_attitude_rank_t r = check(FIRAS_ATTITUDE_FRAME, NULL, NULL, why, sizeof why);
  ck_assert_msg(!r.holds && r.extra < 3, "stretched RAM held a FRAME (extra %d)", r.extra);
  unload();
}
END_TEST

START_TEST(other_arms)
{
  load(1, NULL); /* rotheta2: planar (R P R about y), one joint to spare */
  char why[300];
  const double d[3] = {1, 0, 0}, up[3] = {0, 1, 0};
  firas_attitude_rank_t r = check(FIRAS_ATTITUDE_AXIS, Z, d, why, sizeof why);
  ck_assert(r.holds && r.extra == 1 && r.tool_rank == 2 && r.on_cone);
  ck_assert(!check(FIRAS_ATTITUDE_AXIS, Z, up, why, sizeof why).holds);
  ck_assert(!check(FIRAS_ATTITUDE_FRAME, NULL, NULL, why, sizeof why).holds);
  unload();
  load(3, NULL); /* the 12-joint chain: plenty */
  ck_assert(check(FIRAS_ATTITUDE_FRAME, NULL, NULL, why, sizeof why).holds);
  ck_assert(check(FIRAS_ATTITUDE_AXIS, Z, d, why, sizeof why).holds);
  unload();
}
END_TEST

START_TEST(bad_arguments_and_no_allocation)
{
  load(2, NULL);
  firas_attitude_rank_t r;
  const double zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 1};
  ck_assert_int_eq(firas_attitude_check(NULL, data, FIRAS_ATTITUDE_AXIS, Z, Z, &r, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_attitude_check(model, NULL, FIRAS_ATTITUDE_AXIS, Z, Z, &r, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_attitude_check(model, data, FIRAS_ATTITUDE_AXIS, Z, Z, NULL, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_attitude_check(model, data, (firas_attitude_kind_t)3, Z, Z, &r,
                                        NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_attitude_check(model, data, FIRAS_ATTITUDE_AXIS, NULL, Z, &r, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_attitude_check(model, data, FIRAS_ATTITUDE_AXIS, Z, zero, &r, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_attitude_check(model, data, FIRAS_ATTITUDE_AXIS, nan3, Z, &r, NULL, 0),
                   FIRAS_ERR_NONFINITE);
  const double down[3] = {0, 0, -1};
  const long a0 = alloc_counter;
  for (int k = 0; k < 20; k++) {
    firas_attitude_check(model, data, FIRAS_ATTITUDE_AXIS, Z, down, &r, NULL, 0);
    firas_attitude_check(model, data, FIRAS_ATTITUDE_FRAME, NULL, NULL, &r, NULL, 0);
  }
  ck_assert_int_eq(alloc_counter - a0, 0);
  unload();
  load(0, NULL); /* the planar case's SVDs too */
  const long a1 = alloc_counter;
  firas_attitude_check(model, data, FIRAS_ATTITUDE_AXIS, Z, down, &r, NULL, 0);
  ck_assert_int_eq(alloc_counter - a1, 0);
  ck_assert(r.holds && r.on_cone);
  unload();
}
END_TEST

/* A planar arm's tool moves in its plane (normal y); RAM's in space. */
START_TEST(tool_plane)
{
  int planar = -1;
  double nrm[3];
  load(0, NULL);
  ck_assert_int_eq(firas_tool_plane(model, data, &planar, nrm), FIRAS_OK);
  ck_assert_int_eq(planar, 1);
  ck_assert_double_eq_tol(nrm[1], 1, 1e-12);
  unload();
  load(2, NULL);
  ck_assert_int_eq(firas_tool_plane(model, data, &planar, nrm), FIRAS_OK);
  ck_assert_int_eq(planar, 0);
  ck_assert_int_eq(firas_tool_plane(model, data, NULL, nrm), FIRAS_ERR_INVALID_ARG);
  unload();
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"attitude", "rank", 0, NULL, NULL,
     {FIRAS_TEST(theta4_holds_an_axis_in_its_plane_only), FIRAS_TEST(ram_holds_axis_and_frame),
      FIRAS_TEST(other_arms), FIRAS_TEST(bad_arguments_and_no_allocation),
      FIRAS_TEST(tool_plane)}},
    {NULL}};
