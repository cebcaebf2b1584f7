// The execution level's control law (paper §I) behind include/firas/control.h.
//
// Every matrix has a compile-time maximum size (FIRAS_MAX_JOINTS), so Eigen
// keeps them inline: nothing here touches the heap after create. The
// decompositions are members for the same reason.

#include "firas/control.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdlib>
#include <new>

namespace {

constexpr int kMax = FIRAS_MAX_JOINTS;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMajorN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                Eigen::RowMajor, kMax, kMax>;

bool finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

} // namespace

struct firas_control {
  const firas_model_t *model = nullptr;
  firas_data_t *data = nullptr;
  int n = 0;
  firas_control_options_t opt{};

  // Raw buffers in the model API's row-major layout.
  double J_raw[3 * kMax];
  double M_raw[kMax * kMax];
  double tau_g[kMax];

  MatN M, Linv, D, A;
  Mat3N J;
  VecN qd, s, tau;
  Eigen::LLT<MatN> llt;
  Eigen::SelfAdjointEigenSolver<MatN> eig;
  Eigen::SelfAdjointEigenSolver<Mat3> eig3;

  int damping_bounded = 0;
  int stiffness_bounded = 0;
  int damping_logged = 0;
  int stiffness_logged = 0;

  explicit firas_control(int nj)
      : n(nj), M(nj, nj), Linv(nj, nj), D(nj, nj), A(nj, nj), J(3, nj),
        qd(nj), s(nj), tau(nj), llt(nj), eig(nj)
  {
  }
};

extern "C" firas_control_options_t firas_control_options_default(void)
{
  firas_control_options_t o;
  o.dt_s = 0.001;
  o.damping_margin = 0.5;
  o.stiffness_margin = 1.0;
  for (int j = 0; j < FIRAS_MAX_JOINTS; j++)
    o.effort[j] = INFINITY;
  o.log = stderr;
  return o;
}

extern "C" firas_control_options_t firas_control_options_from_scenario(
    const firas_scenario_t *sc)
{
  firas_control_options_t o = firas_control_options_default();
  if (!sc)
    return o;
  o.dt_s = sc->sim.dt_s;
  for (int j = 0; j < sc->num_joints && j < FIRAS_MAX_JOINTS; j++)
    o.effort[j] = sc->joints[j].effort;
  return o;
}

extern "C" firas_status_t firas_control_create(const firas_model_t *model,
                                               const firas_control_options_t *opt,
                                               firas_control_t **out)
{
  if (out)
    *out = nullptr;
  if (!model || !out)
    return FIRAS_ERR_INVALID_ARG;
  firas_control_options_t o = opt ? *opt : firas_control_options_default();
  int n = firas_model_num_joints(model);
  if (n < 1 || n > kMax)
    return FIRAS_ERR_SIZE;
  if (!(o.dt_s > 0.0) || !std::isfinite(o.dt_s) || !(o.damping_margin > 0.0) ||
      !(o.damping_margin < 2.0) || !(o.stiffness_margin > 0.0) ||
      !(o.stiffness_margin < 3.0))
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < n; j++)
    if (!(o.effort[j] > 0.0)) // rejects NaN too; INFINITY allowed
      return FIRAS_ERR_INVALID_ARG;

  firas_control_t *c;
  try {
    c = new firas_control(n);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
  c->model = model;
  c->opt = o;
  firas_status_t st = firas_data_create(model, &c->data);
  if (st != FIRAS_OK) {
    delete c;
    return st;
  }
  *out = c;
  return FIRAS_OK;
}

extern "C" void firas_control_destroy(firas_control_t *ctl)
{
  if (!ctl)
    return;
  firas_data_destroy(ctl->data);
  delete ctl;
}

