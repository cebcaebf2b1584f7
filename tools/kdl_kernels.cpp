// KDL's solvers on a scenario's arm, for C callers (firas/kdl_kernels.h).
#include "firas/kdl_kernels.h"

#include <new>
#include <vector>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "firas/kdl_chain.hpp"

struct firas_kdl {
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::ChainDynParam dyn;
  KDL::JntArray q, g;
  std::vector<KDL::Frame> frames;
  KDL::Jacobian J;
  KDL::JntSpaceInertiaMatrix M;
  int n;

  firas_kdl(const firas_scenario_t &sc)
      : chain(firas::kdl_chain(sc)), fk(chain), jac(chain),
        dyn(chain, KDL::Vector(sc.gravity[0], sc.gravity[1], sc.gravity[2])),
        q(sc.num_joints), g(sc.num_joints), frames(chain.getNrOfSegments()),
        J(sc.num_joints), M(sc.num_joints), n(sc.num_joints)
  {
  }

  void set_q(const double *qa)
  {
    for (int i = 0; i < n; i++)
      q(i) = qa[i];
  }
};

namespace {
firas_status_t kdl_status(int e) { return e >= 0 ? FIRAS_OK : FIRAS_ERR_SIZE; }
} // namespace

extern "C" firas_status_t firas_kdl_create(const firas_scenario_t *sc, firas_kdl_t **out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  *out = nullptr;
  if (!sc)
    return FIRAS_ERR_INVALID_ARG;
  if (sc->num_joints < 1 || sc->num_joints > FIRAS_MAX_JOINTS)
    return FIRAS_ERR_SIZE;
  try {
    *out = new firas_kdl(*sc);
  } catch (const std::bad_alloc &) {
    return FIRAS_ERR_NOMEM;
  }
  return FIRAS_OK;
}

extern "C" void firas_kdl_destroy(firas_kdl_t *kdl) { delete kdl; }

extern "C" firas_status_t firas_kdl_fk(firas_kdl_t *kdl, const double *q)
{
  if (!kdl || !q)
    return FIRAS_ERR_INVALID_ARG;
  kdl->set_q(q);
  return kdl_status(kdl->fk.JntToCart(kdl->q, kdl->frames));
}

extern "C" firas_status_t firas_kdl_tool_jacobian(firas_kdl_t *kdl, const double *q)
{
  if (!kdl || !q)
    return FIRAS_ERR_INVALID_ARG;
  kdl->set_q(q);
  return kdl_status(kdl->jac.JntToJac(kdl->q, kdl->J));
}

extern "C" firas_status_t firas_kdl_link_jacobians(firas_kdl_t *kdl, const double *q)
{
  if (!kdl || !q)
    return FIRAS_ERR_INVALID_ARG;
  kdl->set_q(q);
  for (int i = 0; i < kdl->n; i++) {
    int e = kdl->jac.JntToJac(kdl->q, kdl->J, firas::kdl_link_segment(i));
    if (e < 0)
      return kdl_status(e);
  }
  return FIRAS_OK;
}

extern "C" firas_status_t firas_kdl_gravity(firas_kdl_t *kdl, const double *q, double *tau)
{
  if (!kdl || !q || !tau)
    return FIRAS_ERR_INVALID_ARG;
  kdl->set_q(q);
  int e = kdl->dyn.JntToGravity(kdl->q, kdl->g);
  Eigen::Map<Eigen::VectorXd>(tau, kdl->n) = kdl->g.data;
  return kdl_status(e);
}

extern "C" firas_status_t firas_kdl_mass(firas_kdl_t *kdl, const double *q, double *M)
{
  if (!kdl || !q || !M)
    return FIRAS_ERR_INVALID_ARG;
  kdl->set_q(q);
  const firas_status_t st = kdl_status(kdl->dyn.JntToMass(kdl->q, kdl->M));
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(M, kdl->n, kdl->n) = kdl->M.data;
  return st;
}
