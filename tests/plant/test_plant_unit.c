/* Plant core (plant/plant.c) against the model, no bus: frames, signs,
 * dynamics, end stops, brake, instability detection; collision geometry,
 * contacts and min_distance against analytic values; no allocation in a
 * step. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/motion.h"
#include "plant.h"

#define THETA4 FIRAS_SCENARIO_DIR "/theta4.json"
#define PLANT_DATA FIRAS_TEST_DATA_DIR "/plant"

extern long plant_alloc_count; /* tests/plant/test_plant_alloc.c */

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
    /* No objects: nothing to touch, no distance. */
    firas_plant_truth_t t;
    firas_plant_ground_truth(r.p, &t);
    ck_assert_int_eq(t.num_contacts, 0);
    ck_assert(t.max_penetration == 0);
    ck_assert(t.min_distance == FIRAS_PLANT_NO_DISTANCE);
    ck_assert_int_eq(t.closest_link, -1);
    ck_assert_int_eq(t.closest_object, -1);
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


/* ---- collision geometry and ground truth ---------------------------------- */

static double norm3(const double v[3])
{
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Distance from x to segment [a, b]. */
static double seg_dist(const double a[3], const double b[3], const double x[3])
{
  double ab[3], ax[3], L2 = 0, t = 0;
  for (int k = 0; k < 3; k++) {
    ab[k] = b[k] - a[k], ax[k] = x[k] - a[k];
    L2 += ab[k] * ab[k], t += ab[k] * ax[k];
  }
  t = L2 > 0 ? fmax(0.0, fmin(1.0, t / L2)) : 0.0;
  double d[3];
  for (int k = 0; k < 3; k++)
    d[k] = a[k] + t * ab[k] - x[k];
  return norm3(d);
}

static void set_sphere(firas_scenario_t *sc, int j, const double c[3],
                       double R, firas_contact_mode_t mode)
{
  firas_object_spec_t *o = &sc->objects[j];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "ball%d", j);
  o->num_primitives = 1;
  o->primitives[0].type = FIRAS_PRIM_SPHERE;
  memcpy(o->primitives[0].pose.xyz, c, sizeof(double) * 3);
  o->primitives[0].size[0] = o->primitives[0].size[1] =
      o->primitives[0].size[2] = R;
  o->eta = 0.01;
  o->influence = 0.1;
  o->contact = mode;
  if (sc->num_objects < j + 1)
    sc->num_objects = j + 1;
}

/* World segment of link i from the model at q0. */
static void model_segment(rig_t *r, const firas_scenario_t *sc, int i,
                          double a[3], double b[3])
{
  double zero[3] = {0, 0, 0};
  firas_fk(r->m, r->d, sc->q0);
  firas_point_position(r->m, r->d, i, zero, a);
  firas_point_position(r->m, r->d, i, sc->joints[i].tip, b);
}

/*
 * The capsules sit where the model puts the links: for every link of the
 * spatial arm (tilted joint frames, off-axis centres of mass, a prismatic
 * joint; link 3 shortened to a sphere), a ball placed 2 mm into the
 * capsule beside its midpoint must give ODE contacts 2 mm deep, and 2 mm
 * clear none; min_distance must be the analytic -2 / +2 mm on that link.
 */
