/* The execution level's control law (include/firas/control.h): each term
 * against an independent computation from the model's functions, the
 * output check, the damping bound in a simulated joint-space loop, chains
 * up to 12 joints, and no allocation per tick.
 *
 * Linked with --wrap=malloc/calloc/realloc (tests/alloc_counter.c): the
 * no-allocation checks count every allocation between two points. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/control.h"
#include "joint_sim.h"
#include "firas/model.h"
#include "firas/scenario.h"

#define N FIRAS_MAX_JOINTS

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

/* ---- fixtures */
static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;
static firas_control_t *ctl;

static void load_json(const char *json)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_parse(json, "test", &sc, err, sizeof err);
  ck_assert_msg(st == FIRAS_OK, "scenario: %s", err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
}

static void load_file(const char *name)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, name);
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  ck_assert_msg(st == FIRAS_OK, "scenario: %s", err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
}

/* Controller with unlimited effort (so terms can be compared) unless
 * `clamp`, silent log. */
static void make_ctl(int clamp)
{
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  if (!clamp)
    for (int j = 0; j < N; j++)
      o.effort[j] = INFINITY;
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

/* A serial chain of n joints in JSON: axes cycle y, x, z, every third
 * joint prismatic along z; the last link can be made a light wrist roll
 * (axis along the link, 50 g, 1 cm radius). */
static void chain_json(int n, int light_wrist, char *buf, size_t len)
{
  size_t o = 0;
  o += snprintf(buf + o, len - o,
                "{\"name\":\"chain%d\",\"gravity\":[0,0,-9.81],\"arm\":{"
                "\"base\":{\"xyz\":[0,0,0],\"rpy\":[0,0,0]},\"joints\":[",
                n);
  for (int i = 0; i < n; i++) {
    int wrist = light_wrist && i == n - 1;
    int prism = !wrist && i % 3 == 2;
    const char *axis = wrist ? "[0,0,1]" : (i % 3 == 0 ? "[0,1,0]" : i % 3 == 1 ? "[1,0,0]" : "[0,0,1]");
    double L = wrist ? 0.04 : 0.3 - 0.015 * i;
    double m = wrist ? 0.05 : 2.0 - 0.12 * i;
    double r = wrist ? 0.01 : 0.04;
    o += snprintf(buf + o, len - o,
                  "%s{\"name\":\"j%d\",\"type\":\"%s\",\"origin\":{\"xyz\":[0,0,%g],"
                  "\"rpy\":[0,0,0]},\"axis\":%s,\"limits\":{\"lower\":%s,"
                  "\"upper\":%s,\"effort\":%g,\"velocity\":4},\"link\":{"
                  "\"mass\":%g,\"com\":[0,0,%g],\"shape\":{\"tip\":[0,0,%g],"
                  "\"radius\":%g}}}",
                  i ? "," : "", i, prism ? "prismatic" : "revolute",
                  i ? 0.3 - 0.015 * (i - 1) : 0.0, axis, prism ? "-0.1" : "-2.6",
                  prism ? "0.1" : "2.6", 40.0 - 2 * i, m, L / 2, L, r);
  }
  o += snprintf(buf + o, len - o,
                "],\"tool\":[%s,0,%g]},\"initial\":{\"q\":[", light_wrist ? "0.02" : "0",
                light_wrist ? 0.05 : 0.1);
  for (int i = 0; i < n; i++)
    o += snprintf(buf + o, len - o, "%s%g", i ? "," : "", (i % 3 == 2 && !(light_wrist && i == n - 1)) ? 0.02 : 0.1 * ((i % 4) + 1));
  o += snprintf(buf + o, len - o,
                "]},\"control\":{\"kp\":[60,60,60],\"xi1\":2.0,\"xi2\":30.0},"
                /* the plan is the loader's: a goal every chain reaches (its first joint) */
                "\"plan\":[{\"op\":\"move\",\"goal\":[0,0,0],"
                "\"tolerance\":0.005,\"timeout\":8}],\"sim\":{\"dt\":0.001}}");
  ck_assert(o < len);
}

static void sample_q(double *q, double *qd, unsigned seed)
{
  srand(seed);
  for (int j = 0; j < sc.num_joints; j++) {
    const firas_joint_spec_t *js = &sc.joints[j];
    double u = (double)rand() / RAND_MAX;
    q[j] = js->lower + (0.1 + 0.8 * u) * (js->upper - js->lower);
    qd[j] = 0.5 * ((double)rand() / RAND_MAX - 0.5);
  }
}

static firas_control_task_t task_of(double kp, double xi1, double xi2)
{
  firas_control_task_t t = {.goal = {0.5, 0.1, 0.4}, .kp = {kp, kp, kp}, .xi1 = xi1,
                            .xi2 = xi2};
  return t;
}

/* Hand computation: tau = g - J'Kp(x - goal) - xi1 qd - xi2 J'J qd. */
static void hand_law(const firas_control_task_t *t, const double *q,
                     const double *qd, double *tau)
{
  const int n = sc.num_joints;
  double x[3], J[3 * N], g[N], xd[3] = {0, 0, 0};
  ck_assert_int_eq(firas_fk(model, data, q), FIRAS_OK);
  ck_assert_int_eq(firas_tool(model, data, x, J), FIRAS_OK);
  ck_assert_int_eq(firas_gravity_torque(model, data, g), FIRAS_OK);
  for (int r = 0; r < 3; r++)
    for (int j = 0; j < n; j++)
      xd[r] += J[r * n + j] * qd[j];
  for (int j = 0; j < n; j++) {
    double fa = 0, fd = 0;
    for (int r = 0; r < 3; r++) {
      fa -= J[r * n + j] * t->kp[r] * (x[r] - t->goal[r]);
      fd -= t->xi2 * J[r * n + j] * xd[r];
    }
    tau[j] = g[j] + fa + fd - t->xi1 * qd[j];
  }
}

static double tol_of(const double *a, int n)
{
  double m = 0;
  for (int j = 0; j < n; j++)
    m = fmax(m, fabs(a[j]));
  return 1e-9 * (1 + m);
}


/* The damping matrix the controller applied at q: tau is affine in qd. */
static void applied_damping(const firas_control_task_t *t, const double *q,
                            double *Dp, firas_control_info_t *info)
{
  const int n = sc.num_joints;
  double zero[N] = {0}, e[N], tau0[N], tau1[N];
  ck_assert_int_eq(firas_control_step(ctl, t, q, zero, tau0, info), FIRAS_OK);
  for (int j = 0; j < n; j++) {
    memset(e, 0, sizeof e);
    e[j] = 1;
    ck_assert_int_eq(firas_control_step(ctl, t, q, e, tau1, NULL), FIRAS_OK);
    for (int i = 0; i < n; i++)
      Dp[i * n + j] = -(tau1[i] - tau0[i]);
  }
}

/* ---- tests */

START_TEST(gravity_term_alone)
{
  load_file("theta4.json");
  make_ctl(0);
  firas_control_task_t t = task_of(0, 0, 0);
  double q[N], qd[N], tau[N], g[N];
  for (unsigned s = 1; s <= 20; s++) {
    sample_q(q, qd, s);
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_OK);
    firas_fk(model, data, q);
    firas_gravity_torque(model, data, g);
    for (int j = 0; j < sc.num_joints; j++)
      ck_assert_double_eq_tol(tau[j], g[j], tol_of(g, sc.num_joints));
  }
  unload();
}
END_TEST

