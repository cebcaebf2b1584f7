// One tick of the control law (paper §I; control.h's firas_control_step):
// tau = F_a + F_g + F_d + (F_o + F_lim + F_v), then saturation, as named
// steps in the order they run.

#include "control_internal.hpp"

#include <cmath>
#include <cstdio>

namespace {

// What one tick computed besides tau, for the report.
struct Tick {
  double x[3];              // tool position, m
  Vec3 e;                   // x - x_F, m
  Vec3 xd;                  // tool velocity, m/s
  double stiff_scale = 1.0; // factor on F_a
  double Va = 0.0;          // attraction energy, J
  double smin = 1.0;        // smallest damping factor s_j
  int jmin = -1;            // its joint (-1: none bounded)
  int nsat = 0;             // joints beyond their effort
  unsigned satmask = 0;
  FieldInfo fi;
  AttPost ap;               // attitude and posture (unscaled)
  GoalFactor gf;            // the goal-aware factor on V_o
};

firas_status_t check_inputs(const firas_control_t *c, const firas_control_task_t *task,
                            const double *q, const double *qd_in)
{
  if (!finite3(task->goal) || !finite3(task->kp) || !std::isfinite(task->xi1) ||
      !std::isfinite(task->xi2) || !std::isfinite(task->goal_radius))
    return FIRAS_ERR_NONFINITE;
  if (task->kp[0] < 0 || task->kp[1] < 0 || task->kp[2] < 0 || task->xi1 < 0 ||
      task->xi2 < 0 || task->goal_radius < 0)
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < c->n; j++)
    if (!std::isfinite(q[j]) || !std::isfinite(qd_in[j]))
      return FIRAS_ERR_NONFINITE;
  return check_attitude_posture(c, task);
}

// The model at (q, qd): tool x, J, gravity torque, M and its factor.
firas_status_t model_at(firas_control_t *c, const double *q, const double *qd_in,
                        Tick *t)
{
  const int n = c->n;
  firas_status_t st = firas_fk(c->model, c->data, q);
  if (st == FIRAS_OK)
    st = firas_tool(c->model, c->data, t->x, c->J_raw);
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
  t->xd = c->J * c->qd;
  // M = L L'; L^-1 gives both (M^-1)_jj = |col_j(L^-1)|^2 and the symmetric
  // form L^-1 X L^-T of M^-1 X, whose eigenvalues are those of M^-1 X.
  c->llt.compute(c->M);
  if (c->llt.info() != Eigen::Success)
    return FIRAS_ERR_UNSTABLE;
  c->Linv.setIdentity();
  c->llt.matrixL().solveInPlace(c->Linv);
  return FIRAS_OK;
}

// The stiffness guard, a factor on the springs. F_a is a spring of joint stiffness K = J' Kp J; integrated explicitly it
// is stable for dt omega < 2 (omega^2 = lambda_max(M^-1 K); with the
// damping bound below the combined condition of semi-implicit Euler, a + 2b
// < 4 with a = (dt omega)^2, b = dt d/m <= alpha, still leaves margin at
// a <= beta = 1). That is omega <= 1/dt: 1000 rad/s at 1 kHz, far beyond
// any gain a user means, so unlike the damping this guard never acts in
// practice; it is here so that no gain can make the loop diverge. The
// nonzero eigenvalues of M^-1 J'KpJ are those of the 3x3
// Kp^1/2 (J M^-1 J') Kp^1/2, so the check is cheap.
// With an attitude or a posture the springs are K = J'KpJ + k_o Jw'Jw +
// K_q (k_o I bounds the Hessian of V_att in the tool frame's rotation, for
// both kinds), checked whole on the n x n L^-1 K L^-T; one factor scales
// all three stiffnesses (the potentials stay potentials, scaled alike).
double stiffness_scale(firas_control_t *c, const firas_control_task_t *task,
                       const AttPost &ap, const Vec3 &kp)
{
  const double dt = c->opt.dt_s;
  if (!ap.att && !ap.post) {
    const Mat3N JLt = c->J * c->Linv.transpose(); // J L^-T
    const Vec3 kps = kp.cwiseSqrt();
    const Mat3 K3 = kps.asDiagonal() * (JLt * JLt.transpose()) * kps.asDiagonal();
    const double trK = K3.trace(); // >= lambda_max: skips the solve when small
    if (dt * dt * trK > c->opt.stiffness_margin) {
      c->eig3.computeDirect(K3, Eigen::EigenvaluesOnly);
      const double lam = c->eig3.eigenvalues().maxCoeff();
      if (dt * dt * lam > c->opt.stiffness_margin)
        return c->opt.stiffness_margin / (dt * dt * lam);
    }
    return 1.0;
  }
  c->K.noalias() = c->J.transpose() * kp.asDiagonal() * c->J;
  if (ap.att)
    c->K.noalias() += task->attitude_gain * (c->Jw.transpose() * c->Jw);
  for (int j = 0; ap.post && j < c->n; j++)
    c->K(j, j) += task->posture_kq[j];
  c->A.noalias() = c->Linv * c->K * c->Linv.transpose();
  if (dt * dt * c->A.trace() > c->opt.stiffness_margin) {
    c->eig.compute(c->A, Eigen::EigenvaluesOnly);
    const double lam = c->eig.eigenvalues().maxCoeff();
    if (dt * dt * lam > c->opt.stiffness_margin)
      return c->opt.stiffness_margin / (dt * dt * lam);
  }
  return 1.0;
}