START_TEST(capsules_match_the_model)
{
  for (int zero_len = 0; zero_len < 2; zero_len++) {
    firas_scenario_t base = spatial_arm();
    if (zero_len) { /* a sphere, larger than link 2's end it sits on */
      memset(base.joints[3].tip, 0, sizeof base.joints[3].tip);
      base.joints[3].radius = 0.06;
    }
    rig_t r0 = rig(&base);
    for (int i = 0; i < base.num_joints; i++) {
      double a[3], b[3];
      model_segment(&r0, &base, i, a, b);
      /* A point along the axis and a direction normal to it whose ball
       * stays clear of the other links (by > 4 mm). */
      const double R = 0.03, ts[] = {0.5, 0.3, 0.7, 0.15, 0.85};
      double ax[3], m[3] = {0}, best_m[3] = {0}, best_c[3] = {0}, best_other = -1;
      for (int k = 0; k < 3; k++)
        ax[k] = b[k] - a[k];
      for (size_t ti = 0; ti < sizeof ts / sizeof ts[0]; ti++) {
        for (int k = 0; k < 3; k++)
          m[k] = a[k] + ts[ti] * ax[k];
        for (int c = 0; c < 48; c++) {
          double th = 2 * M_PI * (c % 24) / 24,
                 e[3] = {cos(th), sin(th), (c < 24 ? 0.3 : -0.8) * cos(3 * th)};
          if (c >= 24)
            e[2] += 1.0;
          double L2 = ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2];
          double dot = e[0] * ax[0] + e[1] * ax[1] + e[2] * ax[2];
          for (int k = 0; k < 3 && L2 > 0; k++)
            e[k] -= dot / L2 * ax[k];
          double ne = norm3(e);
          if (ne < 1e-6)
            continue;
          double cc[3];
          for (int k = 0; k < 3; k++)
            cc[k] = m[k] + e[k] / ne * (base.joints[i].radius + R);
          double other = INFINITY;
          for (int l = 0; l < base.num_joints; l++) {
            if (l == i)
              continue;
            double la[3], lb[3];
            model_segment(&r0, &base, l, la, lb);
            other = fmin(other, seg_dist(la, lb, cc) - R - base.joints[l].radius);
          }
          if (other > best_other) {
            best_other = other;
            memcpy(best_c, cc, sizeof cc);
            memcpy(best_m, m, sizeof m);
          }
        }
      }
      memcpy(m, best_m, sizeof m);
      ck_assert_msg(best_other > 0.004, "link %d: no clear side (%g)", i,
                    best_other);
      double dir[3];
      for (int k = 0; k < 3; k++)
        dir[k] = best_c[k] - m[k];
      double nd = norm3(dir);
      for (int g = 0; g < 2; g++) {
        double gap = g ? 0.002 : -0.002, c[3];
        for (int k = 0; k < 3; k++)
          c[k] = m[k] + dir[k] / nd * (base.joints[i].radius + R + gap);
        firas_scenario_t sc = base;
        set_sphere(&sc, 0, c, R, FIRAS_CONTACT_PHYSICAL);
        rig_t r = rig(&sc);
        firas_plant_truth_t t;
        firas_plant_ground_truth(r.p, &t);
        printf("link %d%s, gap %+.1f mm: %d contacts, depth %.4f mm, "
               "min_distance %+.6f mm (link %d)\n", i,
               zero_len && i == 3 ? " (sphere)" : "", gap * 1e3,
               t.num_contacts, t.max_penetration * 1e3, t.min_distance * 1e3,
               t.closest_link);
        if (gap < 0) {
          ck_assert_msg(t.num_contacts > 0, "link %d: no contact 2 mm deep", i);
          ck_assert_msg(fabs(t.max_penetration - 0.002) < 1e-4,
                        "link %d: depth %g", i, t.max_penetration);
        } else {
          ck_assert_int_eq(t.num_contacts, 0);
          ck_assert(t.max_penetration == 0);
        }
        ck_assert_int_eq(t.closest_link, i);
        ck_assert_int_eq(t.closest_object, 0);
        ck_assert_msg(fabs(t.min_distance - gap) < 1e-6,
                      "link %d: min_distance %.9g, analytic %.9g", i,
                      t.min_distance, gap);
        unrig(&r);
      }
    }
    unrig(&r0);
  }
}
END_TEST

/*
 * min_distance against analytic values. distance.json: the link (radius
 * 0.03) based at z 0.5 above a box whose top is z 0.3; tilted by a the
 * lowest point of the capsule is the lower end's sphere. Then a ball at
 * random places around the link: segment distance minus both radii.
 */
