#include "joint_sim.h"

#include <math.h>
#include <string.h>

#define N FIRAS_MAX_JOINTS

int test_cholesky(const double *A, int n, double *L)
{
  memset(L, 0, sizeof(double) * n * n);
  for (int i = 0; i < n; i++)
    for (int j = 0; j <= i; j++) {
      double s = A[i * n + j];
      for (int k = 0; k < j; k++)
        s -= L[i * n + k] * L[j * n + k];
      if (i == j) {
        if (s <= 0)
          return -1;
        L[i * n + i] = sqrt(s);
      } else {
        L[i * n + j] = s / L[j * n + j];
      }
    }
  return 0;
}

void test_chol_solve(const double *L, int n, const double *b, double *x)
{
  double y[N];
  for (int i = 0; i < n; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++)
      s -= L[i * n + k] * y[k];
    y[i] = s / L[i * n + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = y[i];
    for (int k = i + 1; k < n; k++)
      s -= L[k * n + i] * x[k];
    x[i] = s / L[i * n + i];
  }
}

int test_joint_sim_step(const firas_model_t *model, firas_data_t *data,
                        const double *tau, double *q, double *qd, double dt)
{
  const int n = firas_model_num_joints(model);
  double M[N * N], Mp[N * N], Mm[N * N], L[N * N], g[N], c[N] = {0}, rhs[N] = {0},
      acc[N];
  const double h = 1e-6;
  for (int k = 0; k < n; k++) {
    double qk = q[k];
    q[k] = qk + h;
    firas_fk(model, data, q);
    firas_mass_matrix(model, data, Mp);
    q[k] = qk - h;
    firas_fk(model, data, q);
    firas_mass_matrix(model, data, Mm);
    q[k] = qk;
    double quad = 0;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        double dM = (Mp[i * n + j] - Mm[i * n + j]) / (2 * h);
        c[i] += dM * qd[k] * qd[j];
        quad += qd[i] * dM * qd[j];
      }
    c[k] -= 0.5 * quad;
  }
  firas_fk(model, data, q);
  firas_mass_matrix(model, data, M);
  firas_gravity_torque(model, data, g);
  for (int i = 0; i < n; i++)
    rhs[i] = tau[i] - g[i] - c[i];
  if (test_cholesky(M, n, L))
    return -1;
  test_chol_solve(L, n, rhs, acc);
  for (int i = 0; i < n; i++) {
    qd[i] += dt * acc[i];
    q[i] += dt * qd[i];
  }
  return 0;
}

/* Largest eigenvalue of a symmetric matrix, cyclic Jacobi. */
double test_sym_max_eig(double *A, int n)
{
  for (int sweep = 0; sweep < 100; sweep++) {
    double off = 0;
    for (int p = 0; p < n; p++)
      for (int q = p + 1; q < n; q++)
        off += A[p * n + q] * A[p * n + q];
    if (off < 1e-30)
      break;
    for (int p = 0; p < n; p++)
      for (int q = p + 1; q < n; q++) {
        double apq = A[p * n + q];
        if (fabs(apq) < 1e-300)
          continue;
        double theta = (A[q * n + q] - A[p * n + p]) / (2 * apq);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < n; k++) {
          double akp = A[k * n + p], akq = A[k * n + q];
          A[k * n + p] = c * akp - s * akq;
          A[k * n + q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; k++) {
          double apk = A[p * n + k], aqk = A[q * n + k];
          A[p * n + k] = c * apk - s * aqk;
          A[q * n + k] = s * apk + c * aqk;
        }
      }
  }
  double m = -INFINITY;
  for (int i = 0; i < n; i++)
    m = fmax(m, A[i * n + i]);
  return m;
}