// F_a's Cartesian force on the tool, -Kp (x - x_F), scaled by the guard.
Vec3 attraction(firas_control_t *c, const firas_control_task_t *task, Tick *t)
{
  const Vec3 xv(t->x[0], t->x[1], t->x[2]);
  t->e = xv - Vec3(task->goal[0], task->goal[1], task->goal[2]);
  const Vec3 kp(task->kp[0], task->kp[1], task->kp[2]);
  const double stiff_scale = stiffness_scale(c, task, t->ap, kp);
  const Vec3 &e = t->e;
  const Vec3 fx = -stiff_scale * kp.cwiseProduct(e); // Cartesian force on the tool
  t->Va = 0.5 * stiff_scale * e.dot(kp.cwiseProduct(e));
  t->stiff_scale = stiff_scale;
  return fx;
}

// Damping D = xi1 I + xi2 J'J (+ xi_o Jw'Jw with an attitude) into c->D,
// bounded (see control.h).
// Per joint first, so one light wrist does not take the damping away from
// the heavy joints; then a common factor for what the coupling adds,
// because the diagonal bound alone allows lambda_max(M^-1 D') up to
// n^2 alpha / dt. With dt lambda <= alpha = 0.5 each damped mode keeps a
// per-tick factor 1 - dt lambda in [0.5, 1): it decays monotonically, as the
// continuous damping would, instead of flipping sign, and it stays stable
// even if the plant applies a command one tick late (v+ = v - a v-, stable
// for a < 1).
void damping(firas_control_t *c, const firas_control_task_t *task, Tick *t)
{
  const int n = c->n;
  const double dt = c->opt.dt_s;
  c->D.noalias() = task->xi2 * (c->J.transpose() * c->J);
  c->D.diagonal().array() += task->xi1;
  if (t->ap.att) // the attitude's damping: -xi_o Jw' omega, bounded with the rest
    c->D.noalias() += task->attitude_damping * (c->Jw.transpose() * c->Jw);
  const double alpha = c->opt.damping_margin;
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
    if (c->s(j) < t->smin) {
      t->smin = c->s(j);
      t->jmin = j;
    }
}

// Saturation keeps the direction: gravity support in full, everything
// else (attraction, field, damping) scaled by one factor so that every
// joint is within its effort. Clamping each joint alone would turn the
// command, e.g. against one barrier while two of them push (a link
// squeezed between two objects). What still exceeds an effort (gravity
// alone beyond it) is then clamped.
void saturate(const firas_control_t *c, double *tau_out, Tick *t)
{
  const int n = c->n;
  double scale = 1.0;
  for (int j = 0; j < n; j++) {
    const double lim = c->opt.effort[j], g = c->tau_g[j], r = c->tau(j) - g;
    if (std::fabs(c->tau(j)) > lim) {
      t->nsat++;
      t->satmask |= 1u << j;
      if (r != 0.0)
        scale = std::fmin(scale, std::fmax(0.0, ((r > 0 ? lim : -lim) - g) / r));
    }
  }
  for (int j = 0; j < n; j++) {
    const double lim = c->opt.effort[j], g = c->tau_g[j];
    const double tj = g + scale * (c->tau(j) - g);
    tau_out[j] = tj > lim ? lim : tj < -lim ? -lim : tj;
  }
}

