// model/ against Orocos KDL, an independent implementation: the same arm
// built as a KDL chain must give the same link frames, tool Jacobian,
// gravity torques and mass matrix. The chain: tools/kdl_chain.cpp (the one
// firas-bench times model/ against).
#include <cstdlib>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "firas/kdl_chain.hpp"

// After the C++ headers: check.h defines macros (fail) that clash with them.
#include "check_main.h"

extern "C" {
#include "firas/model.h"
#include "model_fixtures.h"
}

START_TEST(same_as_kdl)
{
  firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(fixture_scenario(_i, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  firas_model_t *model = nullptr;
  firas_data_t *data = nullptr;
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  const int n = sc.num_joints;
  KDL::Chain chain = firas::kdl_chain(sc);
  ck_assert_int_eq((int)chain.getNrOfJoints(), n);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainDynParam dyn(chain, KDL::Vector(sc.gravity[0], sc.gravity[1], sc.gravity[2]));
  srand48(99 + _i);
  for (int trial = 0; trial < 25; trial++) {
    KDL::JntArray q(n);
    double qa[FIRAS_MAX_JOINTS];
    for (int i = 0; i < n; i++) {
      const firas_joint_spec_t &j = sc.joints[i];
      qa[i] = q(i) = j.lower + (j.upper - j.lower) * drand48();
    }
    firas_fk(model, data, qa);
    for (int i = 0; i < n; i++) {
      KDL::Frame f;
      ck_assert_int_ge(fk.JntToCart(q, f, firas::kdl_link_segment(i)), 0);
      double R[9], p[3];
      firas_link_pose(model, data, i, R, p);
      for (int r = 0; r < 3; r++) {
        ck_assert_double_eq_tol(p[r], f.p(r), 1e-12);
        for (int c = 0; c < 3; c++)
          ck_assert_double_eq_tol(R[3 * r + c], f.M(r, c), 1e-12);
      }
    }
    KDL::Jacobian Jk(n);
    ck_assert_int_ge(jac.JntToJac(q, Jk), 0);
    double x[3], J[3 * FIRAS_MAX_JOINTS], Jw[3 * FIRAS_MAX_JOINTS];
    firas_tool(model, data, x, J);
    firas_link_angular_jacobian(model, data, n - 1, Jw);
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < n; c++) {
        ck_assert_double_eq_tol(J[r * n + c], Jk(r, c), 1e-12);
        ck_assert_double_eq_tol(Jw[r * n + c], Jk(r + 3, c), 1e-12);
      }
    KDL::JntArray g(n);
    ck_assert_int_ge(dyn.JntToGravity(q, g), 0);
    double tau_g[FIRAS_MAX_JOINTS];
    firas_gravity_torque(model, data, tau_g);
    for (int i = 0; i < n; i++)
      ck_assert_double_eq_tol(tau_g[i], g(i), 1e-9);
    KDL::JntSpaceInertiaMatrix Mk(n);
    ck_assert_int_ge(dyn.JntToMass(q, Mk), 0);
    double M[FIRAS_MAX_JOINTS * FIRAS_MAX_JOINTS];
    firas_mass_matrix(model, data, M);
    for (int r = 0; r < n; r++)
      for (int c = 0; c < n; c++)
        ck_assert_double_eq_tol(M[r * n + c], Mk(r, c), 1e-10);
  }
  firas_data_destroy(data);
  firas_model_destroy(model);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"model_kdl", "kdl", 0, NULL, NULL, {FIRAS_TEST_LOOP(same_as_kdl, 0, FIXTURE_COUNT)}},
    {NULL, NULL, 0, NULL, NULL, {}}};
