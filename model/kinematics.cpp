// Serial-chain kinematics and dynamics behind include/firas/model.h.
//
// Everything a tick needs is sized at create time: matrices use Eigen's
// fixed maximum sizes (FIRAS_MAX_JOINTS), so no function here allocates.
#include "firas/model.h"

#include <Eigen/Dense>
#include <cmath>
#include <new>

namespace {

constexpr int kMax = FIRAS_MAX_JOINTS;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Jac = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax>;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Mat3 rpy_to_matrix(const double rpy[3])
{
  RowMat3 R;
  firas_rpy_to_matrix(rpy, R.data());
  return R;
}

struct Link {
  bool prismatic;
  Mat3 origin_R; // joint frame in the parent link frame
  Vec3 origin_p;
  Vec3 axis;     // unit, joint frame
  double mass;
  Vec3 com;      // link frame
  Mat3 inertia;  // about com, link axes
};

} // namespace

struct firas_model {
  int n;
  Mat3 base_R;
  Vec3 base_p;
  Vec3 gravity;
  Vec3 tool;
  Link links[kMax];
};

struct firas_data {
  int n;
  double q[kMax];
  Mat3 R[kMax];      // link frame rotations, world
  Vec3 p[kMax];      // link frame origins, world
  Vec3 axis[kMax];   // joint axes, world
  Vec3 joint_p[kMax];// joint frame origins, world (a revolute joint's pivot)
  Jac Jv, Jw;        // scratch Jacobians
  MatN M;            // scratch mass matrix
};

namespace {

bool valid_link(const firas_model_t *m, int link)
{
  return link >= 0 && link < m->n;
}

// Linear Jacobian of world point pw fixed on `link` into J (3 x n).
void point_jacobian(const firas_model_t *m, const firas_data_t *d, int link,
                    const Vec3 &pw, Jac &J)
{
  J.setZero(3, m->n);
  for (int j = 0; j <= link; j++)
    J.col(j) = m->links[j].prismatic ? d->axis[j]
                                     : Vec3(d->axis[j].cross(pw - d->joint_p[j]));
}

void angular_jacobian(const firas_model_t *m, const firas_data_t *d, int link,
                      Jac &J)
{
  J.setZero(3, m->n);
  for (int j = 0; j <= link; j++)
    if (!m->links[j].prismatic)
      J.col(j) = d->axis[j];
}

Vec3 com_world(const firas_model_t *m, const firas_data_t *d, int i)
{
  return d->p[i] + d->R[i] * m->links[i].com;
}

void copy_row_major(const Jac &J, double *out)
{
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < J.cols(); c++)
      out[r * J.cols() + c] = J(r, c);
}

} // namespace