// The sticky flags, and one line the first time a bound acts.
void say_bounds(firas_control_t *c, const firas_control_task_t *task, const Tick &t)
{
  const double dt = c->opt.dt_s;
  if (t.jmin >= 0) {
    c->damping_bounded = 1;
    if (!c->damping_logged && c->opt.log) {
      c->damping_logged = 1;
      std::fprintf(c->opt.log,
                   "firas_control: damping bounded for stability at dt %g s: "
                   "joint %d (0-based) damping scaled by %.3g (xi1 %g, xi2 %g "
                   "too large for its effective inertia %.3g kg.m^2 or kg); said once\n",
                   dt, t.jmin, t.smin, task->xi1, task->xi2,
                   1.0 / c->Linv.col(t.jmin).squaredNorm());
    }
  }
  if (t.stiff_scale < 1.0) {
    c->stiffness_bounded = 1;
    if (!c->stiffness_logged && c->opt.log) {
      c->stiffness_logged = 1;
      std::fprintf(c->opt.log,
                   "firas_control: attraction stiffness too high for dt %g s, "
                   "F_a scaled by %.3g; said once\n",
                   dt, t.stiff_scale);
    }
  }
}

void report(const firas_control_t *c, const Tick &t, firas_control_info_t *info)
{
  for (int r = 0; r < 3; r++) {
    info->tool[r] = t.x[r];
    info->tool_velocity[r] = t.xd(r);
  }
  info->distance = t.e.norm();
  info->speed = t.xd.norm();
  info->kinetic_energy = 0.5 * c->qd.dot(c->M * c->qd);
  info->attraction_energy = t.Va;
  info->damping_scale_min = t.smin;
  info->damping_joint = t.jmin;
  info->stiffness_scale = t.stiff_scale;
  info->damping_bounded = c->damping_bounded;
  info->stiffness_bounded = c->stiffness_bounded;
  info->num_saturated = t.nsat;
  info->saturated_mask = t.satmask;
  const FieldInfo &fi = t.fi;
  const int no = c->have_field ? c->field.num_objects : 0;
  info->num_objects = no;
  for (int i = 0; i < no; i++) {
    info->clearance[i] = fi.clearance[i];
    info->closest_psp[i] = fi.closest_psp[i];
  }
  info->penetration = fi.penetration;
  info->num_clamped = fi.clamped;
  info->speed_bounded = fi.speed_bounded;
  info->approach_speed_max = fi.approach_max;
  info->obstacle_energy = fi.Vo;
  info->goal_factor = t.gf.phi;
  info->limit_energy = fi.Vlim;
  info->min_limit_margin = fi.margin;
  info->limit_joint = fi.margin_joint;
  info->attitude_error = t.ap.err;
  info->attitude_energy = t.stiff_scale * t.ap.Vatt;
  info->posture_energy = t.stiff_scale * t.ap.Vq;
}

} // namespace

firas_status_t control_tick(firas_control_t *c, const firas_control_task_t *task,
                            const double *q, const double *qd_in, double *tau_out,
                            firas_control_info_t *info)
{
  Tick t;
  firas_status_t st = check_inputs(c, task, q, qd_in);
  if (st == FIRAS_OK)
    st = model_at(c, q, qd_in, &t);
  if (st == FIRAS_OK)
    st = attitude_posture(c, task, q, &t.ap);
  if (st != FIRAS_OK)
    return st;
  const Vec3 fx = attraction(c, task, &t);
  damping(c, task, &t);
  // tau = F_a + F_g + F_d, + F_att + F_q, + F_o + F_lim + F_v, then the
  // outgoing check (F_att's damping is in D)
  c->tau.noalias() = c->J.transpose() * fx;
  c->tau.noalias() -= c->D * c->qd;
  if (t.ap.att)
    c->tau.noalias() += c->Jw.transpose() * (t.stiff_scale * t.ap.m);
  if (t.ap.post)
    c->tau += t.stiff_scale * t.ap.fq;
  for (int j = 0; j < c->n; j++)
    c->tau(j) += c->tau_g[j];
  t.gf = goal_factor(t.e, task->goal_radius);
  if ((st = field_forces(c, q, t.gf, &t.fi)) != FIRAS_OK)
    return st;
  for (int j = 0; j < c->n; j++)
    if (!std::isfinite(c->tau(j)))
      return FIRAS_ERR_NONFINITE;
  saturate(c, tau_out, &t);
  say_bounds(c, task, t);
  if (info)
    report(c, t, info);
  return FIRAS_OK;
}
