/* The control law's attitude potential and joint posture attraction
 * (include/firas/control.h, F_att and F_q): both torques against finite
 * differences of potentials computed here from the model, the attitude
 * damping inside the damping bound, the stiffness bound over all springs,
 * energy never increasing along simulated runs (with obstacles and joint
 * barriers), RAM holding a tool axis or frame while it reaches a goal,
 * a posture steering a redundant arm, tasks without either bit for bit
 * unchanged, bad inputs, no allocation.
 * Linked with --wrap=malloc/calloc/realloc (tests/alloc_counter.c). */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/control.h"
#include "firas/field.h"
#include "firas/model.h"
#include "joint_sim.h"

#define N FIRAS_MAX_JOINTS

extern long alloc_counter;

static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;
static firas_control_t *ctl;

static void load_file(const char *name)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, name);
  ck_assert_msg(firas_scenario_load(path, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  for (int j = 0; j < N; j++)
    o.effort[j] = INFINITY; /* the terms compared, not clamped */
  o.log = NULL;
  ck_assert_int_eq(firas_control_create(model, &o, &ctl), FIRAS_OK);
}

static void unload(void)
{
  firas_control_destroy(ctl);
  firas_data_destroy(data);
  firas_model_destroy(model);
  ctl = NULL;
  data = NULL;
  model = NULL;
}

/* ---- tasks */
static firas_control_task_t plain(const double goal[3], double kp, double xi1, double xi2)
{
  firas_control_task_t t;
  memset(&t, 0, sizeof t);
  memcpy(t.goal, goal, sizeof t.goal);
  t.kp[0] = t.kp[1] = t.kp[2] = kp;
  t.xi1 = xi1;
  t.xi2 = xi2;
  return t;
}

static void set_axis(firas_control_task_t *t, const double a[3], const double d[3],
                     double k, double xi)
{
  t->attitude = FIRAS_ATTITUDE_AXIS;
  memcpy(t->tool_axis, a, sizeof t->tool_axis);
  memcpy(t->attitude_direction, d, sizeof t->attitude_direction);
  t->attitude_gain = k;
  t->attitude_damping = xi;
}

static void set_frame(firas_control_task_t *t, const double rpy[3], double k, double xi)
{
  t->attitude = FIRAS_ATTITUDE_FRAME;
  memcpy(t->attitude_rpy, rpy, sizeof t->attitude_rpy);
  t->attitude_gain = k;
  t->attitude_damping = xi;
}

static void set_posture(firas_control_task_t *t, const double *qd, double kq)
{
  t->num_posture = sc.num_joints;
  for (int j = 0; j < sc.num_joints; j++) {
    t->posture_q[j] = qd[j];
    t->posture_kq[j] = kq * (1 + 0.25 * j);
  }
}

/* ---- the potentials, from the model alone */
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Tool frame R (row-major) at q. */
static void tool_R(const double *q, double R[9])
{
  ck_assert_int_eq(firas_fk(model, data, q), FIRAS_OK);
  ck_assert_int_eq(firas_link_pose(model, data, sc.num_joints - 1, R, NULL), FIRAS_OK);
}

/* V_att (J) and the attitude error (rad, by acos). */
static double V_att(const firas_control_task_t *t, const double *q, double *err)
{
  double R[9], v = 0, e = 0;
  tool_R(q, R);
  if (t->attitude == FIRAS_ATTITUDE_AXIS) {
    double a[3], nt = sqrt(dot3(t->tool_axis, t->tool_axis));
    double nd = sqrt(dot3(t->attitude_direction, t->attitude_direction));
    for (int r = 0; r < 3; r++)
      a[r] = (R[3 * r] * t->tool_axis[0] + R[3 * r + 1] * t->tool_axis[1] +
              R[3 * r + 2] * t->tool_axis[2]) / nt;
    const double c = dot3(a, t->attitude_direction) / nd;
    v = t->attitude_gain * (1 - c);
    e = acos(fmax(-1, fmin(1, c)));
  } else if (t->attitude == FIRAS_ATTITUDE_FRAME) {
    double Rd[9], tr = 0;
    firas_rpy_to_matrix(t->attitude_rpy, Rd);
    for (int i = 0; i < 9; i++)
      tr += Rd[i] * R[i]; /* tr(Rd' R) */
    v = 0.5 * t->attitude_gain * (3 - tr);
    e = acos(fmax(-1, fmin(1, 0.5 * (tr - 1))));
  }
  if (err)
    *err = e;
  return v;
}

static double V_q(const firas_control_task_t *t, const double *q)
{
  double v = 0;
  for (int j = 0; j < t->num_posture; j++)
    v += 0.5 * t->posture_kq[j] * (q[j] - t->posture_q[j]) * (q[j] - t->posture_q[j]);
  return v;
}

/* T + V_a + V_att + V_q at (q, qd), the task's gains as given. */
static double energy(const firas_control_task_t *t, const double *q, const double *qd)
{
  double T, x[3], va = 0;
  const double vo = V_att(t, q, NULL);
  firas_fk(model, data, q);
  firas_kinetic_energy(model, data, qd, &T);
  firas_tool(model, data, x, NULL);
  for (int r = 0; r < 3; r++)
    va += 0.5 * t->kp[r] * (x[r] - t->goal[r]) * (x[r] - t->goal[r]);
  return T + va + vo + V_q(t, q);
}

static void sim_step(const double *tau, double *q, double *qd)
{
  ck_assert_int_eq(test_joint_sim_step(model, data, tau, q, qd, sc.sim.dt_s), 0);
}

static void random_q(double *q, unsigned seed)
{
  srand(seed);
  for (int j = 0; j < sc.num_joints; j++)
    q[j] = sc.joints[j].lower +
           (0.1 + 0.8 * rand() / (double)RAND_MAX) * (sc.joints[j].upper - sc.joints[j].lower);
}

/* ---- tests */

/* F_att + F_q = tau - F_g at rest without attraction is -dV/dq, V = V_att
 * + V_q computed above, by central differences, to 1e-6 of the largest
 * torque; the reported energies and error match. */
START_TEST(torques_are_exact_gradients)
{
  const char *files[] = {"ram.json", "theta4.json"};
  load_file(files[_i]);
  const int n = sc.num_joints;
  const double zero3[3] = {0, 0, 0}, ax[3] = {0.3, -0.2, 0.9}, dir[3] = {0.5, 0.4, -0.6},
               rpy[3] = {0.7, -1.1, 2.4};
  for (int kind = 0; kind < 3; kind++)
    for (unsigned seed = 1; seed <= 4; seed++) {
      double q[N], qd[N] = {0}, qp[N], tau[N], g[N], pq[N];
      random_q(q, seed);
      random_q(pq, seed + 100);
      firas_control_task_t t = plain(zero3, 0, 0, 0);
      if (kind == 0)
        set_axis(&t, ax, dir, 7.0, 0.3);
      else if (kind == 1)
        set_frame(&t, rpy, 4.0, 0.3);
      else
        set_posture(&t, pq, 3.0);
      firas_control_info_t info;
      ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
      ck_assert_double_eq(info.stiffness_scale, 1.0);
      firas_fk(model, data, q);
      firas_gravity_torque(model, data, g);
      double fmax_ = 0, worst = 0, err;
      for (int j = 0; j < n; j++)
        fmax_ = fmax(fmax_, fabs(tau[j] - g[j]));
      for (int j = 0; j < n; j++) {
        const double h = 1e-6;
        memcpy(qp, q, sizeof qp);
        qp[j] = q[j] + h;
        double Vp = V_att(&t, qp, NULL) + V_q(&t, qp);
        qp[j] = q[j] - h;
        double Vm = V_att(&t, qp, NULL) + V_q(&t, qp);
        worst = fmax(worst, fabs(-(Vp - Vm) / (2 * h) - (tau[j] - g[j])));
      }
      /* (a frame near pi from R_d feels little: its unstable equilibrium) */
      ck_assert_msg(fmax_ > 1e-3, "kind %d seed %u: no torque (%g), V %g err %g", kind, seed,
                    fmax_, info.attitude_energy, info.attitude_error);
      ck_assert_msg(worst <= 1e-6 * fmax_, "%s kind %d seed %u: |F + dV/dq| %g of %g",
                    sc.name, kind, seed, worst, fmax_);
      const double V = V_att(&t, q, &err);
      ck_assert_double_eq_tol(info.attitude_energy, V, 1e-12 * (1 + V));
      ck_assert_double_eq_tol(info.attitude_error, err, 1e-7);
      ck_assert_double_eq_tol(info.posture_energy, V_q(&t, q), 1e-12 * (1 + V_q(&t, q)));
      if (seed == 1)
        printf("%s kind %d: max |F| %.3g, gradient error %.2g, error %.3f rad\n", sc.name,
               kind, fmax_, worst, info.attitude_error);
    }
  unload();
}
END_TEST

/* lambda_max(L^-1 K L^-T), M = L L' (row-major n x n). */
static double lam_minv(const double *K, const double *M, int n)
{
  double L[N * N], B[N * N], A[N * N];
  ck_assert_int_eq(test_cholesky(M, n, L), 0);
  for (int pass = 0; pass < 2; pass++) { /* B = L^-1 K, then A = L^-1 B' */
    const double *src = pass ? B : K;
    double *dst = pass ? A : B;
    for (int c = 0; c < n; c++)
      for (int i = 0; i < n; i++) {
        double v = pass ? src[c * n + i] : src[i * n + c];
        for (int k = 0; k < i; k++)
          v -= L[i * n + k] * dst[k * n + c];
        dst[i * n + c] = v / L[i * n + i];
      }
  }
  return test_sym_max_eig(A, n);
}

/* The attitude damping xi_o Jw'Jw is in D: tau is affine in qd with slope
 * -(xi1 I + xi2 J'J + xi_o Jw'Jw) when small; a huge xi_o is bounded,
 * dt lambda_max(M^-1 D') <= alpha. */
START_TEST(attitude_damping_in_the_bound)
{
  load_file("ram.json");
  const int n = sc.num_joints;
  const double ax[3] = {0, 0, 1}, dir[3] = {0, 0, -1};
  double q[N], zero[N] = {0}, e[N], t0[N], t1[N], M[N * N], Jw[3 * N], J[3 * N], Dp[N * N];
  random_q(q, 3);
  for (int big = 0; big < 2; big++) {
    /* light damping on RAM's light wrist stays unbounded until xi_o is huge */
    firas_control_task_t t = plain(sc.plan[0].goal, 60, 0.01, 0.1);
    set_axis(&t, ax, dir, 5, big ? 1e5 : 0.002);
    firas_control_info_t info;
    ck_assert_int_eq(firas_control_step(ctl, &t, q, zero, t0, &info), FIRAS_OK);
    for (int j = 0; j < n; j++) {
      memset(e, 0, sizeof e);
      e[j] = 1;
      ck_assert_int_eq(firas_control_step(ctl, &t, q, e, t1, NULL), FIRAS_OK);
      for (int i = 0; i < n; i++)
        Dp[i * n + j] = -(t1[i] - t0[i]);
    }
    firas_fk(model, data, q);
    firas_mass_matrix(model, data, M);
    firas_tool(model, data, (double[3]){0}, J);
    firas_link_angular_jacobian(model, data, n - 1, Jw);
    if (!big) {
      ck_assert_double_eq(info.damping_scale_min, 1.0);
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
          double d = i == j ? t.xi1 : 0;
          for (int r = 0; r < 3; r++)
            d += t.xi2 * J[r * n + i] * J[r * n + j] +
                 t.attitude_damping * Jw[r * n + i] * Jw[r * n + j];
          ck_assert_double_eq_tol(Dp[i * n + j], d, 1e-9 * (1 + fabs(d)));
        }
    } else {
      const double lam = lam_minv(Dp, M, n), alpha = 0.5;
      printf("xi_o 1e5: damping scale %.3g, dt lambda_max %.4f\n", info.damping_scale_min,
             sc.sim.dt_s * lam);
      ck_assert(info.damping_scale_min < 1 && info.damping_bounded);
      ck_assert_msg(sc.sim.dt_s * lam <= alpha * (1 + 1e-6), "dt lambda %g", sc.sim.dt_s * lam);
    }
  }
  unload();
}
END_TEST

