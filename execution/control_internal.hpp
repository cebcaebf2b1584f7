// Internals of the control law (execution/control*.cpp): the controller's
// state and workspaces, and the steps of a tick. Private to execution/.
//
// Every matrix has a compile-time maximum size (FIRAS_MAX_JOINTS), so Eigen
// keeps them inline: nothing here touches the heap after create. The
// decompositions are members for the same reason.
#ifndef FIRAS_EXECUTION_CONTROL_INTERNAL_HPP
#define FIRAS_EXECUTION_CONTROL_INTERNAL_HPP

#include "firas/control.h"
#include "firas/motion.h"
#include "firas/world.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <atomic>
#include <cmath>

constexpr int kMax = FIRAS_MAX_JOINTS;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline bool finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

struct firas_control {
  const firas_model_t *model = nullptr;
  firas_data_t *data = nullptr;
  int n = 0;
  firas_control_options_t opt{};

  // Raw buffers in the model API's row-major layout.
  double J_raw[3 * kMax];
  double M_raw[kMax * kMax];
  double tau_g[kMax];
  double Jk_raw[3 * kMax];
  double Jw_raw[3 * kMax]; // the tool frame's angular Jacobian (attitude)

  MatN M, Linv, D, A, Dv, K;
  Mat3N J, Jk, Jw;
  VecN qd, s, tau, tau_v, b;
  VecN tau_o; // tau before the obstacles' forces (the goal-aware factor)

  // The field of forces (copied in by firas_control_set_field), its objects
  // built in one of two buffers (the other one receives the next field, so
  // a rejected field leaves the current one intact).
  firas_field_t field{};
  int have_field = 0;
  firas_object_t objbuf[2][FIRAS_MAX_OBJECTS];
  int cur = 0;
  const firas_object_t *objects = nullptr;
  // Bounding spheres of the true shapes (centre, radius) per object of the
  // current field: primitives, then voids. d(x) >= |x - c| - R prunes the
  // exact distances, some of which are costly (ellipsoid, superquadric).
  double bs_c[2][FIRAS_MAX_OBJECTS][2 * FIRAS_MAX_OBJECT_PRIMS][3];
  double bs_r[2][FIRAS_MAX_OBJECTS][2 * FIRAS_MAX_OBJECT_PRIMS];
  // The broad phase: per primitive and void of the current field, a ball
  // (centre, radius, m) outside which no PSP centre can feel it in the
  // field's potential form, the PSP's radius aside (set_field_balls).
  // In the paper form also the box, in the envelope's frame (centre c,
  // rotation R row-major, half-sides h, exponents e), holding the level set
  // {f <= f0} (voids: {f <= 0}) exactly as a superquadric of axes h.
  struct ActBall {
    double c[3], r;
    int box;
    double R[9], h[3], e[3];
  };
  ActBall act[2][FIRAS_MAX_OBJECTS][2 * FIRAS_MAX_OBJECT_PRIMS];
  // Warm starts of the exact distances: per PSP and object, one per
  // primitive then void (reset by set_field).
  firas_distance_hint_t hint[FIRAS_MAX_PSPS][FIRAS_MAX_OBJECTS][2 * FIRAS_MAX_OBJECT_PRIMS];
  // Test switches (firas_control_internal_modes): the full evaluation of
  // every pair, and the cold distances, of the law before the broad phase.
  int full_eval = 0;
  int cold_distance = 0;
  // PSP world positions this tick; per object, the PSP whose exact distance
  // was taken first (and that distance, gradient).
  double pk[FIRAS_MAX_PSPS][3];
  int first_k[FIRAS_MAX_OBJECTS];
  double first_d[FIRAS_MAX_OBJECTS], first_g[FIRAS_MAX_OBJECTS][3];
  // Per object and PSP, this tick: the lower bound of the object's
  // distance at the PSP's centre (object_lb), taken once by closest_first.
  double lb[FIRAS_MAX_OBJECTS][FIRAS_MAX_PSPS];
  // Per void of the object being evaluated: level and gradient at p.
  double void_g[FIRAS_MAX_OBJECT_PRIMS];
  Vec3 void_grad[FIRAS_MAX_OBJECT_PRIMS];
  // The evolving world (firas_control_follow_world): the displacement the
  // current buffer's objects have from the field's geometry, and the
  // objects taken out (reset by a swap; the tick's thread only).
  double moved[FIRAS_MAX_OBJECTS][3]{};
  int absent[FIRAS_MAX_OBJECTS]{};
  // --- Task set-up off the tick (firas_control_prepare_field, control.cpp):
  // the preparer builds into buffer 1 - cur (objbuf, bs_c, bs_r) and
  // next_field, then publishes kPrepReady; the tick's
  // firas_control_swap_field flips cur and copies next_field into field.
  // prep_state (kPrepFree, kPrepBusy, kPrepReady, kPrepTaking) says who owns
  // buffer 1 - cur and next_field.
  firas_field_t next_field{};
  int next_have_field = 0;
  std::atomic<int> prep_state{0};
  // --- end of the set-up block
  Eigen::LLT<MatN> llt;
  Eigen::SelfAdjointEigenSolver<MatN> eig;
  Eigen::SelfAdjointEigenSolver<Mat3> eig3;

