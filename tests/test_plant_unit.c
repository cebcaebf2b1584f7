/* Plant core (plant/plant.c) against the model, no bus: frames, signs,
 * dynamics, end stops, brake, instability detection. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "firas/scenario.h"
#include "plant.h"

#define THETA4 FIRAS_SCENARIO_DIR "/theta4.json"

static firas_scenario_t load(const char *path)
{
  firas_scenario_t sc;
  char err[FIRAS_ERR_LEN] = "";
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  ck_assert_msg(st == FIRAS_OK, "load %s: %s", path, err);
  return sc;
}

/* theta4 turned into a spatial arm: varied axes, tilted joint frames, a
 * prismatic joint and off-axis centres of mass, so every frame mapping and
 * sign is exercised. */
static firas_scenario_t spatial_arm(void)
{
  firas_scenario_t sc = load(THETA4);
  sc.joints[0].axis[0] = 0, sc.joints[0].axis[1] = 0, sc.joints[0].axis[2] = 1;
  sc.joints[1].origin.rpy[0] = 0.3, sc.joints[1].origin.rpy[2] = 0.2;
  sc.joints[2].type = FIRAS_JOINT_PRISMATIC;
  sc.joints[2].axis[0] = 0, sc.joints[2].axis[1] = 0, sc.joints[2].axis[2] = 1;
  sc.joints[2].lower = -0.1, sc.joints[2].upper = 0.2;
  sc.joints[2].effort = 100, sc.joints[2].velocity = 1;
  sc.joints[3].axis[0] = 1, sc.joints[3].axis[1] = 0, sc.joints[3].axis[2] = 0;
  sc.joints[3].origin.rpy[1] = 0.4;
  sc.joints[3].com[0] = 0.02, sc.joints[3].com[1] = 0.01;
  sc.joints[1].com[0] = -0.015;
  double q0[4] = {0.3, 0.5, 0.1, 0.2};
  memcpy(sc.q0, q0, sizeof q0);
  return sc;
}

typedef struct {
  firas_model_t *m;
  firas_data_t *d;
  firas_plant_t *p;
  int n;
} rig_t;

static rig_t rig(const firas_scenario_t *sc)
{
  rig_t r;
  char err[FIRAS_ERR_LEN] = "";
  ck_assert_int_eq(firas_model_create(sc, &r.m), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(r.m, &r.d), FIRAS_OK);
  firas_status_t st = firas_plant_create(sc, &r.p, err, sizeof err);
  ck_assert_msg(st == FIRAS_OK, "plant_create: %s", err);
  r.n = sc->num_joints;
  return r;
}
static void unrig(rig_t *r)
{
  firas_plant_destroy(r->p);
  firas_data_destroy(r->d);
  firas_model_destroy(r->m);
}

/* Max deviation between ODE body poses and the model's FK at ODE's q. */
static void pose_error(rig_t *r, const firas_scenario_t *sc, double *dp,
                       double *dR)
{
  double q[FIRAS_MAX_JOINTS];
  firas_plant_state(r->p, q, NULL, NULL);
  ck_assert_int_eq(firas_fk(r->m, r->d, q), FIRAS_OK);
  *dp = *dR = 0;
  for (int i = 0; i < r->n; i++) {
    double Rm[9], o[3], Rb[9], pb[3], c[3];
    firas_link_pose(r->m, r->d, i, Rm, o);
    firas_point_position(r->m, r->d, i, sc->joints[i].com, c);
    firas_plant_body_pose(r->p, i, Rb, pb);
    for (int k = 0; k < 3; k++)
      *dp = fmax(*dp, fabs(c[k] - pb[k]));
    for (int k = 0; k < 9; k++)
      *dR = fmax(*dR, fabs(Rm[k] - Rb[k]));
  }
}

/* Solves M x = b (n x n, row-major, SPD) by Gaussian elimination. */
static void solve(int n, const double *M_in, const double *b, double *x)
{
  double M[FIRAS_MAX_JOINTS * FIRAS_MAX_JOINTS], y[FIRAS_MAX_JOINTS];
  memcpy(M, M_in, sizeof(double) * (size_t)(n * n));
  memcpy(y, b, sizeof(double) * (size_t)n);
  for (int c = 0; c < n; c++)
    for (int r = c + 1; r < n; r++) {
      double f = M[r * n + c] / M[c * n + c];
      for (int k = c; k < n; k++)
        M[r * n + k] -= f * M[c * n + k];
      y[r] -= f * y[c];
    }
  for (int r = n - 1; r >= 0; r--) {
    double s = y[r];
    for (int k = r + 1; k < n; k++)
      s -= M[r * n + k] * x[k];
    x[r] = s / M[r * n + r];
  }
}

