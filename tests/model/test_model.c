/* model/: Jacobians, gravity, mass matrix and energy checked against finite
 * differences and independent formulas, on every shipped arm and on a
 * generated 12-joint chain mixing revolute and prismatic joints. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "model_fixtures.h"

#define N FIRAS_MAX_JOINTS

static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;

static void load(int which)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(fixture_scenario(which, &sc, err, sizeof err) == FIRAS_OK, "%s",
                err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  srand48(1234 + which);
}

static void unload(void)
{
  firas_data_destroy(data);
  firas_model_destroy(model);
  data = NULL;
  model = NULL;
}

static void random_q(double *q)
{
  for (int i = 0; i < sc.num_joints; i++) {
    const firas_joint_spec_t *j = &sc.joints[i];
    q[i] = j->lower + (j->upper - j->lower) * (0.05 + 0.9 * drand48());
  }
}

/* Position of a point of `link` at configuration q. */
static void point_at(const double *q, int link, const double pl[3], double pw[3])
{
  firas_fk(model, data, q);
  firas_point_position(model, data, link, pl, pw);
}

START_TEST(jacobian_matches_finite_differences)
{
  load(_i);
  const int n = sc.num_joints;
  for (int trial = 0; trial < 20; trial++) {
    double q[N], J[3 * N], pl[3];
    random_q(q);
    int link = (int)(drand48() * n);
    for (int k = 0; k < 3; k++)
      pl[k] = drand48() - 0.5;
    firas_fk(model, data, q);
    ck_assert_int_eq(firas_point_jacobian(model, data, link, pl, J), FIRAS_OK);
    const double h = 1e-6;
    for (int j = 0; j < n; j++) {
      double qp[N], qm[N], pp[3], pm[3];
      memcpy(qp, q, sizeof q);
      memcpy(qm, q, sizeof q);
      qp[j] += h;
      qm[j] -= h;
      point_at(qp, link, pl, pp);
      point_at(qm, link, pl, pm);
      for (int r = 0; r < 3; r++)
        ck_assert_double_eq_tol(J[r * n + j], (pp[r] - pm[r]) / (2 * h), 1e-7);
    }
  }
  unload();
}
END_TEST

START_TEST(angular_jacobian_matches_finite_differences)
{
  load(_i);
  const int n = sc.num_joints;
  for (int trial = 0; trial < 10; trial++) {
    double q[N], Jw[3 * N];
    random_q(q);
    int link = (int)(drand48() * n);
    firas_fk(model, data, q);
    ck_assert_int_eq(firas_link_angular_jacobian(model, data, link, Jw), FIRAS_OK);
    const double h = 1e-6;
    for (int j = 0; j < n; j++) {
      double qp[N], qm[N], Rp[9], Rm[9], dR[9], R[9];
      memcpy(qp, q, sizeof q);
      memcpy(qm, q, sizeof q);
      qp[j] += h;
      qm[j] -= h;
      firas_fk(model, data, q);
      firas_link_pose(model, data, link, R, NULL);
      firas_fk(model, data, qp);
      firas_link_pose(model, data, link, Rp, NULL);
      firas_fk(model, data, qm);
      firas_link_pose(model, data, link, Rm, NULL);
      for (int k = 0; k < 9; k++)
        dR[k] = (Rp[k] - Rm[k]) / (2 * h);
      /* skew(w) = dR R^T */
      double S[9] = {0};
      for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
          for (int k = 0; k < 3; k++)
            S[3 * r + c] += dR[3 * r + k] * R[3 * c + k];
      ck_assert_double_eq_tol(Jw[0 * n + j], S[7], 1e-7);
      ck_assert_double_eq_tol(Jw[1 * n + j], S[2], 1e-7);
      ck_assert_double_eq_tol(Jw[2 * n + j], S[3], 1e-7);
    }
  }
  unload();
}
END_TEST

START_TEST(tool_is_the_last_links_tool_point)
{
  load(_i);
  const int n = sc.num_joints;
  double q[N], x[3], J[3 * N], p[3], Jp[3 * N];
  random_q(q);
  firas_fk(model, data, q);
  ck_assert_int_eq(firas_tool(model, data, x, J), FIRAS_OK);
  firas_point_position(model, data, n - 1, sc.tool, p);
  firas_point_jacobian(model, data, n - 1, sc.tool, Jp);
  for (int k = 0; k < 3; k++)
    ck_assert_double_eq_tol(x[k], p[k], 1e-15);
  for (int k = 0; k < 3 * n; k++)
    ck_assert_double_eq_tol(J[k], Jp[k], 1e-15);
  unload();
}
END_TEST