START_TEST(min_distance_is_analytic)
{
  firas_scenario_t base = load(PLANT_DATA "/distance.json");
  ck_assert_int_eq(base.num_objects, 1);
  const double r = base.joints[0].radius, L = base.joints[0].tip[2];
  double worst = 0;
  const double tilts[] = {0.0, 0.1, 0.3, -0.2, 0.35, 0.05};
  for (size_t k = 0; k < sizeof tilts / sizeof tilts[0]; k++) {
    firas_scenario_t sc = base;
    sc.q0[0] = M_PI / 2 + tilts[k];
    rig_t rg = rig(&sc);
    firas_plant_truth_t t;
    firas_plant_ground_truth(rg.p, &t);
    double zb = 0.5, zt = 0.5 + L * cos(sc.q0[0]);
    double want = fmin(zb, zt) - r - 0.3;
    printf("above box, tilt %+.2f rad: min_distance %.9f m, analytic %.9f m\n",
           tilts[k], t.min_distance, want);
    ck_assert_int_eq(t.closest_link, 0);
    ck_assert_int_eq(t.closest_object, 0);
    ck_assert_int_eq(t.num_contacts, 0);
    ck_assert_msg(fabs(t.min_distance - want) < 1e-6, "tilt %g: %.9g vs %.9g",
                  tilts[k], t.min_distance, want);
    worst = fmax(worst, fabs(t.min_distance - want));
    unrig(&rg);
  }
  /* A ball: the minimum is inside the segment, between samples. */
  unsigned seed = 7;
  double worst_ball = 0;
  for (int k = 0; k < 40; k++) {
    firas_scenario_t sc = base;
    double R = 0.03 + 0.1 * rand_r(&seed) / RAND_MAX;
    double c[3] = {-0.1 + 0.6 * rand_r(&seed) / RAND_MAX,
                   -0.2 + 0.4 * rand_r(&seed) / RAND_MAX,
                   0.5 + (k % 2 ? 1 : -1) * (0.065 + R + 0.2 * rand_r(&seed) / RAND_MAX)};
    set_sphere(&sc, 0, c, R, FIRAS_CONTACT_SENSED);
    rig_t rg = rig(&sc);
    firas_plant_truth_t t;
    firas_plant_ground_truth(rg.p, &t);
    double a[3] = {0, 0, 0.5}, b[3] = {L, 0, 0.5};
    double want = seg_dist(a, b, c) - R - r;
    worst_ball = fmax(worst_ball, fabs(t.min_distance - want));
    ck_assert_msg(fabs(t.min_distance - want) < 1e-6,
                  "ball %d at (%g %g %g) R %g: %.9g vs %.9g", k, c[0], c[1],
                  c[2], R, t.min_distance, want);
    unrig(&rg);
  }
  printf("min_distance: worst error %.3e m above the box, %.3e m to 40 balls "
         "(sampling alone guarantees %.1f mm)\n", worst, worst_ball,
         FIRAS_PLANT_DISTANCE_SPACING / 2 * 1e3);
}
END_TEST

/*
 * An open box (scenarios/inside.json: a box minus a void poking out through
 * its top face, walls 5.5 cm thick, its inner -x wall at x = 0.535 m):
 * Theta 4's last link hangs straight down at x, the tool at z. Through the
 * opening and 1 cm from the inner wall it touches nothing (that clearance
 * is min_distance, analytic); pushed into the wall it has contacts and a
 * negative min_distance. The same with a void whose rim is not on the box's
 * 32-segment mesh lattice (0.18 m: walls 4 cm), where a mesh cut along
 * its triangles overhangs the opening by up to a lattice cell (1.5 cm).
 */
typedef struct {
  const char *what;
  double q[4];
  double half;   /* the void's half-width, m */
  int touches;   /* contacts expected */
  double clear;  /* > 0: link 3's clearance from the inner -x wall, m */
} open_box_case_t;