extern "C" {

firas_status_t firas_rpy_to_matrix(const double rpy[3], double R[9])
{
  if (!rpy || !R)
    return FIRAS_ERR_INVALID_ARG;
  // URDF fixed-axis roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r), composed as
  // Eigen composes angle-axis rotations (through a quaternion).
  Eigen::Map<RowMat3> out(R);
  out = (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) *
         Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
            .toRotationMatrix();
  return FIRAS_OK;
}

firas_status_t firas_arm_reach(const firas_scenario_t *sc, double first[3],
                               double *reach)
{
  if (!sc || !first || !reach || sc->num_joints < 1)
    return FIRAS_ERR_INVALID_ARG;
  const Vec3 o0 = Eigen::Map<const Vec3>(sc->joints[0].origin.xyz);
  const Vec3 p = Eigen::Map<const Vec3>(sc->base.xyz) + rpy_to_matrix(sc->base.rpy) * o0;
  Eigen::Map<Vec3> out(first);
  out = p;
  double r = Eigen::Map<const Vec3>(sc->tool).norm();
  for (int j = 0; j < sc->num_joints; j++) {
    const firas_joint_spec_t &js = sc->joints[j];
    if (j > 0)
      r += Eigen::Map<const Vec3>(js.origin.xyz).norm();
    if (js.type == FIRAS_JOINT_PRISMATIC)
      r += std::fmax(std::fabs(js.lower), std::fabs(js.upper));
  }
  *reach = r;
  return FIRAS_OK;
}

firas_status_t firas_model_create(const firas_scenario_t *sc,
                                  firas_model_t **out)
{
  if (!sc || !out)
    return FIRAS_ERR_INVALID_ARG;
  *out = nullptr;
  if (sc->num_joints < 1 || sc->num_joints > kMax)
    return FIRAS_ERR_SIZE;
  firas_model_t *m = new (std::nothrow) firas_model_t;
  if (!m)
    return FIRAS_ERR_NOMEM;
  m->n = sc->num_joints;
  m->base_R = rpy_to_matrix(sc->base.rpy);
  m->base_p = Vec3(sc->base.xyz);
  m->gravity = Vec3(sc->gravity);
  m->tool = Vec3(sc->tool);
  for (int i = 0; i < m->n; i++) {
    const firas_joint_spec_t &js = sc->joints[i];
    Link &l = m->links[i];
    l.prismatic = js.type == FIRAS_JOINT_PRISMATIC;
    l.origin_R = rpy_to_matrix(js.origin.rpy);
    l.origin_p = Vec3(js.origin.xyz);
    l.axis = Vec3(js.axis).normalized();
    l.mass = js.mass;
    l.com = Vec3(js.com);
    const double *I = js.inertia; // ixx iyy izz ixy ixz iyz
    l.inertia << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  }
  *out = m;
  return FIRAS_OK;
}

void firas_model_destroy(firas_model_t *model) { delete model; }

int firas_model_num_joints(const firas_model_t *model)
{
  return model ? model->n : 0;
}

firas_status_t firas_data_create(const firas_model_t *model, firas_data_t **out)
{
  if (!model || !out)
    return FIRAS_ERR_INVALID_ARG;
  firas_data_t *d = new (std::nothrow) firas_data_t;
  if (!d) {
    *out = nullptr;
    return FIRAS_ERR_NOMEM;
  }
  d->n = model->n;
  d->Jv.setZero(3, model->n);
  d->Jw.setZero(3, model->n);
  d->M.setZero(model->n, model->n);
  // A valid configuration from the start: q = 0.
  double zero[kMax] = {0};
  firas_fk(model, d, zero);
  *out = d;
  return FIRAS_OK;
}

void firas_data_destroy(firas_data_t *data) { delete data; }

firas_status_t firas_fk(const firas_model_t *model, firas_data_t *data,
                        const double *q)
{
  if (!model || !data || !q)
    return FIRAS_ERR_INVALID_ARG;
  if (data->n != model->n)
    return FIRAS_ERR_SIZE;
  Mat3 R = model->base_R;
  Vec3 p = model->base_p;
  for (int i = 0; i < model->n; i++) {
    const Link &l = model->links[i];
    data->q[i] = q[i];
    p = p + R * l.origin_p;
    R = R * l.origin_R;
    data->joint_p[i] = p;
    data->axis[i] = R * l.axis;
    if (l.prismatic)
      p = p + data->axis[i] * q[i];
    else
      R = R * Eigen::AngleAxisd(q[i], l.axis).toRotationMatrix();
    data->R[i] = R;
    data->p[i] = p;
  }
  return FIRAS_OK;
}

firas_status_t firas_link_pose(const firas_model_t *model,
                               const firas_data_t *data, int link, double R[9],
                               double p[3])
{
  if (!model || !data || !valid_link(model, link))
    return FIRAS_ERR_INVALID_ARG;
  for (int r = 0; r < 3; r++) {
    if (p)
      p[r] = data->p[link](r);
    if (R)
      for (int c = 0; c < 3; c++)
        R[3 * r + c] = data->R[link](r, c);
  }
  return FIRAS_OK;
}

firas_status_t firas_point_position(const firas_model_t *model,
                                    const firas_data_t *data, int link,
                                    const double p_link[3], double p_world[3])
{
  if (!model || !data || !p_link || !p_world || !valid_link(model, link))
    return FIRAS_ERR_INVALID_ARG;
  Eigen::Map<Vec3> out(p_world);
  out = data->p[link] + data->R[link] * Vec3(p_link);
  return FIRAS_OK;
}

firas_status_t firas_point_jacobian(const firas_model_t *model,
                                    const firas_data_t *data, int link,
                                    const double p_link[3], double *J)
{
  if (!model || !data || !p_link || !J || !valid_link(model, link))
    return FIRAS_ERR_INVALID_ARG;
  Jac Jv;
  point_jacobian(model, data, link, data->p[link] + data->R[link] * Vec3(p_link),
                 Jv);
  copy_row_major(Jv, J);
  return FIRAS_OK;
}

firas_status_t firas_link_angular_jacobian(const firas_model_t *model,
                                           const firas_data_t *data, int link,
                                           double *Jw)
{
  if (!model || !data || !Jw || !valid_link(model, link))
    return FIRAS_ERR_INVALID_ARG;
  Jac J;
  angular_jacobian(model, data, link, J);
  copy_row_major(J, Jw);
  return FIRAS_OK;
}

firas_status_t firas_tool(const firas_model_t *model, const firas_data_t *data,
                          double x[3], double *J)
{
  if (!model || !data || !x)
    return FIRAS_ERR_INVALID_ARG;
  const int last = model->n - 1;
  Eigen::Map<Vec3> xw(x);
  xw = data->p[last] + data->R[last] * model->tool;
  if (J) {
    Jac Jv;
    point_jacobian(model, data, last, Vec3(x), Jv);
    copy_row_major(Jv, J);
  }
  return FIRAS_OK;
}

firas_status_t firas_gravity_torque(const firas_model_t *model,
                                    firas_data_t *data, double *tau_g)
{
  if (!model || !data || !tau_g)
    return FIRAS_ERR_INVALID_ARG;
  Eigen::Map<Eigen::VectorXd> tau(tau_g, model->n);
  tau.setZero();
  for (int i = 0; i < model->n; i++) {
    point_jacobian(model, data, i, com_world(model, data, i), data->Jv);
    tau.noalias() -= model->links[i].mass * data->Jv.transpose() * model->gravity;
  }
  return FIRAS_OK;
}

firas_status_t firas_mass_matrix(const firas_model_t *model, firas_data_t *data,
                                 double *M)
{
  if (!model || !data || !M)
    return FIRAS_ERR_INVALID_ARG;
  const int n = model->n;
  data->M.setZero(n, n);
  for (int i = 0; i < n; i++) {
    const Link &l = model->links[i];
    point_jacobian(model, data, i, com_world(model, data, i), data->Jv);
    angular_jacobian(model, data, i, data->Jw);
    const Mat3 I_world = data->R[i] * l.inertia * data->R[i].transpose();
    data->M.noalias() += l.mass * data->Jv.transpose() * data->Jv;
    data->M.noalias() += data->Jw.transpose() * I_world * data->Jw;
  }
  // Exactly symmetric, whatever the rounding of the sums above.
  data->M = 0.5 * (data->M + data->M.transpose()).eval();
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      M, n, n) = data->M;
  return FIRAS_OK;
}

firas_status_t firas_kinetic_energy(const firas_model_t *model,
                                    firas_data_t *data, const double *qd,
                                    double *T)
{
  if (!model || !data || !qd || !T)
    return FIRAS_ERR_INVALID_ARG;
  const int n = model->n;
  Eigen::Map<const Eigen::VectorXd> v(qd, n);
  double M[kMax * kMax];
  firas_mass_matrix(model, data, M);
  *T = 0.5 * v.dot(data->M * v);
  return FIRAS_OK;
}

firas_status_t firas_potential_energy(const firas_model_t *model,
                                      const firas_data_t *data, double *U)
{
  if (!model || !data || !U)
    return FIRAS_ERR_INVALID_ARG;
  double u = 0.0;
  for (int i = 0; i < model->n; i++)
    u -= model->links[i].mass * model->gravity.dot(com_world(model, data, i));
  *U = u;
  return FIRAS_OK;
}

} // extern "C"