/* The stiffness bound covers k_o and K_q: a huge gain is scaled so that
 * dt^2 lambda_max(M^-1 s (J'KpJ + k_o Jw'Jw + K_q)) <= beta, reported in
 * info, and the loop stays stable; ordinary gains are untouched. */
START_TEST(huge_gains_scaled_and_stable)
{
  load_file("ram.json");
  const int n = sc.num_joints;
  const double ax[3] = {0, 0, 1}, dir[3] = {0, 0, -1}, beta = 1.0, dt = sc.sim.dt_s;
  for (int which = 0; which < 2; which++) {
    firas_control_t *fresh;
    firas_control_options_t o = firas_control_options_from_scenario(&sc);
    o.log = NULL;
    ck_assert_int_eq(firas_control_create(model, &o, &fresh), FIRAS_OK);
    firas_control_task_t t = plain(sc.plan[0].goal, 60, 2, 30);
    if (which == 0)
      set_axis(&t, ax, dir, 1e8, 0.5);
    else
      set_posture(&t, sc.q0, 1e8);
    double q[N], qd[N] = {0}, tau[N], M[N * N], J[3 * N], Jw[3 * N], K[N * N];
    memcpy(q, sc.q0, sizeof q);
    q[1] += 0.3; /* away from the posture */
    firas_control_info_t info;
    double smin = 1, Emax = 0, E0 = -1;
    for (int k = 0; k < 3000; k++) {
      ck_assert_int_eq(firas_control_step(fresh, &t, q, qd, tau, &info), FIRAS_OK);
      const double s = info.stiffness_scale;
      smin = fmin(smin, s);
      if (k == 0) { /* the bound as stated, from the model */
        firas_fk(model, data, q);
        firas_mass_matrix(model, data, M);
        firas_tool(model, data, (double[3]){0}, J);
        firas_link_angular_jacobian(model, data, n - 1, Jw);
        for (int i = 0; i < n; i++)
          for (int j = 0; j < n; j++) {
            double v = i == j ? (t.num_posture ? t.posture_kq[i] : 0) : 0;
            for (int r = 0; r < 3; r++)
              v += t.kp[r] * J[r * n + i] * J[r * n + j] +
                   (t.attitude ? t.attitude_gain : 0) * Jw[r * n + i] * Jw[r * n + j];
            K[i * n + j] = s * v;
          }
        const double a = dt * dt * lam_minv(K, M, n);
        ck_assert_msg(s < 1e-3 && a <= beta * (1 + 1e-6) && a > 0.99 * beta,
                      "scale %g, dt^2 lambda %g", s, a);
        ck_assert_int_eq(info.stiffness_bounded, 1);
      }
      const double E = info.kinetic_energy + info.attraction_energy + info.attitude_energy +
                       info.posture_energy;
      if (E0 < 0)
        E0 = E;
      Emax = fmax(Emax, E);
      for (int j = 0; j < n; j++)
        ck_assert(isfinite(q[j]) && isfinite(qd[j]));
      sim_step(tau, q, qd);
    }
    printf("%s 1e8: stiffness scale min %.3g, E %.3g J -> max %.3g J, final %.3g J, "
           "attitude error %.3g rad\n",
           which ? "K_q" : "k_o", smin, E0, Emax, info.kinetic_energy + info.attraction_energy +
           info.attitude_energy + info.posture_energy, info.attitude_error);
    ck_assert_msg(Emax <= 1.05 * E0, "energy grew from %g to %g", E0, Emax);
    firas_control_destroy(fresh);
  }
  unload();
}
END_TEST