START_TEST(gravity_torque_is_gradient_of_potential)
{
  load(_i);
  const int n = sc.num_joints;
  for (int trial = 0; trial < 20; trial++) {
    double q[N], g[N];
    random_q(q);
    firas_fk(model, data, q);
    ck_assert_int_eq(firas_gravity_torque(model, data, g), FIRAS_OK);
    const double h = 1e-6;
    for (int j = 0; j < n; j++) {
      double qp[N], qm[N], up, um;
      memcpy(qp, q, sizeof q);
      memcpy(qm, q, sizeof q);
      qp[j] += h;
      qm[j] -= h;
      firas_fk(model, data, qp);
      firas_potential_energy(model, data, &up);
      firas_fk(model, data, qm);
      firas_potential_energy(model, data, &um);
      /* F_g cancels gravity: it is +dU_g/dq. */
      ck_assert_double_eq_tol(g[j], (up - um) / (2 * h), 1e-5);
    }
  }
  unload();
}
END_TEST

/* Cholesky of a row-major n x n matrix; 0 if not positive definite. */
static int cholesky_ok(const double *M, int n)
{
  double L[N * N] = {0};
  for (int i = 0; i < n; i++)
    for (int j = 0; j <= i; j++) {
      double s = M[i * n + j];
      for (int k = 0; k < j; k++)
        s -= L[i * n + k] * L[j * n + k];
      if (i == j) {
        if (s <= 0)
          return 0;
        L[i * n + i] = sqrt(s);
      } else {
        L[i * n + j] = s / L[j * n + j];
      }
    }
  return 1;
}

START_TEST(mass_matrix_symmetric_positive_definite)
{
  load(_i);
  const int n = sc.num_joints;
  for (int trial = 0; trial < 20; trial++) {
    double q[N], M[N * N];
    random_q(q);
    firas_fk(model, data, q);
    ck_assert_int_eq(firas_mass_matrix(model, data, M), FIRAS_OK);
    for (int r = 0; r < n; r++)
      for (int c = 0; c < n; c++)
        ck_assert_double_eq(M[r * n + c], M[c * n + r]);
    ck_assert(cholesky_ok(M, n));
  }
  unload();
}
END_TEST

/* Kinetic energy from the links' motion, by finite differences of the
 * kinematics alone: sum 1/2 m |v_c|^2 + 1/2 w' (R I R') w. */
static double kinetic_energy_fd(const double *q, const double *qd)
{
  const int n = sc.num_joints;
  const double h = 1e-6;
  double qp[N], qm[N];
  for (int j = 0; j < n; j++) {
    qp[j] = q[j] + h * qd[j];
    qm[j] = q[j] - h * qd[j];
  }
  double T = 0;
  for (int i = 0; i < n; i++) {
    const firas_joint_spec_t *js = &sc.joints[i];
    double cp[3], cm[3], R[9], Rp[9], Rm[9];
    point_at(qp, i, js->com, cp);
    firas_link_pose(model, data, i, Rp, NULL);
    point_at(qm, i, js->com, cm);
    firas_link_pose(model, data, i, Rm, NULL);
    firas_fk(model, data, q);
    firas_link_pose(model, data, i, R, NULL);
    double v2 = 0, S[9] = {0};
    for (int k = 0; k < 3; k++) {
      double v = (cp[k] - cm[k]) / (2 * h);
      v2 += v * v;
    }
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++)
        for (int k = 0; k < 3; k++)
          S[3 * r + c] += (Rp[3 * r + k] - Rm[3 * r + k]) / (2 * h) * R[3 * c + k];
    /* body-frame angular velocity w_b = R' w */
    double w[3] = {S[7], S[2], S[3]}, wb[3] = {0};
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < 3; k++)
        wb[r] += R[3 * k + r] * w[k];
    const double *I = js->inertia;
    double Ib[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]};
    double rot = 0;
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++)
        rot += wb[r] * Ib[3 * r + c] * wb[c];
    T += 0.5 * js->mass * v2 + 0.5 * rot;
  }
  return T;
}

START_TEST(kinetic_energy_matches_link_motion)
{
  load(_i);
  const int n = sc.num_joints;
  for (int trial = 0; trial < 20; trial++) {
    double q[N], qd[N], T;
    random_q(q);
    for (int j = 0; j < n; j++)
      qd[j] = 2 * drand48() - 1;
    firas_fk(model, data, q);
    ck_assert_int_eq(firas_kinetic_energy(model, data, qd, &T), FIRAS_OK);
    double Tfd = kinetic_energy_fd(q, qd);
    ck_assert_double_eq_tol(T, Tfd, 1e-6 * (1 + fabs(Tfd)));
    ck_assert(T > 0);
  }
  unload();
}
END_TEST

