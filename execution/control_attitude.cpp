// The attitude potential of the tool frame and the joint posture attraction
// (paper III: "each additional constraint simply introduced by adding a
// corresponding potential function"); control.h's F_att and F_q. Both are
// exact gradients of their potentials: the law stays passive.

#include "control_internal.hpp"

#include <cmath>

namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

bool finite_n(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

Vec3 unit(const double v[3])
{
  const Vec3 u(v[0], v[1], v[2]);
  return u / u.norm();
}

// AXIS: a = R t toward d. V = k (1 - a.d); the torque on the tool frame
// -dV/dtheta = k (a x d) (a rotation dtheta moves a by dtheta x a).
void axis_terms(const firas_control_task_t *task, const Mat3 &R, AttPost *ap)
{
  const double k = task->attitude_gain;
  const Vec3 a = R * unit(task->tool_axis), d = unit(task->attitude_direction);
  const Vec3 axd = a.cross(d);
  ap->m = k * axd;
  ap->Vatt = k * (1.0 - a.dot(d));
  ap->err = std::atan2(axd.norm(), a.dot(d)); // = acos(a.d), accurate near 0
}

// FRAME: V = k/2 sum_i (1 - r_i . r_di) = k/2 (3 - tr(R_d' R)), r_i the
// columns; the torque k/2 sum_i r_i x r_di. The error is the angle of R_d' R.
void frame_terms(const firas_control_task_t *task, const Mat3 &R, AttPost *ap)
{
  const double k = task->attitude_gain;
  RowMat3 Rd;
  firas_rpy_to_matrix(task->attitude_rpy, Rd.data());
  Vec3 m = Vec3::Zero();
  for (int i = 0; i < 3; i++)
    m += R.col(i).cross(Rd.col(i));
  ap->m = 0.5 * k * m;
  const Mat3 E = Rd.transpose() * R;
  const double tr = E.trace();
  ap->Vatt = 0.5 * k * (3.0 - tr);
  const Vec3 s(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  ap->err = std::atan2(0.5 * s.norm(), 0.5 * (tr - 1.0));
}

} // namespace

firas_status_t check_attitude_posture(const firas_control_t *c,
                                      const firas_control_task_t *task)
{
  const firas_attitude_kind_t k = task->attitude;
  if (k != FIRAS_ATTITUDE_NONE) {
    if (k != FIRAS_ATTITUDE_AXIS && k != FIRAS_ATTITUDE_FRAME)
      return FIRAS_ERR_INVALID_ARG;
    if (!finite3(task->tool_axis) || !finite3(task->attitude_direction) ||
        !finite3(task->attitude_rpy) || !std::isfinite(task->attitude_gain) ||
        !std::isfinite(task->attitude_damping))
      return FIRAS_ERR_NONFINITE;
    if (task->attitude_gain < 0 || task->attitude_damping < 0)
      return FIRAS_ERR_INVALID_ARG;
    if (k == FIRAS_ATTITUDE_AXIS &&
        (!(unit(task->tool_axis).allFinite()) ||
         !(unit(task->attitude_direction).allFinite())))
      return FIRAS_ERR_INVALID_ARG; // a zero vector
  }
  if (task->num_posture != 0) {
    if (task->num_posture != c->n)
      return FIRAS_ERR_INVALID_ARG;
    if (!finite_n(task->posture_q, c->n) || !finite_n(task->posture_kq, c->n))
      return FIRAS_ERR_NONFINITE;
    for (int j = 0; j < c->n; j++)
      if (task->posture_kq[j] < 0)
        return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

firas_status_t attitude_posture(firas_control_t *c, const firas_control_task_t *task,
                                const double *q, AttPost *ap)
{
  const int n = c->n;
  ap->att = task->attitude != FIRAS_ATTITUDE_NONE;
  ap->post = task->num_posture > 0;
  ap->fq.setZero(n);
  if (ap->att) {
    RowMat3 R;
    firas_status_t st = firas_link_pose(c->model, c->data, n - 1, R.data(), nullptr);
    if (st == FIRAS_OK)
      st = firas_link_angular_jacobian(c->model, c->data, n - 1, c->Jw_raw);
    if (st != FIRAS_OK)
      return st;
    for (int r = 0; r < 3; r++)
      for (int j = 0; j < n; j++)
        c->Jw(r, j) = c->Jw_raw[r * n + j];
    if (task->attitude == FIRAS_ATTITUDE_AXIS)
      axis_terms(task, R, ap);
    else
      frame_terms(task, R, ap);
  }
  if (ap->post) {
    double V = 0.0;
    for (int j = 0; j < n; j++) {
      const double e = q[j] - task->posture_q[j];
      ap->fq(j) = -task->posture_kq[j] * e;
      V += 0.5 * task->posture_kq[j] * e * e;
    }
    ap->Vq = V;
  }
  return FIRAS_OK;
}