/* A FIRAS_SCENARIO_DIR arm's field: its PSPs and joint barriers, plus one
 * sphere (distance form, so its potential is the law's own report). */
static void field_with_sphere(const double c[3], double r)
{
  static firas_field_t f;
  ck_assert_int_eq(firas_field_from_scenario(&sc, &f), FIRAS_OK);
  f.potential = FIRAS_POTENTIAL_PAPER;
  f.num_objects = 1;
  firas_object_spec_t *o = &f.objects[0];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "sphere");
  o->num_primitives = 1;
  o->primitives[0].type = FIRAS_PRIM_SPHERE;
  memcpy(o->primitives[0].pose.xyz, c, sizeof o->primitives[0].pose.xyz);
  o->primitives[0].size[0] = o->primitives[0].size[1] = o->primitives[0].size[2] = r;
  o->eta = 0.05;
  o->influence = 0.1;
  f.approach_speed = 0.3;
  f.eta_q = 0.01;
  for (int j = 0; j < sc.num_joints; j++)
    f.rho_q[j] = 0.3;
  char why[200];
  ck_assert_msg(firas_field_check(&f, sc.num_joints, why, sizeof why) == FIRAS_OK, "%s", why);
  ck_assert_msg(f.num_psps > 0, "%s: no PSPs from the scenario", sc.name);
  ck_assert_int_eq(firas_control_set_field(ctl, &f), FIRAS_OK);
}