START_TEST(api_boundary_checks)
{
  load(0);
  double x[3], R[9], p[3];
  ck_assert_int_eq(firas_link_pose(model, data, -1, R, p), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_link_pose(model, data, sc.num_joints, R, p),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_tool(NULL, data, x, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_fk(model, data, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_model_create(NULL, &model), FIRAS_ERR_INVALID_ARG);
  firas_model_destroy(NULL);
  firas_data_destroy(NULL);
  unload();
}
END_TEST

/* The per-tick functions must not allocate: the test binary is linked with
 * --wrap=malloc/calloc/realloc, so every allocation from our code counts. */
extern long alloc_counter;

START_TEST(per_tick_functions_do_not_allocate)
{
  load(_i);
  const int n = sc.num_joints;
  double q[N], qd[N], g[N], M[N * N], J[3 * N], x[3], T, U;
  random_q(q);
  for (int j = 0; j < n; j++)
    qd[j] = 0.1;
  long before = alloc_counter;
  for (int k = 0; k < 10; k++) {
    firas_fk(model, data, q);
    firas_tool(model, data, x, J);
    firas_point_jacobian(model, data, 0, sc.joints[0].com, J);
    firas_link_angular_jacobian(model, data, n - 1, J);
    firas_gravity_torque(model, data, g);
    firas_mass_matrix(model, data, M);
    firas_kinetic_energy(model, data, qd, &T);
    firas_potential_energy(model, data, &U);
  }
  ck_assert_int_eq(alloc_counter - before, 0);
  unload();
}
END_TEST

/* firas_rpy_to_matrix against the closed form of R = Rz(y) Ry(p) Rx(r)
 * (the formula the plant used to carry): the same rotation to a few ulps
 * (measured: 1.2e-15 at worst; they round differently, Eigen composes
 * through a quaternion), exactly the identity at rpy = 0, and a rotation
 * (orthonormal, det +1). */
START_TEST(rpy_is_urdf_fixed_axis_rotation)
{
  double R[9], I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ck_assert_int_eq(firas_rpy_to_matrix((double[3]){0, 0, 0}, R), FIRAS_OK);
  ck_assert_mem_eq(R, I, sizeof R);
  ck_assert_int_eq(firas_rpy_to_matrix(NULL, R), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_rpy_to_matrix(I, NULL), FIRAS_ERR_INVALID_ARG);
  srand48(7);
  double worst = 0;
  for (int k = 0; k < 10000; k++) {
    double a[3];
    for (int i = 0; i < 3; i++)
      a[i] = k < 27 ? (k / (int)pow(3, i) % 3 - 1) * M_PI / 2
                    : (2 * drand48() - 1) * M_PI;
    double cr = cos(a[0]), sr = sin(a[0]), cp = cos(a[1]), sp = sin(a[1]),
           cy = cos(a[2]), sy = sin(a[2]);
    double F[9] = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                   sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                   -sp,     cp * sr,                cp * cr};
    ck_assert_int_eq(firas_rpy_to_matrix(a, R), FIRAS_OK);
    for (int i = 0; i < 9; i++)
      worst = fmax(worst, fabs(R[i] - F[i]));
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double d = 0;
        for (int l = 0; l < 3; l++)
          d += R[3 * i + l] * R[3 * j + l];
        ck_assert_double_eq_tol(d, (double)(i == j), 1e-14);
      }
    double det = R[0] * (R[4] * R[8] - R[5] * R[7]) -
                 R[1] * (R[3] * R[8] - R[5] * R[6]) +
                 R[2] * (R[3] * R[7] - R[4] * R[6]);
    ck_assert_double_eq_tol(det, 1, 1e-14);
  }
  ck_assert_msg(worst < 4e-15, "worst difference %g", worst);
  fprintf(stderr, "rpy: worst difference from the closed form %g\n", worst);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"model", "kinematics_dynamics", 0, NULL, NULL,
     {FIRAS_TEST_LOOP(jacobian_matches_finite_differences, 0, FIXTURE_COUNT), FIRAS_TEST_LOOP(angular_jacobian_matches_finite_differences, 0, FIXTURE_COUNT), FIRAS_TEST_LOOP(tool_is_the_last_links_tool_point, 0, FIXTURE_COUNT), FIRAS_TEST_LOOP(gravity_torque_is_gradient_of_potential, 0, FIXTURE_COUNT), FIRAS_TEST_LOOP(mass_matrix_symmetric_positive_definite, 0, FIXTURE_COUNT), FIRAS_TEST_LOOP(kinetic_energy_matches_link_motion, 0, FIXTURE_COUNT), FIRAS_TEST_LOOP(per_tick_functions_do_not_allocate, 0, FIXTURE_COUNT),
      FIRAS_TEST(api_boundary_checks), FIRAS_TEST(rpy_is_urdf_fixed_axis_rotation)}},
    {NULL}};
