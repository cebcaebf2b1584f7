/**
 * @file kdl_kernels.h
 * @brief Orocos KDL's solvers on a scenario's arm, callable from C: the
 *        reference firas-bench times model/'s kernels against. The chain
 *        is firas::kdl_chain() (kdl_chain.hpp), the one tests/model checks
 *        model/ against.
 *
 * Each kernel starts from the joint values q (n values, rad or m) and does
 * everything KDL needs for its result (KDL has no separate forward
 * kinematics step: every solver runs its own recursion). Results stay in
 * the workspace; only create allocates.
 */
#ifndef FIRAS_KDL_KERNELS_H
#define FIRAS_KDL_KERNELS_H

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct firas_kdl firas_kdl_t;

/**
 * Builds the chain of sc's arm and KDL's solvers for it (sc is read only
 * during the call). Allocates; *out is owned by the caller
 * (firas_kdl_destroy), NULL on error.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer); FIRAS_ERR_SIZE
 *         (num_joints not in 1..FIRAS_MAX_JOINTS); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_kdl_create(const firas_scenario_t *sc, firas_kdl_t **out);
/** NULL is a no-op. */
void firas_kdl_destroy(firas_kdl_t *kdl);

/*
 * The kernels. Each returns FIRAS_OK, FIRAS_ERR_INVALID_ARG (NULL
 * pointer) or FIRAS_ERR_SIZE (a KDL solver returned an error); none
 * allocates.
 */

/** Every segment's frame in the world (ChainFkSolverPos_recursive,
 *  the std::vector form: one recursion). */
firas_status_t firas_kdl_fk(firas_kdl_t *kdl, const double *q);
/** The tool point's 6 x n Jacobian (ChainJntToJacSolver, whole chain). */
firas_status_t firas_kdl_tool_jacobian(firas_kdl_t *kdl, const double *q);
/** Every link frame's 6 x n Jacobian (ChainJntToJacSolver once per link:
 *  KDL's API has no all-links form). */
firas_status_t firas_kdl_link_jacobians(firas_kdl_t *kdl, const double *q);
/** Gravity torques into tau (n values, N.m or N; ChainDynParam). */
firas_status_t firas_kdl_gravity(firas_kdl_t *kdl, const double *q, double *tau);
/** The joint-space mass matrix into M (n x n row-major; ChainDynParam). */
firas_status_t firas_kdl_mass(firas_kdl_t *kdl, const double *q, double *M);

#ifdef __cplusplus
}
#endif
#endif