/* T + V_a + V_att + V_q + V_obst + V_lim never increases along a simulated
 * run (the first four computed here, the field's two as the law reports
 * them, each at the state the tick saw): theta4 with an in-plane axis, a
 * posture, a sphere beside its way and the joint barriers; RAM with its
 * axis down, then its whole frame. */
START_TEST(energy_never_increases)
{
  load_file(_i == 0 ? "theta4.json" : "ram.json");
  const double x[3] = {1, 0, 0}, z[3] = {0, 0, 1}, down[3] = {0, 0, -1},
               rpy[3] = {0, M_PI, 0.2}, sphere[3] = {0.80, 0, 0.62};
  firas_control_task_t t = plain(sc.plan[0].goal, 60, sc.control.xi1, sc.control.xi2);
  if (_i == 0) {
    set_axis(&t, z, x, 3.0, 0.0); /* no attitude damping: xi1, xi2 only */
    const double pq[4] = {0.5, 0.5, 0.5, 0.5};
    set_posture(&t, pq, 1.0);
    field_with_sphere(sphere, 0.05);
  } else if (_i == 1) {
    set_axis(&t, z, down, 3.0, 0.2);
  } else {
    set_frame(&t, rpy, 3.0, 0.2);
    set_posture(&t, sc.q0, 0.5);
  }
  double q[N], qd[N] = {0}, tau[N];
  memcpy(q, sc.q0, sizeof q);
  firas_control_info_t info;
  double Eprev = 0, E0 = 0, worst = 0, Vfmax = 0, e0 = 0;
  for (int k = 0; k < 5000; k++) {
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    ck_assert_double_eq(info.stiffness_scale, 1.0);
    ck_assert(!info.penetration);
    const double E = energy(&t, q, qd) + info.obstacle_energy + info.limit_energy;
    Vfmax = fmax(Vfmax, info.obstacle_energy);
    if (k == 0)
      E0 = E, e0 = info.attitude_error;
    else
      worst = fmax(worst, (E - Eprev) / E0);
    Eprev = E;
    sim_step(tau, q, qd);
  }
  printf("%s %s: E %.4g J -> %.4g J, worst step increase %.2g of E0, V_obst max %.3g J, "
         "attitude error %.3f -> %.4f rad, distance %.4f m\n",
         sc.name, _i == 2 ? "frame" : "axis", E0, Eprev, worst, Vfmax, e0,
         info.attitude_error, info.distance);
  fflush(stdout);
  ck_assert_msg(worst < 1e-6, "energy rose by %g of E0 in one tick", worst);
  ck_assert(Eprev < 0.5 * E0);
  if (_i > 0) /* theta4's axis gives way to the posture and the goal */
    ck_assert(info.attitude_error < 0.5 * e0);
  if (_i == 0)
    ck_assert_msg(Vfmax > 0, "the sphere was never felt");
  unload();
}
END_TEST