START_TEST(initial_pose_matches_model)
{
  firas_scenario_t scs[2] = {load(THETA4), spatial_arm()};
  for (int s = 0; s < 2; s++) {
    rig_t r = rig(&scs[s]);
    double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], dp, dR;
    firas_plant_state(r.p, q, qd, NULL);
    for (int i = 0; i < r.n; i++) {
      ck_assert_msg(fabs(q[i] - scs[s].q0[i]) < 1e-12,
                    "arm %d joint %d: ODE q %.15g, q0 %.15g", s, i, q[i],
                    scs[s].q0[i]);
      ck_assert(fabs(qd[i]) < 1e-12);
    }
    pose_error(&r, &scs[s], &dp, &dR);
    ck_assert_msg(dp < 1e-12 && dR < 1e-12, "dp %g dR %g", dp, dR);
    ck_assert_int_eq(firas_plant_check(r.p, NULL, 0), FIRAS_OK);
    unrig(&r);
  }
}
END_TEST

/*
 * The sign test: from rest, one step of ODE must give
 * qd = dt M(q)^-1 (tau - F_g(q)) from the model. A flipped hinge angle,
 * torque, slider direction, com or inertia mapping, or gravity sign shows
 * up here at once.
 */
START_TEST(one_step_matches_model_dynamics)
{
  firas_scenario_t scs[2] = {load(THETA4), spatial_arm()};
  for (int s = 0; s < 2; s++) {
    rig_t r = rig(&scs[s]);
    int n = r.n;
    double tau[4] = {2.0, -1.5, 5.0, 0.3}, g[FIRAS_MAX_JOINTS],
           M[FIRAS_MAX_JOINTS * FIRAS_MAX_JOINTS], b[FIRAS_MAX_JOINTS],
           want[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS];
    ck_assert_int_eq(firas_fk(r.m, r.d, scs[s].q0), FIRAS_OK);
    firas_gravity_torque(r.m, r.d, g);
    firas_mass_matrix(r.m, r.d, M);
    for (int i = 0; i < n; i++)
      b[i] = tau[i] - g[i];
    solve(n, M, b, want);
    ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_OK);
    firas_plant_state(r.p, NULL, qd, NULL);
    double dt = scs[s].sim.dt_s, scale = 0, errmax = 0;
    for (int i = 0; i < n; i++) {
      want[i] *= dt;
      scale = fmax(scale, fabs(want[i]));
      errmax = fmax(errmax, fabs(qd[i] - want[i]));
    }
    for (int i = 0; i < n; i++)
      printf("arm %d joint %d: ODE qd %+.9e  model dt*M^-1(tau-Fg) %+.9e\n", s,
             i, qd[i], want[i]);
    ck_assert_msg(errmax < 1e-5 * scale, "arm %d: qd error %g (scale %g)", s,
                  errmax, scale);
    unrig(&r);
  }
}
END_TEST

/* After a motion, ODE's bodies sit where the model's FK of ODE's q puts
 * them: the hinge angle / slider position has the model's zero and sign. */
START_TEST(angle_readback_matches_fk_after_motion)
{
  firas_scenario_t sc = spatial_arm();
  rig_t r = rig(&sc);
  double q0[FIRAS_MAX_JOINTS], q[FIRAS_MAX_JOINTS], g[FIRAS_MAX_JOINTS],
      tau[FIRAS_MAX_JOINTS];
  firas_plant_state(r.p, q0, NULL, NULL);
  for (int k = 0; k < 300; k++) {
    firas_plant_state(r.p, q, NULL, NULL);
    firas_fk(r.m, r.d, q);
    firas_gravity_torque(r.m, r.d, g);
    double push[4] = {1.0, -2.0, 3.0, 0.2};
    for (int i = 0; i < r.n; i++)
      tau[i] = g[i] + push[i];
    ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_OK);
  }
  firas_plant_state(r.p, q, NULL, NULL);
  double moved = 0, dp, dR;
  for (int i = 0; i < r.n; i++)
    moved = fmax(moved, fabs(q[i] - q0[i]));
  pose_error(&r, &sc, &dp, &dR);
  printf("after 0.3 s: max |q - q0| %.3f, body-vs-FK error %.2e m, %.2e\n",
         moved, dp, dR);
  ck_assert_msg(moved > 0.05, "arm did not move (%g)", moved);
  ck_assert_msg(dp < 1e-4 && dR < 1e-4, "dp %g dR %g", dp, dR);
  unrig(&r);
}
END_TEST