START_TEST(open_box_contacts)
{
  const open_box_case_t cases[] = {
      {"through the opening", {0.3, 0.81570383, 0.92550230, 1.10038652}, 0.165, 0, 0},
      {"1 cm from the inner wall", {0.3, 0.40546273, 1.58878944, 0.84734048}, 0.165, 0, 0.01},
      {"into the wall", {0.3, 0.28281565, 1.83279972, 0.72597728}, 0.165, 1, 0},
      {"1 cm from an off-lattice wall", {0.3, 0.37375564, 1.65234911, 0.81548790}, 0.18, 0, 0.01},
      {"into an off-lattice wall", {0.3, 0.28281565, 1.83279972, 0.72597728}, 0.18, 1, 0},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    firas_scenario_t sc = load(FIRAS_SCENARIO_DIR "/inside.json");
    ck_assert_int_eq(sc.num_objects, 1);
    ck_assert_int_eq(sc.objects[0].num_voids, 1);
    sc.objects[0].voids[0].size[0] = sc.objects[0].voids[0].size[1] = cases[c].half;
    sc.objects[0].contact = FIRAS_CONTACT_SENSED; /* where it is, not pushed out */
    memcpy(sc.q0, cases[c].q, sizeof cases[c].q);
    rig_t rg = rig(&sc);
    firas_plant_truth_t t;
    firas_plant_ground_truth(rg.p, &t);
    double a[3], b[3];
    model_segment(&rg, &sc, 3, a, b);
    const double wall = sc.objects[0].voids[0].pose.xyz[0] - cases[c].half;
    printf("open box, %s: link 3 at x %.4f m (inner wall %.4f), %d contacts, "
           "min_distance %.4f m (link %d)\n", cases[c].what, a[0], wall,
           t.num_contacts, t.min_distance, t.closest_link);
    ck_assert_msg(fabs(a[0] - b[0]) < 1e-6, "%s: link 3 not vertical", cases[c].what);
    if (cases[c].touches) {
      ck_assert_msg(t.num_contacts > 0, "%s: no contact", cases[c].what);
      ck_assert_msg(t.min_distance < 0, "%s: min_distance %g", cases[c].what,
                    t.min_distance);
    } else {
      ck_assert_msg(t.num_contacts == 0, "%s: %d contacts", cases[c].what,
                    t.num_contacts);
      ck_assert_msg(t.min_distance > 0, "%s: min_distance %g", cases[c].what,
                    t.min_distance);
    }
    if (cases[c].clear > 0) {
      const double want = a[0] - wall - sc.joints[3].radius;
      ck_assert_msg(fabs(want - cases[c].clear) < 1e-3, "%s: set-up %g", cases[c].what, want);
      ck_assert_int_eq(t.closest_link, 3);
      ck_assert_msg(fabs(t.min_distance - want) < 1e-6, "%s: min_distance %.9g, "
                    "analytic %.9g", cases[c].what, t.min_distance, want);
    }
    unrig(&rg);
  }
}
END_TEST

/* In-process controller stand-in: model gravity + PD toward a target that
 * ramps from q0 at `rate` rad/s up to q_end. */
typedef struct {
  int contacts_steps;
  int max_contacts;
  double max_pen, min_dist, q_final;
  long allocs;
  int64_t steps;
} drive_t;

static drive_t drive(const firas_scenario_t *sc, double q_end, double rate,
                     int steps)
{
  rig_t r = rig(sc);
  drive_t d = {0, 0, 0, INFINITY, 0, 0, 0};
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  /* Only the plant's calls are counted (Check's assertions allocate). */
  int bad = 0;
  for (int k = 0; k < steps; k++) {
    firas_plant_state(r.p, q, qd, NULL);
    firas_fk(r.m, r.d, q);
    firas_gravity_torque(r.m, r.d, tau);
    double tgt = sc->q0[0] + rate * k * sc->sim.dt_s;
    if ((q_end - tgt) * rate < 0)
      tgt = q_end;
    tau[0] += 30.0 * (tgt - q[0]) - 3.0 * qd[0];
    firas_plant_truth_t t;
    long a0 = plant_alloc_count;
    bad += firas_plant_step(r.p, tau, 0, NULL, 0) != FIRAS_OK;
    firas_plant_ground_truth(r.p, &t);
    d.allocs += plant_alloc_count - a0;
    if (t.num_contacts > 0)
      d.contacts_steps++;
    d.max_contacts = t.num_contacts > d.max_contacts ? t.num_contacts : d.max_contacts;
    d.max_pen = fmax(d.max_pen, t.max_penetration);
    d.min_dist = fmin(d.min_dist, t.min_distance);
  }
  ck_assert_int_eq(bad, 0);
  firas_plant_state(r.p, q, NULL, NULL);
  d.q_final = q[0];
  firas_plant_costs_t c;
  firas_plant_costs(r.p, &c);
  printf("  %s: %lld steps, collision %.2f us/step, min_distance %.2f "
         "us/step (worst %.2f us wall), %.1f evaluations/step (at most %lld)\n",
         sc->name, (long long)c.measures, c.collide_s / c.measures * 1e6,
         c.distance_s / c.measures * 1e6, c.distance_max_s * 1e6,
         (double)c.distance_evals / c.measures, (long long)c.distance_evals_max);
  unrig(&r);
  return d;
}