/* RAM reaches a goal with its tool axis down (AXIS) or its whole tool
 * frame at R_d (FRAME), from q0 where the axis is 77 degrees off: the goal
 * is the tool point of q* = (0.2, 0.6, 0, 1.2, pi - 1.8, 0), whose frame is
 * Rz(0.2) Ry(pi), so both can be met at once. */
START_TEST(ram_holds_attitude_while_reaching)
{
  load_file("ram.json");
  const double qs[6] = {0.2, 0.6, 0, 1.2, M_PI - 1.8, 0}, z[3] = {0, 0, 1},
               down[3] = {0, 0, -1}, rpy[3] = {0, M_PI, 0.2};
  double goal[3];
  firas_fk(model, data, qs);
  firas_tool(model, data, goal, NULL);
  firas_control_task_t t = plain(goal, sc.control.kp[0], sc.control.xi1, sc.control.xi2);
  if (_i == 0)
    set_axis(&t, z, down, 4.0, 0.3);
  else
    set_frame(&t, rpy, 4.0, 0.3);
  double q[N], qd[N] = {0}, tau[N];
  memcpy(q, sc.q0, sizeof q);
  firas_control_info_t info;
  double e0 = -1, emax_late = 0;
  for (int k = 0; k < 10000; k++) {
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    if (k == 0)
      e0 = info.attitude_error;
    if (k >= 8000)
      emax_late = fmax(emax_late, info.attitude_error);
    sim_step(tau, q, qd);
  }
  printf("ram %s: attitude error %.3f rad -> %.2g rad (max over the last 2 s %.2g), "
         "distance %.2g m, speed %.2g m/s\n",
         _i ? "frame" : "axis", e0, info.attitude_error, emax_late, info.distance, info.speed);
  ck_assert(e0 > 1.0);
  ck_assert_msg(emax_late < 0.5 * M_PI / 180, "attitude error %g rad", emax_late);
  ck_assert_msg(info.distance < sc.plan[0].tolerance, "distance %g m", info.distance);
  unload();
}
END_TEST