START_TEST(end_stops_hold_the_limits)
{
  firas_scenario_t sc = spatial_arm();
  sc.gravity[0] = sc.gravity[1] = sc.gravity[2] = 0;
  rig_t r = rig(&sc);
  double tau[FIRAS_MAX_JOINTS], q[FIRAS_MAX_JOINTS], qmax[FIRAS_MAX_JOINTS];
  double vpeak = 0;
  for (int sign = 1; sign >= -1; sign -= 2) {
    for (int i = 0; i < r.n; i++) {
      tau[i] = 0.3 * sign * sc.joints[i].effort;
      qmax[i] = sign > 0 ? -INFINITY : INFINITY;
    }
    for (int k = 0; k < 2000; k++) {
      char err[FIRAS_ERR_LEN] = "";
      firas_status_t st = firas_plant_step(r.p, tau, 0, err, sizeof err);
      ck_assert_msg(st == FIRAS_OK, "%s (peak |qd| so far %g)", err, vpeak);
      double qd[FIRAS_MAX_JOINTS];
      firas_plant_state(r.p, q, qd, NULL);
      for (int i = 0; i < r.n; i++)
        vpeak = fmax(vpeak, fabs(qd[i]));
      for (int i = 0; i < r.n; i++)
        qmax[i] = sign > 0 ? fmax(qmax[i], q[i]) : fmin(qmax[i], q[i]);
    }
    for (int i = 0; i < r.n; i++) {
      double lim = sign > 0 ? sc.joints[i].upper : sc.joints[i].lower;
      printf("joint %d pushed %s: extreme q %.5f, at rest %.6f, limit %.5f\n",
             i, sign > 0 ? "up" : "down", qmax[i], q[i], lim);
      /* A velocity-level stop engages once past the limit: the impact
       * overshoots by about one step of motion, then the stop pushes back
       * and holds. */
      ck_assert_msg(fabs(qmax[i] - lim) < 0.05, "joint %d: extreme %g limit %g",
                    i, qmax[i], lim);
      ck_assert_msg(fabs(q[i] - lim) < 1e-3, "joint %d: resting at %g, limit %g",
                    i, q[i], lim);
    }
  }
  unrig(&r);
}
END_TEST

START_TEST(brake_holds_a_moving_arm)
{
  firas_scenario_t sc = load(THETA4);
  rig_t r = rig(&sc);
  double tau[FIRAS_MAX_JOINTS] = {0}, q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS],
      x0[3], x1[3], x2[3];
  for (int k = 0; k < 100; k++) /* let it fall for 0.1 s */
    ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_OK);
  firas_plant_state(r.p, q, qd, NULL);
  double vmax = 0;
  for (int i = 0; i < r.n; i++)
    vmax = fmax(vmax, fabs(qd[i]));
  ck_assert_msg(vmax > 0.1, "did not fall (%g)", vmax);
  firas_fk(r.m, r.d, q);
  firas_tool(r.m, r.d, x0, NULL);
  for (int k = 0; k < 1000; k++) {
    ck_assert_int_eq(firas_plant_step(r.p, NULL, 1, NULL, 0), FIRAS_OK);
    if (k == 99) {
      firas_plant_state(r.p, q, qd, NULL);
      firas_fk(r.m, r.d, q);
      firas_tool(r.m, r.d, x1, NULL);
    }
  }
  firas_plant_state(r.p, q, qd, tau);
  firas_fk(r.m, r.d, q);
  firas_tool(r.m, r.d, x2, NULL);
  double stop = 0, drift = 0, vend = 0, gerr = 0, g[FIRAS_MAX_JOINTS];
  firas_gravity_torque(r.m, r.d, g);
  for (int k = 0; k < 3; k++) {
    stop = fmax(stop, fabs(x1[k] - x0[k]));
    drift = fmax(drift, fabs(x2[k] - x1[k]));
  }
  for (int i = 0; i < r.n; i++) {
    vend = fmax(vend, fabs(qd[i]));
    gerr = fmax(gerr, fabs(tau[i] - g[i]));
  }
  printf("brake from %.3f rad/s: stopped within %.3f mm, then drift %.2e mm "
         "over 0.9 s, final |qd| %.1e\n",
         vmax, stop * 1e3, drift * 1e3, vend);
  ck_assert_msg(drift < 1e-4, "drift while braked %g m", drift);
  ck_assert_msg(vend < 1e-6, "still moving %g", vend);
  ck_assert_msg(gerr < 1e-9, "braked tau is not the gravity support (%g)", gerr);
  /* Brake off again: gravity takes over (the motors really are released). */
  for (int i = 0; i < r.n; i++)
    tau[i] = 0;
  for (int k = 0; k < 50; k++)
    ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_OK);
  firas_plant_state(r.p, NULL, qd, NULL);
  vend = 0;
  for (int i = 0; i < r.n; i++)
    vend = fmax(vend, fabs(qd[i]));
  ck_assert_msg(vend > 0.05, "brake still on after release (%g)", vend);
  unrig(&r);
}
END_TEST

