// The URDF import (model/urdf.cpp) against Orocos KDL built from the same
// URDF through urdfdom, as kdl_parser does it (its conversion is written
// here: the Debian kdl_parser pulls in ROS): the frames of every link of
// the chain and the tool point to 1e-12, gravity torques and the mass
// matrix to 1e-9 (KDL's tree solvers, so the locked fingers off the chain
// weigh on it as they do on the merged links), at random configurations.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <map>
#include <string>

#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <urdf_parser/urdf_parser.h>

// After the C++ headers: check.h defines macros (fail) that clash with them.
#include "check_main.h"

extern "C" {
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/urdf.h"
}

namespace {

using Locks = std::map<std::string, double>;

KDL::Frame to_kdl(const urdf::Pose &p)
{
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y,
                                              p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// kdl_parser's toKdl(JointSharedPtr).
KDL::Joint to_kdl(const urdf::Joint &j)
{
  KDL::Frame F = to_kdl(j.parent_to_joint_origin_transform);
  KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
  case urdf::Joint::REVOLUTE:
  case urdf::Joint::CONTINUOUS:
    return KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::RotAxis);
  case urdf::Joint::PRISMATIC:
    return KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::TransAxis);
  default: return KDL::Joint(j.name, KDL::Joint::None);
  }
}

// kdl_parser's toKdl(InertialSharedPtr).
KDL::RigidBodyInertia to_kdl(const urdf::InertialSharedPtr &i)
{
  if (!i) return KDL::RigidBodyInertia();
  KDL::Frame origin = to_kdl(i->origin);
  KDL::RotationalInertia I(i->ixx, i->iyy, i->izz, i->ixy, i->ixz, i->iyz);
  KDL::RigidBodyInertia rot = origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I);
  return KDL::RigidBodyInertia(i->mass, origin.p, rot.getRotationalInertia());
}

// kdl_parser's addChildrenToTree, a locked joint folded into a fixed one.
void add_children(const urdf::LinkConstSharedPtr &root, const Locks &locks,
                  KDL::Tree &tree)
{
  for (const urdf::LinkSharedPtr &child : root->child_links) {
    const urdf::Joint &uj = *child->parent_joint;
    KDL::Segment seg(child->name, to_kdl(uj), to_kdl(uj.parent_to_joint_origin_transform),
                     to_kdl(child->inertial));
    auto lk = locks.find(uj.name);
    if (lk != locks.end())
      seg = KDL::Segment(child->name, KDL::Joint(KDL::Joint::None), seg.pose(lk->second),
                         to_kdl(child->inertial));
    ck_assert(tree.addSegment(seg, root->name));
    add_children(child, locks, tree);
  }
}

struct Case {
  const char *scenario; // in tests/data/urdf
  const char *urdf;     // in scenarios/robots/example-robot-data/robots
  const char *base_link, *tip_link;
  double tool[3];       // in tip_link's frame, as the scenario says
  Locks locks;          // what the test expects the import to lock
};

const Case cases[] = {
    {"panda.json", "panda_description/urdf/panda.urdf", "panda_link0", "panda_hand_tcp",
     {0, 0, 0}, {{"panda_finger_joint1", 0.04}, {"panda_finger_joint2", 0.04}}},
    {"panda_link8.json", "panda_description/urdf/panda.urdf", "panda_link0", "panda_link8",
     {0.01, 0.02, 0.1}, {{"panda_finger_joint1", 0.01}, {"panda_finger_joint2", 0.01}}},
    {"ur5.json", "ur_description/urdf/ur5_robot.urdf", "base_link", "tool0", {0, 0, 0.05}, {}},
};
const int num_cases = sizeof cases / sizeof cases[0];

KDL::Frame firas_frame(const double R[9], const double p[3])
{
  return KDL::Frame(KDL::Rotation(R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]),
                    KDL::Vector(p[0], p[1], p[2]));
}

double g_max_frame, g_max_g, g_max_m; // largest deviations seen, printed

void same_frame(const KDL::Frame &a, const KDL::Frame &b, const std::string &what)
{
  for (int r = 0; r < 3; r++) {
    g_max_frame = std::fmax(g_max_frame, std::fabs(a.p(r) - b.p(r)));
    for (int c = 0; c < 3; c++)
      g_max_frame = std::fmax(g_max_frame, std::fabs(a.M(r, c) - b.M(r, c)));
    ck_assert_msg(std::fabs(a.p(r) - b.p(r)) < 1e-12, "%s: p[%d] %.17g vs %.17g",
                  what.c_str(), r, a.p(r), b.p(r));
    for (int c = 0; c < 3; c++)
      ck_assert_msg(std::fabs(a.M(r, c) - b.M(r, c)) < 1e-12, "%s: R(%d,%d)", what.c_str(), r, c);
  }
}