/* A posture picks theta4's configuration among those that put the tool at
 * the goal: with it the arm ends within 0.02 rad of q_d (whose tool point
 * is the goal); without it, elsewhere. */
START_TEST(posture_steers_a_redundant_arm)
{
  load_file("theta4.json");
  const int n = sc.num_joints;
  const double pq[4] = {-0.2, 1.3, 0.9, -0.6};
  double goal[3];
  firas_fk(model, data, pq);
  firas_tool(model, data, goal, NULL);
  double off[2];
  for (int with = 0; with < 2; with++) {
    firas_control_task_t t = plain(goal, sc.control.kp[0], sc.control.xi1, sc.control.xi2);
    if (with)
      set_posture(&t, pq, 2.0);
    double q[N], qd[N] = {0}, tau[N];
    memcpy(q, sc.q0, sizeof q);
    firas_control_info_t info;
    for (int k = 0; k < 12000; k++) {
      ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
      sim_step(tau, q, qd);
    }
    off[with] = 0;
    for (int j = 0; j < n; j++)
      off[with] = fmax(off[with], fabs(q[j] - pq[j]));
    printf("theta4 %s posture: max |q - q_d| %.4f rad, distance %.2g m, V_q %.3g J\n",
           with ? "with" : "without", off[with], info.distance, info.posture_energy);
    ck_assert_msg(info.distance < sc.plan[0].tolerance, "distance %g", info.distance);
  }
  ck_assert_msg(off[1] < 0.02, "posture missed by %g rad", off[1]);
  ck_assert_msg(off[0] > 0.2, "without posture the arm went to q_d anyway (%g)", off[0]);
  unload();
}
END_TEST

/* attitude NONE and num_posture 0 are the law without them, bit for bit,
 * whatever the other fields hold; bad values are refused. */
