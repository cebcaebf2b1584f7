/* Helpers shared by the control-law tests: small dense Cholesky (independent
 * of Eigen) and a joint-space rigid-body simulator built on the model. */
#ifndef FIRAS_TESTS_JOINT_SIM_H
#define FIRAS_TESTS_JOINT_SIM_H

#include "firas/model.h"

/** L L' = A (n x n, row-major); 0, or -1 if A is not positive definite. */
int test_cholesky(const double *A, int n, double *L);

/** x = A^-1 b with A = L L'. */
void test_chol_solve(const double *L, int n, const double *b, double *x);

/** Largest eigenvalue of a symmetric n x n matrix (cyclic Jacobi; A is
 *  overwritten). */
double test_sym_max_eig(double *A, int n);

/**
 * One step of M qdd + c(q, qd) + G = tau with the model's M and G, Coriolis
 * c = Mdot qd - 1/2 d/dq(qd' M qd) by central differences of M;
 * semi-implicit Euler at dt, as a fixed-step plant does. Returns 0, or -1
 * if M is not positive definite.
 */
int test_joint_sim_step(const firas_model_t *model, firas_data_t *data,
                        const double *tau, double *q, double *qd, double dt);

#endif