// KDL's tree: the scenario's base pose, then base_link's subtree.
KDL::Tree kdl_tree(const Case &tc, const firas_scenario_t &sc, const urdf::ModelInterface &m)
{
  KDL::Tree tree("world");
  const firas_pose_t &b = sc.base;
  urdf::LinkConstSharedPtr base = m.getLink(tc.base_link);
  ck_assert(base != nullptr);
  KDL::Frame base_frame(KDL::Rotation::RPY(b.rpy[0], b.rpy[1], b.rpy[2]),
                        KDL::Vector(b.xyz[0], b.xyz[1], b.xyz[2]));
  ck_assert(tree.addSegment(KDL::Segment(base->name, KDL::Joint(KDL::Joint::None), base_frame),
                            "world"));
  add_children(base, tc.locks, tree);
  return tree;
}

} // namespace

START_TEST(same_as_kdl)
{
  const Case &tc = cases[_i];
  std::string path = std::string(FIRAS_TEST_DATA_DIR "/urdf/") + tc.scenario;
  firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(path.c_str(), &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  urdf::ModelInterfaceSharedPtr m =
      urdf::parseURDFFile(std::string(FIRAS_ROBOTS_DIR "/") + tc.urdf);
  ck_assert(m != nullptr);
  KDL::Tree tree = kdl_tree(tc, sc, *m);
  const int n = sc.num_joints;
  ck_assert_int_eq((int)tree.getNrOfJoints(), n);
  std::string links[FIRAS_MAX_JOINTS];
  int qnr[FIRAS_MAX_JOINTS];
  for (int i = 0; i < n; i++) {
    urdf::JointConstSharedPtr uj = m->getJoint(sc.joints[i].name);
    ck_assert_msg(uj != nullptr, "%s", sc.joints[i].name);
    links[i] = uj->child_link_name;
    qnr[i] = GetTreeElementQNr(tree.getSegment(links[i])->second);
  }
  // ... the tool point: tool in tip_link's frame
  const std::string tip = tc.tip_link;
  const double *tool_tip = tc.tool;

  firas_model_t *model = nullptr;
  firas_data_t *data = nullptr;
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  KDL::TreeFkSolverPos_recursive fk(tree);
  KDL::TreeIdSolver_RNE id_g(tree, KDL::Vector(sc.gravity[0], sc.gravity[1], sc.gravity[2]));
  KDL::TreeIdSolver_RNE id_m(tree, KDL::Vector::Zero());
  g_max_frame = g_max_g = g_max_m = 0;
  srand48(7 + _i);
  for (int trial = 0; trial < 40; trial++) {
    KDL::JntArray q(n), zero(n), tau(n);
    double qa[FIRAS_MAX_JOINTS];
    for (int i = 0; i < n; i++) {
      const firas_joint_spec_t &j = sc.joints[i];
      qa[i] = q(qnr[i]) = j.lower + (j.upper - j.lower) * drand48();
    }
    firas_fk(model, data, qa);
    for (int i = 0; i < n; i++) {
      KDL::Frame f;
      ck_assert_int_ge(fk.JntToCart(q, f, links[i]), 0);
      double R[9], p[3];
      firas_link_pose(model, data, i, R, p);
      same_frame(firas_frame(R, p), f, links[i]);
    }
    KDL::Frame ft;
    ck_assert_int_ge(fk.JntToCart(q, ft, tip), 0);
    KDL::Vector xt = ft * KDL::Vector(tool_tip[0], tool_tip[1], tool_tip[2]);
    double x[3], J[3 * FIRAS_MAX_JOINTS];
    firas_tool(model, data, x, J);
    for (int r = 0; r < 3; r++) ck_assert_double_eq_tol(x[r], xt(r), 1e-12);
    ck_assert_int_ge(id_g.CartToJnt(q, zero, zero, KDL::WrenchMap(), tau), 0);
    double g[FIRAS_MAX_JOINTS], M[FIRAS_MAX_JOINTS * FIRAS_MAX_JOINTS];
    firas_gravity_torque(model, data, g);
    for (int i = 0; i < n; i++) g_max_g = std::fmax(g_max_g, std::fabs(g[i] - tau(qnr[i])));
    for (int i = 0; i < n; i++)
      ck_assert_msg(std::fabs(g[i] - tau(qnr[i])) < 1e-9, "%s: g %.17g vs %.17g",
                    links[i].c_str(), g[i], tau(qnr[i]));
    firas_mass_matrix(model, data, M);
    for (int c = 0; c < n; c++) {
      KDL::JntArray e(n);
      e(qnr[c]) = 1;
      ck_assert_int_ge(id_m.CartToJnt(q, zero, e, KDL::WrenchMap(), tau), 0);
      for (int r = 0; r < n; r++) g_max_m = std::fmax(g_max_m, std::fabs(M[r * n + c] - tau(qnr[r])));
      for (int r = 0; r < n; r++)
        ck_assert_msg(std::fabs(M[r * n + c] - tau(qnr[r])) < 1e-9, "M(%d,%d) %.17g vs %.17g",
                      r, c, M[r * n + c], tau(qnr[r]));
    }
  }
  std::printf("%s: %d joints, largest deviation from KDL over 40 configurations: frames "
              "%.2g, gravity %.2g N.m, mass matrix %.2g\n", tc.scenario, n, g_max_frame, g_max_g,
              g_max_m);
  firas_data_destroy(data);
  firas_model_destroy(model);
}
END_TEST

// What the plant publishes on SCENARIO (firas_scenario_self_contained)
// parses back to the identical scenario, byte for byte, with no URDF file
// or package path to be found: the source names a folder that does not
// exist and FIRAS_PACKAGE_PATH is unset.
START_TEST(self_contained)
{
  const Case &tc = cases[_i];
  std::string path = std::string(FIRAS_TEST_DATA_DIR "/urdf/") + tc.scenario;
  firas_scenario_t sc, back;
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(path.c_str(), &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  char *out = nullptr;
  ck_assert_int_eq(firas_scenario_self_contained(text.str().c_str(), &sc, &out, err, sizeof err),
                   FIRAS_OK);
  ck_assert_msg(out != nullptr, "a URDF arm must be expanded");
  ck_assert_msg(std::strstr(out, "\"urdf\":") == nullptr, "%s", out);
  unsetenv("FIRAS_PACKAGE_PATH");
  firas_status_t st = firas_scenario_parse(out, "/nonexistent/moved/away.json", &back, err,
                                           sizeof err);
  ck_assert_msg(st == FIRAS_OK, "%s", err);
  free(out);
  ck_assert_int_eq(back.num_joints, sc.num_joints);
  for (int i = 0; i < sc.num_joints; i++)
    ck_assert_msg(std::memcmp(&back.joints[i], &sc.joints[i], sizeof sc.joints[i]) == 0,
                  "joint %d (%s) differs", i, sc.joints[i].name);
  ck_assert(std::memcmp(&back.base, &sc.base, sizeof sc.base) == 0);
  ck_assert(std::memcmp(back.tool, sc.tool, sizeof sc.tool) == 0);
  ck_assert(std::memcmp(&back, &sc, sizeof sc) == 0);
  // a hand-written arm is left as it is
  const char *hand = "{\"arm\": {\"joints\": []}}";
  ck_assert_int_eq(firas_scenario_self_contained(hand, &sc, &out, err, sizeof err), FIRAS_OK);
  ck_assert(out == nullptr);
}
END_TEST

// One bad URDF per error kind (tests/data/urdf/bad/NAME.json, .urdf): one
// line naming the scenario, the URDF file and the element at fault.
struct Bad {
  const char *name;    // NAME.json reads NAME.urdf
  const char *element; // what the message must name
  const char *says;    // and the gist of it
};
const Bad bad[] = {
    {"branch", "joint 'side_joint'", "expected its position in arm.locked_joints.side_joint"},
    {"mimic", "joint 'side_joint'", "got a mimic of 'shoulder', a joint of the chain"},
    {"floating", "joint 'side_joint'", "got a floating one"},
    {"missing_link", "link named 'forearm' (arm.tip_link)", "got none"},
    {"continuous", "joint 'elbow'", "add arm.joint_limits.elbow"},
    {"zero_mass", "link 'upper'", "mass > 0"},
    {"missing_mesh", "link 'lower': collision mesh 'meshes/no_such.stl'", "no_such.stl"},
    {"package_not_found", "link 'lower'",
     "package 'no_such_package' of 'package://no_such_package/meshes/lower.stl' not found: "
     "tried " FIRAS_TEST_DATA_DIR "/urdf/bad/./no_such_package"},
    {"malformed", "malformed.urdf: expected a URDF robot", "urdfdom: "},
};
const int num_bad = sizeof bad / sizeof bad[0];

START_TEST(errors)
{
  const Bad &b = bad[_i];
  std::string dir = FIRAS_TEST_DATA_DIR "/urdf/bad/";
  std::string path = dir + b.name + ".json";
  firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  unsetenv("FIRAS_PACKAGE_PATH");
  ck_assert_int_eq(firas_scenario_load(path.c_str(), &sc, err, sizeof err), FIRAS_ERR_SCENARIO);
  std::string e = err, head = path + ": arm.urdf: " + dir + b.name + ".urdf: ";
  ck_assert_msg(e.compare(0, head.size(), head) == 0, "%s", err);
  ck_assert_msg(e.find(b.element) != std::string::npos, "%s", err);
  ck_assert_msg(e.find(b.says) != std::string::npos, "%s", err);
  ck_assert_msg(e.find('\n') == std::string::npos, "%s", err);
}
END_TEST

// The scenario's own keys about the URDF: a name the chain does not use is
// an error (a typo), a locked position outside the joint's limits too, and
// a URDF that is not a regular file (/dev/zero) is refused, not read.
START_TEST(override_errors)
{
  static const char *const arms[][2] = {
      {"\"urdf\": \"branch.urdf\", \"locked_joints\": {\"side_joint\": 0.1}, "
       "\"joint_limits\": {\"elbw\": [-1, 1]}",
       "inline.json: arm.joint_limits.elbw: expected a moving joint of the chain of "},
      {"\"urdf\": \"branch.urdf\", \"locked_joints\": {\"side_joint\": 2.0}",
       "branch.urdf: joint 'side_joint': expected a locked position within its limits "
       "[-1.5, 1.5], got 2"},
      {"\"urdf\": \"branch.urdf\", \"locked_joints\": {\"side_joint\": 0.1}, "
       "\"capsules\": {\"side\": {\"start\": [0, 0, 0], \"tip\": [0, 0, 1], \"radius\": 0.1}}",
       "inline.json: arm.capsules.side: expected a moving link of the chain"},
      // A URDF that is not a regular file: refused at once, never read.
      {"\"urdf\": \"/dev/zero\"",
       "inline.json: arm.urdf: /dev/zero: cannot open: not a regular file"},
  };
  const char *a = arms[_i][0], *want = arms[_i][1];
  char text[2048], err[FIRAS_ERR_LEN];
  std::snprintf(text, sizeof text,
                "{\"name\": \"x\", \"gravity\": [0, 0, -9.81], \"arm\": {%s, "
                "\"base_link\": \"base\", \"tip_link\": \"lower\", \"tool\": [0, 0, 0.2], "
                "\"base\": {\"xyz\": [0, 0, 0], \"rpy\": [0, 0, 0]}}, \"initial\": {\"q\": "
                "[0.1, 0.1]}, \"control\": {\"kp\": [60, 60, 60], \"xi1\": 2, \"xi2\": 30}, "
                "\"plan\": [{\"op\": \"move\", \"goal\": [0.2, 0, 0.4], \"tolerance\": "
                "0.005, \"timeout\": 8}], \"sim\": {\"dt\": 0.001}}", a);
  firas_scenario_t sc;
  ck_assert_int_eq(firas_scenario_parse(text, FIRAS_TEST_DATA_DIR "/urdf/bad/inline.json", &sc,
                                        err, sizeof err),
                   FIRAS_ERR_SCENARIO);
  ck_assert_msg(std::strstr(err, want) != nullptr, "%s", err);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"urdf", "kdl", 60, NULL, NULL, {FIRAS_TEST_LOOP(same_as_kdl, 0, num_cases)}},
    {"urdf", "errors", 60, NULL, NULL,
     {FIRAS_TEST_LOOP(errors, 0, num_bad), FIRAS_TEST_LOOP(override_errors, 0, 4)}},
    {"urdf", "self_contained", 60, NULL, NULL, {FIRAS_TEST_LOOP(self_contained, 0, num_cases)}},
    {NULL, NULL, 0, NULL, NULL, {}}};
