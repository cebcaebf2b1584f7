// Private to the world model (model/world*.cpp): the types, constants and
// helpers its files share. Everything here lives in namespace firas_world.
//
//   world.cpp              building primitives and objects (firas_*_init)
//   world_superquadric.cpp the superquadric: value, normal, radial and
//                          support points, true distance (by descent)
//   world_distance.cpp     true signed distances of every shape and object
//   world_envelope.cpp     the envelopes f, their parameters, and the
//                          influence levels f0 (maximisation on the sphere)
//   world_mesh.cpp         meshes of true surfaces, envelopes and objects
//
// docs/world.md gives every formula.
#ifndef FIRAS_WORLD_INTERNAL_HPP
#define FIRAS_WORLD_INTERNAL_HPP

#include "firas/world.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace firas_world {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
// Each |u|^e term of f (and its derivative) is clamped here: f stays finite
// for any finite input, however far (3 terms of 1e200 cannot overflow).
constexpr double kTermMax = 1e200;
// Points further than this from a primitive are evaluated at this distance
// along the same direction (keeps every intermediate finite).
constexpr double kFar = 1e100;

inline bool finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

inline double sgn(double v) { return v < 0 ? -1.0 : 1.0; } // sgn(0) = +1

inline Mat3 rot(const firas_primitive_t *p) { return Eigen::Map<const RowMat3>(p->R); }

inline Vec3 to_local(const firas_primitive_t *p, const double x[3])
{
  Vec3 d = Eigen::Map<const Vec3>(x) - Eigen::Map<const Vec3>(p->p);
  double m = d.cwiseAbs().maxCoeff();
  if (m > kFar) d *= kFar / m;
  return rot(p).transpose() * d;
}

inline void to_world_dir(const firas_primitive_t *p, const Vec3 &gl, double g[3])
{
  Vec3 w = rot(p) * gl;
  g[0] = w[0];
  g[1] = w[1];
  g[2] = w[2];
}

// The answer of a point function (f, distance) to a NULL or non-finite
// argument: true when x is no point, with grad zeroed (if given) and *out =
// `far` (0 for a NULL pointer).
inline bool no_point(const firas_primitive_t *p, const double x[3], double grad[3],
                     double far, double *out)
{
  if (p && x && finite3(x)) return false;
  if (grad) grad[0] = grad[1] = grad[2] = 0;
  *out = p && x ? far : 0.0;
  return true;
}

// |u|^e and d/du, both clamped finite.
inline void pow_term(double u, double e, double *t, double *dt)
{
  double a = std::fabs(u);
  if (a == 0) {
    *t = 0;
    *dt = 0;
    return;
  }
  double v;
  if (e == 2) {
    v = a * a;
  } else if (e == 8) {
    double a2 = a * a, a4 = a2 * a2;
    v = a4 * a4;
  } else {
    v = std::pow(a, e);
  }
  if (!(v <= kTermMax)) v = kTermMax;
  double d = e * v / a;
  if (!(d <= kTermMax)) d = kTermMax;
  *t = v;
  *dt = u < 0 ? -d : d;
}

// A superquadric sum_i |x_i/a_i|^e_i (the true shape of sphere, ellipsoid
// and superquadric; also every envelope, with its centre).
struct SQ {
  double a[3];
  double e[3];
};

// g = sum |x_i/a_i|^e_i - 1 and its gradient (inline: the envelope's hot
// path).
inline double sq_g(const SQ &q, const Vec3 &x, Vec3 *grad)
{
  double g = -1;
  for (int i = 0; i < 3; i++) {
    double t, dt;
    pow_term(x[i] / q.a[i], q.e[i], &t, &dt);
    g += t;
    if (grad) (*grad)[i] = dt / q.a[i];
  }
  return g;
}

// ---- world_superquadric.cpp ----------------------------------------------

// Unit outward normal at surface point y (z if undefined).
Vec3 sq_normal(const SQ &q, const Vec3 &y);
// t > 0 with sum |t w_i / a_i|^e_i = L (L > 0, w a unit direction).
double sq_radial(const SQ &q, const Vec3 &w, double L);
// Support point for unit direction n: argmax n.x on the surface.
Vec3 sq_support(const SQ &q, const Vec3 &n);
// Signed distance to the surface (< 0 inside); grad: the unit normal there.
double sq_distance(const SQ &q, const Vec3 &x, Vec3 *grad);

// ---- world_distance.cpp ----------------------------------------------------

// The true shape as a superquadric (sphere, ellipsoid, superquadric).
SQ true_sq(const firas_primitive_t *p);
// Signed distance in the cone's meridian half-plane; g: (d/dr, d/dz).
double cone_sd2(double R, double h, double r, double z, double g[2]);
// Signed distance to the true shape, primitive frame; grad: its gradient.
double sd_local(const firas_primitive_t *p, const Vec3 &x, Vec3 *grad);
// Support point of the true shape for unit direction n, primitive frame.
Vec3 support_local(const firas_primitive_t *p, const Vec3 &n);

// ---- world_envelope.cpp ----------------------------------------------------

// The envelope as a superquadric about its centre (p->offset).
SQ envelope_sq(const firas_primitive_t *p);
// Envelope value f at primitive-frame point xl, and its gradient.
double env_local(const firas_primitive_t *p, const Vec3 &xl, Vec3 *grad);
// Sizes that firas_primitive_init accepts for the spec's type.
bool valid_size(const firas_prim_spec_t *s);
// The envelope parameters (axes, exponents, offset) of a primitive whose
// type and size are set.
void set_envelope(const firas_prim_spec_t *spec, firas_primitive_t *out);
// A void's envelope: inside the true void.
void make_inner(firas_primitive_t *p);
// Level f0 reached at distance d outside the true shape.
double f0_outer(const firas_primitive_t *p, double d);
// Level of -f reached at distance d inside a void's wall.
double f0_inner(const firas_primitive_t *p, double d);

} // namespace firas_world

#endif