START_TEST(off_means_off_and_bad_values)
{
  load_file("ram.json");
  const int n = sc.num_joints;
  double q[N], qd[N], a[N], b[N];
  random_q(q, 9);
  for (int j = 0; j < n; j++)
    qd[j] = 0.1 * (j - 2);
  firas_control_task_t t = plain(sc.plan[0].goal, 60, 2, 30), u = t;
  u.tool_axis[0] = NAN, u.attitude_gain = 1e9, u.attitude_damping = -3;
  for (int j = 0; j < N; j++)
    u.posture_q[j] = 1e300, u.posture_kq[j] = NAN;
  firas_control_info_t ia, ib;
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, a, &ia), FIRAS_OK);
  ck_assert_int_eq(firas_control_step(ctl, &u, q, qd, b, &ib), FIRAS_OK);
  for (int j = 0; j < n; j++)
    ck_assert_msg(a[j] == b[j], "joint %d: %.17g vs %.17g", j, a[j], b[j]);
  ck_assert(ia.attitude_error == 0 && ia.attitude_energy == 0 && ia.posture_energy == 0);
  const double z[3] = {0, 0, 1}, zero3[3] = {0, 0, 0};
  const firas_status_t I = FIRAS_ERR_INVALID_ARG, F = FIRAS_ERR_NONFINITE;
#define REFUSED(mod, code)                                                     \
  do {                                                                         \
    u = t;                                                                     \
    set_axis(&u, z, z, 1, 0);                                                  \
    set_posture(&u, q, 1);                                                     \
    mod;                                                                       \
    memcpy(b, a, sizeof b);                                                    \
    ck_assert_int_eq(firas_control_step(ctl, &u, q, qd, b, NULL), code);       \
    if (code != FIRAS_OK)                                                      \
      ck_assert(memcmp(a, b, sizeof(double) * n) == 0); /* untouched */        \
  } while (0)
  REFUSED((void)0, FIRAS_OK);
  REFUSED(u.attitude = (firas_attitude_kind_t)3, I);
  REFUSED(memcpy(u.tool_axis, zero3, sizeof zero3), I);
  REFUSED(u.attitude_direction[1] = NAN, F);
  REFUSED(u.attitude = FIRAS_ATTITUDE_FRAME; u.attitude_rpy[2] = INFINITY, F);
  REFUSED(u.attitude_gain = -1, I);
  REFUSED(u.attitude_damping = NAN, F);
  REFUSED(u.num_posture = n - 1, I);
  REFUSED(u.posture_q[2] = NAN, F);
  REFUSED(u.posture_kq[0] = -1, I);
#undef REFUSED
  unload();
}
END_TEST

START_TEST(no_allocation_per_tick)
{
  load_file("ram.json");
  const double z[3] = {0, 0, 1}, down[3] = {0, 0, -1}, rpy[3] = {0.1, 2, 0.3};
  double q[N], qd[N] = {0}, tau[N];
  random_q(q, 4);
  firas_control_task_t t = plain(sc.plan[0].goal, 1e7, 200, 3000); /* every bound */
  set_axis(&t, z, down, 1e7, 1e4);
  set_posture(&t, sc.q0, 1e7);
  firas_control_info_t info;
  const long a0 = alloc_counter;
  for (int k = 0; k < 200; k++) {
    if (k == 100)
      set_frame(&t, rpy, 1e7, 1e4);
    q[0] += 1e-3;
    firas_control_step(ctl, &t, q, qd, tau, &info);
  }
  const long allocs = alloc_counter - a0;
  ck_assert_int_eq(allocs, 0);
  ck_assert(info.damping_bounded && info.stiffness_bounded);
  unload();
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"attitude", "law", 240, NULL, NULL,
     {FIRAS_TEST_LOOP(torques_are_exact_gradients, 0, 2),
      FIRAS_TEST(attitude_damping_in_the_bound), FIRAS_TEST(huge_gains_scaled_and_stable),
      FIRAS_TEST_LOOP(energy_never_increases, 0, 3),
      FIRAS_TEST_LOOP(ram_holds_attitude_while_reaching, 0, 2),
      FIRAS_TEST(posture_steers_a_redundant_arm), FIRAS_TEST(off_means_off_and_bad_values),
      FIRAS_TEST(no_allocation_per_tick)}},
    {NULL}};