static firas_status_t step(firas_control_t *c, const firas_control_task_t *task,
                           const double *q, const double *qd_in, double *tau_out,
                           firas_control_info_t *info)
{
  const int n = c->n;
  const double dt = c->opt.dt_s;

  if (!finite3(task->goal) || !finite3(task->kp) || !std::isfinite(task->xi1) ||
      !std::isfinite(task->xi2))
    return FIRAS_ERR_NONFINITE;
  if (task->kp[0] < 0 || task->kp[1] < 0 || task->kp[2] < 0 || task->xi1 < 0 ||
      task->xi2 < 0)
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < n; j++)
    if (!std::isfinite(q[j]) || !std::isfinite(qd_in[j]))
      return FIRAS_ERR_NONFINITE;

  // --- model quantities at q
  double x[3];
  firas_status_t st = firas_fk(c->model, c->data, q);
  if (st == FIRAS_OK)
    st = firas_tool(c->model, c->data, x, c->J_raw);
  if (st == FIRAS_OK)
    st = firas_gravity_torque(c->model, c->data, c->tau_g);
  if (st == FIRAS_OK)
    st = firas_mass_matrix(c->model, c->data, c->M_raw);
  if (st != FIRAS_OK)
    return st;

  for (int r = 0; r < 3; r++)
    for (int j = 0; j < n; j++)
      c->J(r, j) = c->J_raw[r * n + j];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      c->M(i, j) = c->M_raw[i * n + j];
  for (int j = 0; j < n; j++)
    c->qd(j) = qd_in[j];

  const Vec3 xv(x[0], x[1], x[2]);
  const Vec3 e = xv - Vec3(task->goal[0], task->goal[1], task->goal[2]);
  const Vec3 kp(task->kp[0], task->kp[1], task->kp[2]);
  const Vec3 xd = c->J * c->qd;

  // M = L L'; L^-1 gives both (M^-1)_jj = |col_j(L^-1)|^2 and the symmetric
  // form L^-1 X L^-T of M^-1 X, whose eigenvalues are those of M^-1 X.
  c->llt.compute(c->M);
  if (c->llt.info() != Eigen::Success)
    return FIRAS_ERR_UNSTABLE;
  c->Linv.setIdentity();
  c->llt.matrixL().solveInPlace(c->Linv);

  // --- attraction, with its stiffness guard.
  // F_a is a spring of joint stiffness K = J' Kp J; integrated explicitly it
  // is stable for dt omega < 2 (omega^2 = lambda_max(M^-1 K); with the
  // damping bound below the combined condition of semi-implicit Euler, a + 2b
  // < 4 with a = (dt omega)^2, b = dt d/m <= alpha, still leaves margin at
  // a <= beta = 1). That is omega <= 1/dt: 1000 rad/s at 1 kHz, far beyond
  // any gain a user means, so unlike the damping this guard never acts in
  // practice; it is here so that no gain can make the loop diverge. The
  // nonzero eigenvalues of M^-1 J'KpJ are those of the 3x3
  // Kp^1/2 (J M^-1 J') Kp^1/2, so the check is cheap.
  const Mat3N JLt = c->J * c->Linv.transpose(); // J L^-T
  const Vec3 kps = kp.cwiseSqrt();
  const Mat3 K3 = kps.asDiagonal() * (JLt * JLt.transpose()) * kps.asDiagonal();
  double stiff_scale = 1.0;
  const double trK = K3.trace(); // >= lambda_max: skips the solve when small
  if (dt * dt * trK > c->opt.stiffness_margin) {
    c->eig3.computeDirect(K3, Eigen::EigenvaluesOnly);
    const double lam = c->eig3.eigenvalues().maxCoeff();
    if (dt * dt * lam > c->opt.stiffness_margin)
      stiff_scale = c->opt.stiffness_margin / (dt * dt * lam);
  }
  const Vec3 fx = -stiff_scale * kp.cwiseProduct(e); // Cartesian force on the tool
  const double Va = 0.5 * stiff_scale * e.dot(kp.cwiseProduct(e));

  // --- damping D = xi1 I + xi2 J'J, bounded (see control.h).
  // Per joint first, so one light wrist does not take the damping away from
  // the heavy joints; then a common factor for what the coupling adds,
  // because the diagonal bound alone allows lambda_max(M^-1 D') up to
  // n^2 alpha / dt. With dt lambda <= alpha = 0.5 each damped mode keeps a
  // per-tick factor 1 - dt lambda in [0.5, 1): it decays monotonically, as the
  // continuous damping would, instead of flipping sign, and it stays stable
  // even if the plant applies a command one tick late (v+ = v - a v-, stable
  // for a < 1).
  c->D.noalias() = task->xi2 * (c->J.transpose() * c->J);
  c->D.diagonal().array() += task->xi1;
  const double alpha = c->opt.damping_margin;
  double smin = 1.0;
  int jmin = -1;
  for (int j = 0; j < n; j++) {
    const double djj = c->D(j, j);
    const double mj = 1.0 / c->Linv.col(j).squaredNorm(); // 1 / (M^-1)_jj
    double sj = 1.0;
    if (djj * dt > alpha * mj)
      sj = std::sqrt(alpha * mj / (dt * djj));
    c->s(j) = sj;
  }
  c->D = c->s.asDiagonal() * c->D * c->s.asDiagonal();
  // trace(M^-1 D') >= lambda_max (all eigenvalues are >= 0): the eigen solve
  // only runs when the cheap bound does not already settle it.
  c->A.noalias() = c->Linv * c->D * c->Linv.transpose();
  const double trA = c->A.trace();
  if (dt * trA > alpha) {
    c->eig.compute(c->A, Eigen::EigenvaluesOnly);
    const double lam = c->eig.eigenvalues().maxCoeff();
    if (dt * lam > alpha) {
      const double g = alpha / (dt * lam);
      c->D *= g;
      c->s *= std::sqrt(g);
    }
  }
  for (int j = 0; j < n; j++)
    if (c->s(j) < smin) {
      smin = c->s(j);
      jmin = j;
    }

  // --- tau = F_a + F_g + F_d, then the outgoing check.
  c->tau.noalias() = c->J.transpose() * fx;
  c->tau.noalias() -= c->D * c->qd;
  for (int j = 0; j < n; j++)
    c->tau(j) += c->tau_g[j];
  for (int j = 0; j < n; j++)
    if (!std::isfinite(c->tau(j)))
      return FIRAS_ERR_NONFINITE;
  int nsat = 0;
  for (int j = 0; j < n; j++) {
    const double lim = c->opt.effort[j];
    double t = c->tau(j);
    if (t > lim) {
      t = lim;
      nsat++;
    } else if (t < -lim) {
      t = -lim;
      nsat++;
    }
    tau_out[j] = t;
  }

  // --- report
  if (jmin >= 0) {
    c->damping_bounded = 1;
    if (!c->damping_logged && c->opt.log) {
      c->damping_logged = 1;
      std::fprintf(c->opt.log,
                   "firas_control: damping bounded for stability at dt %g s: "
                   "joint %d (0-based) damping scaled by %.3g (xi1 %g, xi2 %g "
                   "too large for its effective inertia %.3g kg.m^2 or kg); said once\n",
                   dt, jmin, smin, task->xi1, task->xi2,
                   1.0 / c->Linv.col(jmin).squaredNorm());
    }
  }
  if (stiff_scale < 1.0) {
    c->stiffness_bounded = 1;
    if (!c->stiffness_logged && c->opt.log) {
      c->stiffness_logged = 1;
      std::fprintf(c->opt.log,
                   "firas_control: attraction stiffness too high for dt %g s, "
                   "F_a scaled by %.3g; said once\n",
                   dt, stiff_scale);
    }
  }
  if (info) {
    for (int r = 0; r < 3; r++) {
      info->tool[r] = x[r];
      info->tool_velocity[r] = xd(r);
    }
    info->distance = e.norm();
    info->speed = xd.norm();
    info->kinetic_energy = 0.5 * c->qd.dot(c->M * c->qd);
    info->attraction_energy = Va;
    info->damping_scale_min = smin;
    info->damping_joint = jmin;
    info->stiffness_scale = stiff_scale;
    info->damping_bounded = c->damping_bounded;
    info->stiffness_bounded = c->stiffness_bounded;
    info->num_saturated = nsat;
  }
  return FIRAS_OK;
}

extern "C" firas_status_t firas_control_step(firas_control_t *ctl,
                                             const firas_control_task_t *task,
                                             const double *q, const double *qd,
                                             double *tau,
                                             firas_control_info_t *info)
{
  if (!ctl || !task || !q || !qd || !tau)
    return FIRAS_ERR_INVALID_ARG;
  try {
    return step(ctl, task, q, qd, tau, info);
  } catch (...) { // Eigen does not throw with fixed-max sizes; belt and braces
    return FIRAS_ERR_NOMEM;
  }
}