START_TEST(law_matches_hand_computation)
{
  /* theta4 and a 12-joint spatial chain, gains small enough not to bound */
  static char json[16384];
  for (int which = 0; which < 2; which++) {
    if (which == 0) {
      load_file("theta4.json");
    } else {
      chain_json(12, 0, json, sizeof json);
      load_json(json);
    }
    make_ctl(0);
    firas_control_task_t t = task_of(40, 0.05, 0.5);
    t.kp[1] = 25;
    t.kp[2] = 70;
    double q[N], qd[N], tau[N], ref[N];
    firas_control_info_t info;
    for (unsigned s = 1; s <= 20; s++) {
      sample_q(q, qd, s);
      ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
      ck_assert_double_eq(info.damping_scale_min, 1.0);
      ck_assert_double_eq(info.stiffness_scale, 1.0);
      ck_assert_int_eq(info.num_saturated, 0);
      hand_law(&t, q, qd, ref);
      for (int j = 0; j < sc.num_joints; j++)
        ck_assert_double_eq_tol(tau[j], ref[j], tol_of(ref, sc.num_joints));
      /* info against the model */
      double x[3], T;
      firas_tool(model, data, x, NULL);
      firas_kinetic_energy(model, data, qd, &T);
      double d2 = 0, va = 0;
      for (int r = 0; r < 3; r++) {
        ck_assert_double_eq_tol(info.tool[r], x[r], 1e-12);
        d2 += (x[r] - t.goal[r]) * (x[r] - t.goal[r]);
        va += 0.5 * t.kp[r] * (x[r] - t.goal[r]) * (x[r] - t.goal[r]);
      }
      ck_assert_double_eq_tol(info.distance, sqrt(d2), 1e-12);
      ck_assert_double_eq_tol(info.attraction_energy, va, 1e-9 * (1 + va));
      ck_assert_double_eq_tol(info.kinetic_energy, T, 1e-9 * (1 + T));
    }
    unload();
  }
}
END_TEST

