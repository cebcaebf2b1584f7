// firas_attitude_check (include/firas/model.h): can the arm hold an attitude
// of its tool frame beyond its tool point, from the ranks at the current q;
// firas_tool_plane: does its tool point move in a plane only.
// Built on the public kinematics only (firas_tool, firas_link_pose,
// firas_link_angular_jacobian); every matrix has a fixed maximum size.
#include "firas/model.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

namespace {

constexpr int kMax = FIRAS_MAX_JOINTS;
constexpr double kRankTol = 1e-6; // singular values kept above this * the largest
constexpr double kConeTol = 1e-6; // |d.w - a.w| on the cone
using Vec3 = Eigen::Vector3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Jac = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, kMax>;
using Stack = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMax>;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;

template <class Svd> int rank_of(const Svd &svd)
{
  const auto &s = svd.singularValues();
  if (s.size() == 0 || !(s(0) > 0.0))
    return 0;
  int r = 0;
  for (int i = 0; i < s.size(); i++)
    if (s(i) > kRankTol * s(0))
      r++;
  return r;
}

// A unit copy of v into u; false if v is zero. Non-finite: *nonfinite.
bool unit(const double *v, Vec3 &u, bool *nonfinite)
{
  if (!v)
    return false;
  u = Vec3(v[0], v[1], v[2]);
  if (!u.allFinite()) {
    *nonfinite = true;
    return false;
  }
  const double nrm = u.norm();
  if (!(nrm > 0.0))
    return false;
  u /= nrm;
  return true;
}

void say(char *why, size_t len, const firas_attitude_rank_t &r, const char *kind,
         const char *tail)
{
  if (why && len)
    std::snprintf(why, len,
                  "attitude %s needs %d tool frame rotations beyond the tool "
                  "point, the arm has %d at this q (rank %d, tool point %d)%s",
                  kind, r.needed, r.extra, r.extra + r.tool_rank, r.tool_rank, tail);
}

// AXIS with one rotation to spare: held when the rotations left with the
// tool point fixed are one axis w and d lies on the cone a sweeps about it.
void planar_case(const Jac &J, const Jac &Jw, const Vec3 &a, const Vec3 &d,
                 firas_attitude_rank_t *r, char *why, size_t len)
{
  const int n = (int)J.cols();
  Eigen::JacobiSVD<Jac> svdJ(J, Eigen::ComputeFullV);
  const MatN V = svdJ.matrixV();
  const int nn = n - r->tool_rank;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax> W = Jw * V.rightCols(nn);
  Eigen::JacobiSVD<decltype(W)> svdW(W, Eigen::ComputeFullU);
  char tail[160] = "";
  if (rank_of(svdW) == 1) {
    Vec3 w = svdW.matrixU().col(0);
    int big = 0; // the sign that makes w's largest component positive
    w.cwiseAbs().maxCoeff(&big);
    if (w(big) < 0)
      w = -w;
    w = w + Vec3::Zero(); // no -0 in the reason
    r->on_cone = std::fabs(d.dot(w) - a.dot(w)) <= kConeTol;
    r->holds = r->on_cone;
    std::snprintf(tail, sizeof tail,
                  "; direction [%.3g %.3g %.3g] is off the cone its axis "
                  "sweeps about [%.3g %.3g %.3g]",
                  d(0), d(1), d(2), w(0), w(1), w(2));
  }
  if (!r->holds)
    say(why, len, *r, "AXIS", tail);
}

} // namespace

extern "C" firas_status_t firas_attitude_check(const firas_model_t *model,
                                               const firas_data_t *data,
                                               firas_attitude_kind_t kind,
                                               const double tool_axis[3],
                                               const double direction[3],
                                               firas_attitude_rank_t *out,
                                               char *why, size_t len)
{
  if (!model || !data || !out)
    return FIRAS_ERR_INVALID_ARG;
  if (kind != FIRAS_ATTITUDE_NONE && kind != FIRAS_ATTITUDE_AXIS &&
      kind != FIRAS_ATTITUDE_FRAME)
    return FIRAS_ERR_INVALID_ARG;
  const int n = firas_model_num_joints(model);
  Vec3 t, d;
  if (kind == FIRAS_ATTITUDE_AXIS) {
    bool nonfinite = false;
    const bool ok = unit(tool_axis, t, &nonfinite) && unit(direction, d, &nonfinite);
    if (!ok)
      return nonfinite ? FIRAS_ERR_NONFINITE : FIRAS_ERR_INVALID_ARG;
  }
  *out = firas_attitude_rank_t{};
  out->holds = 1;
  if (kind == FIRAS_ATTITUDE_NONE)
    return FIRAS_OK;
  double x[3];
  RowMat3 R;
  Jac J(3, n), Jw(3, n);
  if (firas_tool(model, data, x, J.data()) != FIRAS_OK ||
      firas_link_pose(model, data, n - 1, R.data(), nullptr) != FIRAS_OK ||
      firas_link_angular_jacobian(model, data, n - 1, Jw.data()) != FIRAS_OK)
    return FIRAS_ERR_INVALID_ARG;
  const Vec3 a = R * t;
  const int np = kind == FIRAS_ATTITUDE_AXIS ? 2 : 3;
  Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 3, 3> P(np, 3);
  if (kind == FIRAS_ATTITUDE_AXIS) {
    const Vec3 u = a.unitOrthogonal();
    P.row(0) = u.transpose();
    P.row(1) = a.cross(u).transpose();
  } else {
    P.setIdentity();
  }
  const double jn = J.norm();
  Stack S(3 + np, n);
  S.topRows(3) = jn > 0.0 ? Jac(J / jn) : J;
  S.bottomRows(np) = P * Jw;
  Eigen::JacobiSVD<Jac> svdJ(J);
  Eigen::JacobiSVD<Stack> svdS(S);
  out->needed = np;
  out->tool_rank = rank_of(svdJ);
  out->extra = rank_of(svdS) - out->tool_rank;
  out->holds = out->extra >= np;
  if (out->holds)
    return FIRAS_OK;
  if (kind == FIRAS_ATTITUDE_AXIS && out->extra == 1)
    planar_case(J, Jw, a, d, out, why, len);
  else
    say(why, len, *out, kind == FIRAS_ATTITUDE_AXIS ? "AXIS" : "FRAME", "");
  return FIRAS_OK;
}

extern "C" firas_status_t firas_tool_plane(const firas_model_t *model,
                                           const firas_data_t *data, int *planar,
                                           double normal[3])
{
  if (!model || !data || !planar || !normal)
    return FIRAS_ERR_INVALID_ARG;
  const int n = firas_model_num_joints(model);
  Jac J(3, n);
  double x[3];
  firas_status_t st = firas_tool(model, data, x, J.data());
  if (st != FIRAS_OK)
    return st;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(J * J.transpose());
  Vec3 v = eig.eigenvectors().col(0); // eigenvalues ascending
  int k;
  v.cwiseAbs().maxCoeff(&k);
  if (v(k) < 0)
    v = -v;
  for (int i = 0; i < 3; i++)
    normal[i] = v(i);
  *planar = eig.eigenvalues()(0) <= 1e-9 * eig.eigenvalues().sum();
  return FIRAS_OK;
}