  int damping_bounded = 0;
  int stiffness_bounded = 0;
  int damping_logged = 0;
  int stiffness_logged = 0;

  explicit firas_control(int nj)
      : n(nj), M(nj, nj), Linv(nj, nj), D(nj, nj), A(nj, nj), Dv(nj, nj),
        K(nj, nj), J(3, nj), Jk(3, nj), Jw(3, nj), qd(nj), s(nj), tau(nj), tau_v(nj), b(nj),
        tau_o(nj),
        llt(nj), eig(nj)
  {
  }
};

// What the field adds this tick (torques into tau_field, figures into *fi).
struct FieldInfo {
  double clearance[FIRAS_MAX_OBJECTS];
  int closest_psp[FIRAS_MAX_OBJECTS];
  int penetration = 0, clamped = 0, speed_bounded = 0;
  double approach_max = 0.0, Vo = 0.0, Vlim = 0.0;
  double margin = FIRAS_CONTROL_FAR;
  int margin_joint = -1;
};

// The attitude and posture terms of a task at the current configuration
// (control_attitude.cpp), before the stiffness scale: the torque on the
// tool frame m (N.m, world; F_att = J_w' (scale m) - the xi_o part of D),
// the joint torque fq = -K_q (q - q_d), their potentials and the error.
struct AttPost {
  bool att = false, post = false; // which terms the task has
  Vec3 m = Vec3::Zero();
  double Vatt = 0.0, err = 0.0;   // J (gain k_o, unscaled), rad
  VecN fq;
  double Vq = 0.0;                // J (unscaled)
};

// Fills ap (and c->Jw with an attitude) from c->data's fk at q.
firas_status_t attitude_posture(firas_control_t *c, const firas_control_task_t *task,
                                const double *q, AttPost *ap);

// The task's attitude and posture values, judged (control_attitude.cpp):
// FIRAS_OK, FIRAS_ERR_NONFINITE or FIRAS_ERR_INVALID_ARG.
firas_status_t check_attitude_posture(const firas_control_t *c,
                                      const firas_control_task_t *task);

// Radius of a ball about the primitive's frame origin holding its true shape
// (control_field.cpp; set_field keeps one per primitive to prune distances).
double bound_radius(const firas_primitive_t *p);

// The broad phase's balls of the field's objects into c->act_*[slot]
// (control_field.cpp; set_field calls it on the buffer it fills).
void set_field_balls(firas_control_t *c, const firas_field_t *f, int slot);

// For the tests only: full = 1 evaluates every (PSP, object) pair and every
// Jacobian as before the broad phase; cold = 1 takes every exact distance
// without warm start. Both 0 after create.
extern "C" void firas_control_internal_modes(firas_control_t *c, int full, int cold);

// The goal-aware factor on the obstacle potentials (control.h): phi at the
// tool, its gradient in x (1/m); on = false: the law without it, bit for bit.
struct GoalFactor {
  bool on = false;
  double phi = 1.0;
  Vec3 grad = Vec3::Zero();
};

// phi(e) = phi_min + (1 - phi_min) (1 - (1 - |e|^2/R^2)^2) for |e| < R (R > 0),
// else off.
GoalFactor goal_factor(const Vec3 &e, double R);

// F_o, F_lim and F_v at the current configuration (fk done, M factored into
// c->Linv, c->qd set, c->J the tool's). Adds them to c->tau
// (control_field.cpp); F_o scaled by gf, with -V_o J' grad phi; the figures
// into *fi (V_o the scaled one).
firas_status_t field_forces(firas_control_t *c, const double *q, const GoalFactor &gf,
                            FieldInfo *fi);

// One tick of firas_control_step, arguments checked non-NULL (control_step.cpp).
firas_status_t control_tick(firas_control_t *c, const firas_control_task_t *task,
                            const double *q, const double *qd_in, double *tau_out,
                            firas_control_info_t *info);

#endif