START_TEST(attraction_pulls_tool_toward_goal)
{
  load_file("theta4.json");
  make_ctl(0);
  firas_control_task_t t = task_of(60, 0, 0);
  double q[N], qd[N], zero[N] = {0}, tau[N], g[N], x[3], J[3 * N];
  const int n = sc.num_joints;
  for (unsigned s = 1; s <= 20; s++) {
    sample_q(q, qd, s);
    ck_assert_int_eq(firas_control_step(ctl, &t, q, zero, tau, NULL), FIRAS_OK);
    firas_fk(model, data, q);
    firas_tool(model, data, x, J);
    firas_gravity_torque(model, data, g);
    double d0 = 0, dot = 0, ta[N];
    for (int r = 0; r < 3; r++)
      d0 += (x[r] - t.goal[r]) * (x[r] - t.goal[r]);
    /* tau_a . J'(x_F - x) > 0: along the joint-space direction that moves
     * the tool toward the goal */
    for (int j = 0; j < n; j++) {
      ta[j] = tau[j] - g[j];
      double dj = 0;
      for (int r = 0; r < 3; r++)
        dj += J[r * n + j] * (t.goal[r] - x[r]);
      dot += ta[j] * dj;
    }
    ck_assert(dot > 0);
    /* a small virtual displacement along tau_a brings the tool closer */
    double q2[N], x2[3], d1 = 0;
    for (int j = 0; j < n; j++)
      q2[j] = q[j] + 1e-5 * ta[j];
    firas_fk(model, data, q2);
    firas_tool(model, data, x2, NULL);
    for (int r = 0; r < 3; r++)
      d1 += (x2[r] - t.goal[r]) * (x2[r] - t.goal[r]);
    ck_assert_msg(d1 < d0, "seed %u: %g !< %g", s, d1, d0);
  }
  unload();
}
END_TEST

START_TEST(output_clamped_and_counted)
{
  load_file("theta4.json");
  firas_control_t *free_ctl;
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  for (int j = 0; j < N; j++)
    o.effort[j] = INFINITY;
  o.log = NULL;
  ck_assert_int_eq(firas_control_create(model, &o, &free_ctl), FIRAS_OK);
  make_ctl(1);
  firas_control_task_t t = task_of(3000, 0, 0);
  t.goal[0] = -0.6;
  double q[N], qd[N], tau[N], raw[N];
  firas_control_info_t info;
  int total = 0;
  for (unsigned s = 1; s <= 20; s++) {
    sample_q(q, qd, s);
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    ck_assert_int_eq(firas_control_step(free_ctl, &t, q, qd, raw, NULL), FIRAS_OK);
    /* Saturation keeps the direction: tau = g + k (raw - g) with the
     * largest k <= 1 that puts every joint within its effort. */
    double g[N];
    firas_fk(model, data, q);
    firas_gravity_torque(model, data, g);
    int sat = 0, at_limit = 0;
    double k = -1;
    for (int j = 0; j < sc.num_joints; j++) {
      const double e = sc.joints[j].effort;
      ck_assert(fabs(tau[j]) <= e * (1 + 1e-12));
      sat += fabs(raw[j]) > e;
      at_limit += fabs(fabs(tau[j]) - e) <= 1e-9 * e;
      if (fabs(raw[j] - g[j]) > 1e-9) {
        const double kj = (tau[j] - g[j]) / (raw[j] - g[j]);
        if (k < 0)
          k = kj;
        ck_assert_double_eq_tol(kj, k, 1e-9); /* one factor for all joints */
      }
    }
    ck_assert_int_eq(info.num_saturated, sat);
    if (sat) {
      ck_assert(k >= 0 && k < 1);
      ck_assert_int_ge(at_limit, 1); /* the largest factor: some joint at its limit */
    } else {
      ck_assert(k < 0 || fabs(k - 1) < 1e-12);
    }
    total += sat;
  }
  ck_assert(total > 0); /* the case was exercised */
  firas_control_destroy(free_ctl);
  unload();
}
END_TEST

