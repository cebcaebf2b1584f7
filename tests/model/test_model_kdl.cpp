// model/ against Orocos KDL, an independent implementation: the same arm
// built as a KDL chain must give the same link frames, tool Jacobian,
// gravity torques and mass matrix.
#include <cstdlib>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

// After the C++ headers: check.h defines macros (fail) that clash with them.
#include "check_main.h"

extern "C" {
#include "firas/model.h"
#include "model_fixtures.h"
}

namespace {

KDL::Frame pose_frame(const firas_pose_t &p)
{
  return KDL::Frame(KDL::Rotation::RPY(p.rpy[0], p.rpy[1], p.rpy[2]),
                    KDL::Vector(p.xyz[0], p.xyz[1], p.xyz[2]));
}

// Segment 0: the base; then per joint a fixed segment (its origin) and a
// moving one (the joint and its link); last the tool point.
KDL::Chain kdl_chain(const firas_scenario_t &sc)
{
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), pose_frame(sc.base)));
  for (int i = 0; i < sc.num_joints; i++) {
    const firas_joint_spec_t &j = sc.joints[i];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), pose_frame(j.origin)));
    KDL::Joint::JointType type =
        j.type == FIRAS_JOINT_PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
    KDL::Joint joint(KDL::Vector::Zero(), KDL::Vector(j.axis[0], j.axis[1], j.axis[2]),
                     type);
    const double *I = j.inertia;
    KDL::RigidBodyInertia inertia(
        j.mass, KDL::Vector(j.com[0], j.com[1], j.com[2]),
        KDL::RotationalInertia(I[0], I[1], I[2], I[3], I[4], I[5]));
    chain.addSegment(KDL::Segment(joint, KDL::Frame::Identity(), inertia));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                KDL::Frame(KDL::Vector(sc.tool[0], sc.tool[1], sc.tool[2]))));
  return chain;
}

} // namespace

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
  KDL::Chain chain = kdl_chain(sc);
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
      ck_assert_int_ge(fk.JntToCart(q, f, 2 * i + 3), 0);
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