/*
 * The arm driven into a box, a cone (trimesh) and an enclosure's inner
 * wall: contacts, shallow penetration, stopped short of the target, and
 * not a single allocation in any step (counted process-wide, ODE included).
 */
START_TEST(no_allocation_in_steps_with_contacts)
{
  const char *files[] = {"bump_box", "bump_cone", "enclosure", "bump_box_sensed"};
  const double q_end[] = {1.2, 1.2, 1.4, 1.2};
  for (int f = 0; f < 4; f++) {
    char path[512];
    snprintf(path, sizeof path, PLANT_DATA "/%s.json", files[f]);
    firas_scenario_t sc = load(path);
    drive_t d = drive(&sc, q_end[f], 1.0, 2200);
    printf("%s: %d steps in contact (up to %d points), max penetration %.3f "
           "mm, min_distance %.3f mm, q end %.4f rad, %ld allocations in "
           "2200 steps\n", files[f], d.contacts_steps, d.max_contacts,
           d.max_pen * 1e3, d.min_dist * 1e3, d.q_final, d.allocs);
    ck_assert_msg(d.allocs == 0, "%s: %ld allocations in the steps", files[f],
                  d.allocs);
    ck_assert_msg(d.contacts_steps > 100, "%s: %d steps in contact", files[f],
                  d.contacts_steps);
    if (f < 3) {
      ck_assert_msg(d.max_pen < 0.002, "%s: penetration %g", files[f], d.max_pen);
      ck_assert_msg(d.q_final < q_end[f] - 0.2, "%s: not stopped (q %g)",
                    files[f], d.q_final);
    } else {
      ck_assert_msg(fabs(d.q_final - q_end[f]) < 0.01, "%s: q %g", files[f],
                    d.q_final);
    }
  }
}
END_TEST

/* What the ground truth costs on a busy scene: theta4 among 10 objects
 * (boxes, cylinders, cones, a ball) near its path; printed for the report,
 * bounded loosely (a loaded machine must not fail it). */