START_TEST(bad_input_rejected)
{
  load_file("theta4.json");
  make_ctl(1);
  firas_control_task_t t = task_of(60, 2, 30);
  double q[N], qd[N], tau[N];
  sample_q(q, qd, 3);
  for (int j = 0; j < N; j++)
    tau[j] = 12345;
  q[2] = NAN;
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_ERR_NONFINITE);
  sample_q(q, qd, 3);
  qd[1] = INFINITY;
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_ERR_NONFINITE);
  sample_q(q, qd, 3);
  t.goal[1] = NAN;
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_ERR_NONFINITE);
  t = task_of(60, 2, 30);
  t.xi2 = INFINITY;
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_ERR_NONFINITE);
  t = task_of(60, 2, 30);
  t.kp[0] = -1;
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_ERR_INVALID_ARG);
  t = task_of(60, -2, 30);
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_ERR_INVALID_ARG);
  for (int j = 0; j < N; j++)
    ck_assert_double_eq(tau[j], 12345); /* untouched on error */
  t = task_of(60, 2, 30);
  ck_assert_int_eq(firas_control_step(NULL, &t, q, qd, tau, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_step(ctl, NULL, q, qd, tau, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_step(ctl, &t, NULL, qd, tau, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, NULL, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_OK);

  /* create's argument checks */
  firas_control_t *c2 = (firas_control_t *)&t;
  firas_control_options_t o = firas_control_options_default();
  ck_assert_int_eq(firas_control_create(NULL, &o, &c2), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(c2);
  ck_assert_int_eq(firas_control_create(model, &o, NULL), FIRAS_ERR_INVALID_ARG);
  o.dt_s = 0;
  ck_assert_int_eq(firas_control_create(model, &o, &c2), FIRAS_ERR_INVALID_ARG);
  o = firas_control_options_default();
  o.damping_margin = 2.5;
  ck_assert_int_eq(firas_control_create(model, &o, &c2), FIRAS_ERR_INVALID_ARG);
  o = firas_control_options_default();
  o.effort[1] = NAN;
  ck_assert_int_eq(firas_control_create(model, &o, &c2), FIRAS_ERR_INVALID_ARG);
  o.effort[1] = 0;
  ck_assert_int_eq(firas_control_create(model, &o, &c2), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_create(model, NULL, &c2), FIRAS_OK);
  firas_control_destroy(c2);
  firas_control_destroy(NULL);
  unload();
}
END_TEST

/* The joint-space plant of these tests (tests/execution/joint_sim.c). */
static void sim_step(const double *tau, double *q, double *qd, double dt)
{
  ck_assert_int_eq(test_joint_sim_step(model, data, tau, q, qd, dt), 0);
}

static double energy(const firas_control_task_t *t, const double *q,
                     const double *qd)
{
  double T, x[3], va = 0;
  firas_fk(model, data, q);
  firas_kinetic_energy(model, data, qd, &T);
  firas_tool(model, data, x, NULL);
  for (int r = 0; r < 3; r++)
    va += 0.5 * t->kp[r] * (x[r] - t->goal[r]) * (x[r] - t->goal[r]);
  return T + va;
}

START_TEST(damping_bound_keeps_light_wrist_stable)
{
  static char json[8192];
  chain_json(3, 1, json, sizeof json);
  load_json(json);
  make_ctl(0);
  const int n = sc.num_joints;
  const double dt = sc.sim.dt_s;
  firas_control_task_t t = task_of(0, 2.0, 30.0); /* ordinary gains */
  double q0[N], q[N], qd[N], tau[N], M[N * N];
  for (int j = 0; j < n; j++) {
    q0[j] = sc.q0[j];
    qd[j] = 1.0;
  }
  /* the wrist really is too light for xi1 at dt */
  firas_fk(model, data, q0);
  firas_mass_matrix(model, data, M);
  const double m_w = M[(n - 1) * n + (n - 1)];
  ck_assert_msg(t.xi1 * dt / m_w > 2, "wrist inertia %g not light enough", m_w);

  /* unbounded (the hand law): diverges within 50 ticks */
  memcpy(q, q0, sizeof q);
  const double E0 = energy(&t, q0, qd);
  double E = E0;
  for (int k = 0; k < 50 && isfinite(E) && E < 1e6 * E0; k++) {
    hand_law(&t, q, qd, tau);
    sim_step(tau, q, qd, dt);
    E = energy(&t, q, qd);
  }
  ck_assert_msg(!isfinite(E) || E >= 1e6 * E0, "unbounded run did not diverge: %g", E);

  /* bounded: energy never increases and decays */
  for (int j = 0; j < n; j++)
    qd[j] = 1.0;
  memcpy(q, q0, sizeof q);
  firas_control_info_t info;
  double Eprev = E0, smin = 1;
  for (int k = 0; k < 2000; k++) {
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    smin = fmin(smin, info.damping_scale_min);
    if (k == 0) {
      ck_assert_int_eq(info.damping_bounded, 1);
      ck_assert_int_eq(info.damping_joint, n - 1);
      ck_assert(info.damping_scale_min < 1);
      printf("light wrist: inertia %.3g kg.m^2, xi1 dt / m = %.0f, damping "
             "scale %.4g on joint %d\n",
             m_w, t.xi1 * dt / m_w, info.damping_scale_min, info.damping_joint);
    }
    sim_step(tau, q, qd, dt);
    E = energy(&t, q, qd);
    ck_assert_msg(E <= Eprev * (1 + 1e-6) + 1e-12, "tick %d: energy %g > %g", k,
                  E, Eprev);
    Eprev = E;
  }
  ck_assert_int_eq(info.damping_bounded, 1); /* sticky */
  ck_assert_msg(E < 1e-3 * E0, "energy %g did not decay from %g", E, E0);
  printf("light wrist: energy %.3g J -> %.3g J in 2 s, min scale %.4g\n", E0, E,
         smin);
  unload();
}
END_TEST

/* For any chain up to 12 joints and any gains, the applied damping D' is
 * symmetric PSD, each joint within dt D'_jj (M^-1)_jj <= alpha and
 * dt lambda_max(M^-1 D') <= alpha; with modest gains it is D itself. */
START_TEST(damping_bound_any_chain)
{
  static char json[16384];
  const int n = _i;
  chain_json(n, n >= 3 && n % 2, json, sizeof json);
  load_json(json);
  make_ctl(0);
  const double dt = sc.sim.dt_s, alpha = firas_control_options_default().damping_margin;
  const double gains[][2] = {{0, 0}, {2, 30}, {50, 500}, {1e4, 1e5}, {0, 1e6}};
  for (unsigned s = 1; s <= 3; s++)
    for (size_t gi = 0; gi < sizeof gains / sizeof gains[0]; gi++) {
      double q[N], qd[N], Dp[N * N], M[N * N], L[N * N], A[N * N], B[N * N];
      sample_q(q, qd, s);
      firas_control_task_t t = task_of(60, gains[gi][0], gains[gi][1]);
      firas_control_info_t info;
      applied_damping(&t, q, Dp, &info);
      firas_fk(model, data, q);
      firas_mass_matrix(model, data, M);
      ck_assert_int_eq(test_cholesky(M, n, L), 0);
      double scale = 0;
      for (int i = 0; i < n * n; i++)
        scale = fmax(scale, fabs(Dp[i]));
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
          ck_assert_double_eq_tol(Dp[i * n + j], Dp[j * n + i], 1e-9 * (1 + scale));
      /* A = L^-1 D' L^-T: columns of D' solved, then rows */
      for (int j = 0; j < n; j++) {
        double col[N], y[N];
        for (int i = 0; i < n; i++)
          col[i] = Dp[i * n + j];
        for (int i = 0; i < n; i++) { /* forward: y = L^-1 col */
          double v = col[i];
          for (int k = 0; k < i; k++)
            v -= L[i * n + k] * y[k];
          y[i] = v / L[i * n + i];
        }
        for (int i = 0; i < n; i++)
          B[i * n + j] = y[i];
      }
      for (int i = 0; i < n; i++) { /* A = L^-1 B' (B' = D' L^-T... symmetric) */
        double y[N];
        for (int r = 0; r < n; r++) {
          double v = B[i * n + r];
          for (int k = 0; k < r; k++)
            v -= L[r * n + k] * y[k];
          y[r] = v / L[r * n + r];
        }
        for (int r = 0; r < n; r++)
          A[r * n + i] = y[r];
      }
      for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
          A[i * n + j] = A[j * n + i] = 0.5 * (A[i * n + j] + A[j * n + i]);
      double lam = test_sym_max_eig(A, n);
      ck_assert_msg(dt * lam <= alpha * (1 + 1e-6),
                    "n %d gains %g/%g: dt lambda_max %g > %g", n, gains[gi][0],
                    gains[gi][1], dt * lam, alpha);
      for (int j = 0; j < n; j++) {
        double e[N] = {0}, minv[N];
        e[j] = 1;
        test_chol_solve(L, n, e, minv);
        ck_assert(Dp[j * n + j] >= -1e-12);
        ck_assert(dt * Dp[j * n + j] * minv[j] <= alpha * (1 + 1e-6));
      }
      if (gi == 1 && info.damping_scale_min == 1.0) {
        /* not bounded: exactly the hand law */
        double tau[N], ref[N];
        ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, NULL), FIRAS_OK);
        hand_law(&t, q, qd, ref);
        for (int j = 0; j < n; j++)
          ck_assert_double_eq_tol(tau[j], ref[j], tol_of(ref, n));
      }
      if (gi >= 3)
        ck_assert(info.damping_scale_min < 1 && info.damping_bounded);
    }
  unload();
}
END_TEST

/* Stiffness guard: an absurd kp is scaled down so dt^2 omega^2 <= beta;
 * ordinary kp is untouched (checked in law_matches_hand_computation). */
START_TEST(stiffness_guard_only_for_absurd_gains)
{
  load_file("theta4.json");
  make_ctl(0);
  double q[N], qd[N], tau[N];
  firas_control_info_t info;
  sample_q(q, qd, 5);
  firas_control_task_t t = task_of(5000, 2, 30);
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
  ck_assert_double_eq(info.stiffness_scale, 1.0);
  t = task_of(1e9, 2, 30);
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
  ck_assert(info.stiffness_scale < 1.0);
  ck_assert_int_eq(info.stiffness_bounded, 1);
  unload();
}
END_TEST

/* Energy (kinetic + V_a) never increases along a simulated run of theta4
 * toward its goal, and the tool gets there. */
START_TEST(lyapunov_along_a_run)
{
  load_file("theta4.json");
  make_ctl(1);
  const int n = sc.num_joints;
  firas_control_task_t t;
  memset(&t, 0, sizeof t);
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  double q[N], qd[N] = {0}, tau[N];
  memcpy(q, sc.q0, sizeof q);
  firas_control_info_t info;
  double Eprev = energy(&t, q, qd), E0 = Eprev, worst = 0;
  for (int k = 0; k < 6000; k++) {
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    ck_assert_int_eq(info.num_saturated, 0);
    sim_step(tau, q, qd, sc.sim.dt_s);
    double E = energy(&t, q, qd);
    worst = fmax(worst, (E - Eprev) / E0);
    Eprev = E;
  }
  printf("theta4 run: V %.3g J -> %.3g J, worst step increase %.2g of V0, "
         "distance %.3g m\n", E0, Eprev, worst, info.distance);
  ck_assert_msg(worst < 1e-4, "energy rose by %g of V0 in one tick", worst);
  ck_assert(info.distance < sc.plan[0].tolerance);
  (void)n;
  unload();
}
END_TEST

START_TEST(no_allocation_per_tick)
{
  static char json[16384];
  chain_json(12, 1, json, sizeof json);
  for (int which = 0; which < 2; which++) {
    if (which == 0)
      load_file("theta4.json");
    else
      load_json(json);
    make_ctl(1);
    firas_control_task_t t = task_of(60, 200, 3000); /* bounds: both paths */
    double q[N], qd[N], tau[N];
    firas_control_info_t info;
    sample_q(q, qd, 7);
    const long allocs0 = alloc_counter;
    for (int k = 0; k < 200; k++) {
      q[0] += 1e-3;
      firas_control_step(ctl, &t, q, qd, tau, &info);
    }
    const long allocs = alloc_counter - allocs0;
    ck_assert_int_eq(allocs, 0);
    ck_assert(info.damping_bounded);
    unload();
  }
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"control", "law", 120, NULL, NULL,
     {FIRAS_TEST(gravity_term_alone), FIRAS_TEST(law_matches_hand_computation),
      FIRAS_TEST(attraction_pulls_tool_toward_goal),
      FIRAS_TEST(output_clamped_and_counted), FIRAS_TEST(bad_input_rejected),
      FIRAS_TEST(damping_bound_keeps_light_wrist_stable),
      FIRAS_TEST_LOOP(damping_bound_any_chain, 1, 13),
      FIRAS_TEST(stiffness_guard_only_for_absurd_gains),
      FIRAS_TEST(lyapunov_along_a_run), FIRAS_TEST(no_allocation_per_tick)}},
    {NULL}};