START_TEST(nonfinite_command_refused)
{
  firas_scenario_t sc = load(THETA4);
  rig_t r = rig(&sc);
  double tau[4] = {0, NAN, 0, 0}, q[4];
  ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_ERR_NONFINITE);
  tau[1] = INFINITY;
  ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_ERR_NONFINITE);
  ck_assert_int_eq(firas_plant_tick(r.p), 0);
  firas_plant_state(r.p, q, NULL, NULL);
  ck_assert(fabs(q[1] - sc.q0[1]) < 1e-12);
  unrig(&r);
}
END_TEST

START_TEST(clamps_to_effort)
{
  firas_scenario_t sc = load(THETA4);
  rig_t r = rig(&sc);
  double tau[4] = {1e9, -1e9, 3.0, -1e300}, applied[4];
  ck_assert_int_eq(firas_plant_step(r.p, tau, 0, NULL, 0), FIRAS_OK);
  firas_plant_state(r.p, NULL, NULL, applied);
  ck_assert(applied[0] == sc.joints[0].effort);
  ck_assert(applied[1] == -sc.joints[1].effort);
  ck_assert(applied[2] == 3.0);
  ck_assert(applied[3] == -sc.joints[3].effort);
  unrig(&r);
}
END_TEST

/* An absurd effort on a light link: the velocity check must fire, naming
 * the joint and the tick, before anything non-finite exists. */
START_TEST(explosion_detected)
{
  firas_scenario_t sc = load(THETA4);
  sc.gravity[2] = 0;
  sc.joints[3].effort = 1e12;
  rig_t r = rig(&sc);
  double tau[4] = {0, 0, 0, 1e12};
  char err[FIRAS_ERR_LEN] = "";
  firas_status_t st = FIRAS_OK;
  int k;
  for (k = 0; k < 100 && st == FIRAS_OK; k++)
    st = firas_plant_step(r.p, tau, 0, err, sizeof err);
  printf("explosion: status %d after %d steps: %s\n", st, k, err);
  ck_assert_int_eq(st, FIRAS_ERR_UNSTABLE);
  ck_assert_msg(strstr(err, "joint ") && strstr(err, "tick 1:") &&
                    strstr(err, "velocity"), "%s", err);
  unrig(&r);
}
END_TEST

/* A broken joint constraint (bodies moved apart by hand) is caught. */
START_TEST(broken_constraint_detected)
{
  firas_scenario_t sc = load(THETA4);
  rig_t r = rig(&sc);
  char err[FIRAS_ERR_LEN] = "";
  ck_assert_int_eq(firas_plant_check(r.p, err, sizeof err), FIRAS_OK);
  /* Push link 2's body 2 cm sideways through the back door of ODE. */
  double R[9], p[3];
  firas_plant_body_pose(r.p, 2, R, p);
  ck_assert_int_eq(firas_plant_debug_displace(r.p, 2, 0.0, 0.02, 0.0), FIRAS_OK);
  ck_assert_int_eq(firas_plant_check(r.p, err, sizeof err), FIRAS_ERR_UNSTABLE);
  printf("constraint: %s\n", err);
  ck_assert_msg(strstr(err, "joint 2 (j3)") && strstr(err, "anchors"), "%s",
                err);
  unrig(&r);
}
END_TEST

int main(int argc, char **argv)
{
  Suite *s = suite_create("plant_unit");
  TCase *tc = tcase_create("unit");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, initial_pose_matches_model);
  tcase_add_test(tc, one_step_matches_model_dynamics);
  tcase_add_test(tc, angle_readback_matches_fk_after_motion);
  tcase_add_test(tc, end_stops_hold_the_limits);
  tcase_add_test(tc, brake_holds_a_moving_arm);
  tcase_add_test(tc, nonfinite_command_refused);
  tcase_add_test(tc, clamps_to_effort);
  tcase_add_test(tc, explosion_detected);
  tcase_add_test(tc, broken_constraint_detected);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run(sr, NULL, argc > 1 ? argv[1] : NULL, CK_VERBOSE);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? 1 : 0;
}