START_TEST(ground_truth_cost)
{
  firas_scenario_t sc = load(THETA4);
  sc.num_objects = 0;
  for (int j = 0; j < 10; j++) {
    firas_object_spec_t *o = &sc.objects[j];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "o%d", j);
    o->num_primitives = 1;
    firas_prim_spec_t *pr = &o->primitives[0];
    pr->type = j % 4 == 0 ? FIRAS_PRIM_BOX
               : j % 4 == 1 ? FIRAS_PRIM_CYLINDER
               : j % 4 == 2 ? FIRAS_PRIM_CONE : FIRAS_PRIM_SPHERE;
    double ang = 0.6 * j - 1.5;
    pr->pose.xyz[0] = 1.0 * sin(ang);
    pr->pose.xyz[1] = 0.25 * (j % 3 - 1);
    pr->pose.xyz[2] = 0.4 + 0.9 * cos(ang);
    pr->size[0] = pr->size[1] = pr->size[2] = 0.08;
    o->eta = 0.01, o->influence = 0.1;
    o->contact = FIRAS_CONTACT_SENSED;
    sc.num_objects++;
  }
  firas_status_t st;
  rig_t r = rig(&sc);
  double tau[FIRAS_MAX_JOINTS], q[FIRAS_MAX_JOINTS];
  for (int k = 0; k < 2000; k++) {
    firas_plant_state(r.p, q, NULL, NULL);
    firas_fk(r.m, r.d, q);
    firas_gravity_torque(r.m, r.d, tau);
    for (int i = 0; i < 4; i++)
      tau[i] += 3.0 * sin(0.003 * k * (i + 1));
    st = firas_plant_step(r.p, tau, 0, NULL, 0);
    ck_assert_int_eq(st, FIRAS_OK);
  }
  firas_plant_costs_t c;
  firas_plant_costs(r.p, &c);
  double per = c.distance_s / c.measures * 1e6;
  printf("theta4 among 10 objects: collision %.2f us/step, min_distance %.2f "
         "us/step (worst %.2f us wall), %.1f evaluations/step (at most %lld; "
         "a plain 5 mm sampling: %d)\n", c.collide_s / c.measures * 1e6, per,
         c.distance_max_s * 1e6, (double)c.distance_evals / c.measures,
         (long long)c.distance_evals_max,
         10 * (int)ceil(1.25 / FIRAS_PLANT_DISTANCE_SPACING + 4));
  /* Counted, not timed (timing is the benchmark's): the bounded search
   * must stay far below plain sampling's evaluations. */
  const int plain = 10 * (int)ceil(1.25 / FIRAS_PLANT_DISTANCE_SPACING + 4);
  ck_assert_msg((double)c.distance_evals / c.measures < 0.25 * plain,
                "min_distance: %.1f evaluations per step (plain sampling %d)",
                (double)c.distance_evals / c.measures, plain);
  unrig(&r);
}
END_TEST

/* ---- the evolving world ---------------------------------------------------- */

/* theta4 with one box (half-extent 0.05 m) 0.35 m beside link 0's centre
 * of mass along +x, with `motion` and presence as given. */
static firas_scenario_t box_beside_link0(const firas_motion_spec_t *motion,
                                         double appears_at, double disappears_at)
{
  firas_scenario_t sc = load(THETA4);
  firas_plant_t *p = NULL;
  ck_assert_int_eq(firas_plant_create(&sc, &p, NULL, 0), FIRAS_OK);
  double R[9], c[3];
  firas_plant_body_pose(p, 0, R, c);
  firas_plant_destroy(p);
  firas_object_spec_t *o = &sc.objects[0];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "mover");
  o->num_primitives = 1;
  o->primitives[0].type = FIRAS_PRIM_BOX;
  for (int i = 0; i < 3; i++) {
    o->primitives[0].size[i] = 0.05;
    o->primitives[0].pose.xyz[i] = c[i] + (i == 0 ? 0.35 : 0.0);
  }
  o->eta = 0.01, o->influence = 0.1;
  if (motion)
    o->motion = *motion;
  o->appears_at = appears_at, o->disappears_at = disappears_at;
  sc.num_objects = 1;
  return sc;
}

typedef struct {
  int first_contact_tick; /* -1: none */
  double min_distance, max_pose_error;
  long allocs;
} mover_run_t;

/* `steps` steps with the brake on; contacts, distance, and the poses of
 * firas_plant_objects against firas_object_motion_at(tick * dt). */
static mover_run_t run_mover(const firas_scenario_t *sc, int steps)
{
  firas_plant_t *p = NULL;
  ck_assert_int_eq(firas_plant_create(sc, &p, NULL, 0), FIRAS_OK);
  mover_run_t r = {-1, 1e9, 0, 0};
  static firas_object_poses_t poses;
  for (int k = 0; k < steps; k++) {
    const long before = plant_alloc_count; /* the step's alone (Check's asserts allocate) */
    const firas_status_t st = firas_plant_step(p, NULL, 1, NULL, 0);
    r.allocs += plant_alloc_count - before;
    ck_assert_int_eq(st, FIRAS_OK);
    firas_plant_truth_t t;
    firas_plant_ground_truth(p, &t);
    if (t.num_contacts > 0 && r.first_contact_tick < 0)
      r.first_contact_tick = (int)firas_plant_tick(p);
    if (t.min_distance < r.min_distance)
      r.min_distance = t.min_distance;
    firas_plant_objects(p, &poses);
    double d[3];
    int present;
    firas_object_motion_at(&sc->objects[0], (double)firas_plant_tick(p) * sc->sim.dt_s, d,
                           NULL, &present);
    ck_assert_int_eq(poses.present[0], present);
    for (int i = 0; i < 3; i++)
      r.max_pose_error = fmax(r.max_pose_error, fabs(poses.displacement[0][i] - d[i]));
  }
  firas_plant_destroy(p);
  return r;
}

/* A box driven into the held arm (a kinematic body) makes contacts; the
 * same box at rest makes none; no step allocates. */
START_TEST(moving_object_drives_into_the_arm)
{
  firas_motion_spec_t m = {.kind = FIRAS_MOTION_LINEAR, .velocity = {-0.5, 0, 0},
                           .start_s = 0.1, .duration_s = 0.6};
  firas_scenario_t sc = box_beside_link0(&m, 0, 0);
  mover_run_t r = run_mover(&sc, 800);
  printf("mover: first contact at tick %d, min distance %.4f m, pose error %.3g m, "
         "%ld allocations\n", r.first_contact_tick, r.min_distance, r.max_pose_error,
         r.allocs);
  ck_assert_msg(r.first_contact_tick > 100, "contact at tick %d", r.first_contact_tick);
  ck_assert(r.min_distance < 0.0);
  ck_assert(r.max_pose_error < 1e-12);
  ck_assert_int_eq(r.allocs, 0);
  firas_scenario_t still = box_beside_link0(NULL, 0, 0);
  r = run_mover(&still, 800);
  ck_assert_int_eq(r.first_contact_tick, -1);
  ck_assert(r.min_distance > 0.2);
}
END_TEST

/* A box overlapping link 0 that appears at 0.2 s and is gone at 0.4 s:
 * contacts only while present, and min_distance ignores it otherwise. */
START_TEST(object_appears_and_disappears)
{
  firas_motion_spec_t m = {.kind = FIRAS_MOTION_WAYPOINTS, .num_waypoints = 1,
                           .waypoint_d = {{-0.35, 0, 0}}};
  firas_scenario_t sc = box_beside_link0(&m, 0.2, 0.4);
  firas_plant_t *p = NULL;
  ck_assert_int_eq(firas_plant_create(&sc, &p, NULL, 0), FIRAS_OK);
  static firas_object_poses_t poses;
  for (int k = 1; k <= 600; k++) {
    ck_assert_int_eq(firas_plant_step(p, NULL, 1, NULL, 0), FIRAS_OK);
    firas_plant_truth_t t;
    firas_plant_ground_truth(p, &t);
    const int changed = firas_plant_objects(p, &poses);
    const int present = k >= 200 && k < 400;
    ck_assert_int_eq(poses.present[0], present);
    ck_assert_int_eq(changed, k == 200 || k == 400);
    if (present)
      ck_assert_msg(t.num_contacts > 0 && t.min_distance < 0, "tick %d", k);
    else
      ck_assert_msg(t.num_contacts == 0 && t.closest_object == -1, "tick %d: %d contacts, closest object %d",
                    k, t.num_contacts, t.closest_object);
  }
  firas_plant_destroy(p);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"plant_unit", "unit", 60, NULL, NULL,
     {FIRAS_TEST(initial_pose_matches_model), FIRAS_TEST(one_step_matches_model_dynamics), FIRAS_TEST(angle_readback_matches_fk_after_motion), FIRAS_TEST(end_stops_hold_the_limits), FIRAS_TEST(brake_holds_a_moving_arm), FIRAS_TEST(nonfinite_command_refused), FIRAS_TEST(clamps_to_effort), FIRAS_TEST(explosion_detected), FIRAS_TEST(broken_constraint_detected), FIRAS_TEST(capsules_match_the_model), FIRAS_TEST(min_distance_is_analytic), FIRAS_TEST(open_box_contacts), FIRAS_TEST(no_allocation_in_steps_with_contacts), FIRAS_TEST(ground_truth_cost), FIRAS_TEST(moving_object_drives_into_the_arm), FIRAS_TEST(object_appears_and_disappears)}},
    {NULL}};
