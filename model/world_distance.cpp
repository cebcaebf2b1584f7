// True signed distances (world.h: firas_primitive_distance,
// firas_object_distance) and support points of every shape.
// Allocation-free and exception-free.
#include "world_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace firas_world {

// ---- warm start (firas_primitive_distance_warm) -----------------------

namespace {

// Diagonal of the Hessian of g = sum |y_i/a_i|^e_i - 1 at y, and g's gradient.
double sq_g_hess(const SQ &q, const Vec3 &y, Vec3 *G, Vec3 *H)
{
  double g = -1;
  for (int i = 0; i < 3; i++) {
    const double u = y[i] / q.a[i];
    double t, dt;
    pow_term(u, q.e[i], &t, &dt);
    g += t;
    (*G)[i] = dt / q.a[i];
    const double h = u != 0 ? (q.e[i] - 1) * dt / u : (q.e[i] == 2 ? 2.0 : 0.0);
    (*H)[i] = h / (q.a[i] * q.a[i]);
  }
  return g;
}

// Closest point of the (convex) superquadric to x outside it, by Newton on
// y - x + lam grad g(y) = 0, g(y) = 0 from the hint y. True, with *d, the
// unit normal *n and the foot *y, only when converged and certified: the
// foot within 1e-15 m of the surface and the supporting plane there within
// kWarmTol of |x - y| (convexity: the distance lies between the two).
constexpr double kWarmTol = 1e-10;

bool sq_warm(const SQ &q, const Vec3 &x, Vec3 &y, double *d, Vec3 *n)
{
  const double scale = std::max(q.a[0], std::max(q.a[1], q.a[2]));
  if (!(sq_g(q, x, nullptr) > 0) || !y.allFinite()) return false;
  Vec3 G, H;
  sq_g_hess(q, y, &G, &H);
  const double GG = G.squaredNorm();
  double lam = GG > 0 ? (x - y).dot(G) / GG : -1.0;
  bool converged = false;
  for (int it = 0; it < 16 && lam > 0 && !converged; it++) {
    const double g = sq_g_hess(q, y, &G, &H);
    const Vec3 F = y - x + lam * G;
    double gdg = 0, gdf = 0;
    Vec3 Di;
    for (int i = 0; i < 3; i++) {
      Di[i] = 1.0 / (1.0 + lam * H[i]);
      gdg += G[i] * G[i] * Di[i];
      gdf += G[i] * Di[i] * F[i];
    }
    const double dlam = (g - gdf) / gdg;
    const Vec3 dy = -Di.cwiseProduct(F + G * dlam);
    y += dy;
    lam += dlam;
    converged = dy.norm() <= 1e-13 * scale;
  }
  if (!converged || !(lam > 0) || !y.allFinite()) return false;
  const double g = sq_g(q, y, &G);
  const double gn = G.norm();
  if (!(gn > 0) || !std::isfinite(gn)) return false;
  const Vec3 nn = G / gn, r = x - y;
  const double D = r.norm(), off = std::fabs(g) / gn;
  if (!(off <= 1e-15 + 1e-15 * scale) || !(D - nn.dot(r) + 2 * off <= kWarmTol)) return false;
  *d = D;
  *n = nn;
  return true;
}

// (union of primitives) minus (union of voids): max(min_i d_i, -min_j v_j),
// the distance of element e (primitives, then voids) given by dist(pr, e, g).
template <class Dist>
double object_distance(const firas_object_t *obj, const double x[3], double grad[3],
                       Dist &&dist)
{
  if (grad) grad[0] = grad[1] = grad[2] = 0;
  if (!obj || !x || obj->num_primitives < 1) return kFar;
  double dp = kInf, gp[3] = {0, 0, 1}, g[3];
  for (int i = 0; i < obj->num_primitives && i < FIRAS_MAX_OBJECT_PRIMS; i++) {
    double d = dist(&obj->primitives[i], i, g);
    if (d < dp) {
      dp = d;
      std::memcpy(gp, g, sizeof g);
    }
  }
  double dv = kInf, gv[3] = {0, 0, 1};
  for (int j = 0; j < obj->num_voids && j < FIRAS_MAX_OBJECT_PRIMS; j++) {
    double d = dist(&obj->voids[j], obj->num_primitives + j, g);
    if (d < dv) {
      dv = d;
      std::memcpy(gv, g, sizeof g);
    }
  }
  if (-dv > dp) {
    if (grad)
      for (int i = 0; i < 3; i++) grad[i] = -gv[i];
    return -dv;
  }
  if (grad) std::memcpy(grad, gp, sizeof gp);
  return dp;
}

} // namespace

// ---- per-type geometry (primitive frame) -------------------------------

SQ true_sq(const firas_primitive_t *p)
{
  SQ q;
  for (int i = 0; i < 3; i++) {
    q.a[i] = p->type == FIRAS_PRIM_SPHERE ? p->size[0] : p->size[i];
    q.e[i] = p->type == FIRAS_PRIM_SUPERQUADRIC ? p->exponents[i] : 2.0;
  }
  return q;
}

// 2-D signed distance to the box [-A, A] x [-B, B] restricted to r >= 0 (the
// cylinder's meridian section); g receives (d/dr, d/dz).
double rect_sd2(double A, double B, double r, double z, double g[2])
{
  double qr = r - A, qz = std::fabs(z) - B;
  double orr = std::max(qr, 0.0), oz = std::max(qz, 0.0);
  // hypot(a, 0) is a exactly: beside the rim one of the two is 0 and the
  // libm call (the tick's costliest step here) is skipped, bit for bit
  double out = oz == 0.0 ? orr : orr == 0.0 ? oz : std::hypot(orr, oz);
  if (out > 0) {
    g[0] = orr / out;
    g[1] = sgn(z) * oz / out;
    return out;
  }
  if (qr >= qz) {
    g[0] = 1;
    g[1] = 0;
    return qr;
  }
  g[0] = 0;
  g[1] = sgn(z);
  return qz;
}

// Closest point to (pr, pz) on the segment a-b.
void seg_closest(double ar, double az, double br, double bz, double pr, double pz,
                 double *cr, double *cz)
{
  double dr = br - ar, dz = bz - az;
  double t = ((pr - ar) * dr + (pz - az) * dz) / (dr * dr + dz * dz);
  t = std::min(1.0, std::max(0.0, t));
  *cr = ar + t * dr;
  *cz = az + t * dz;
}

// Signed distance in the cone's meridian half-plane (r >= 0): the triangle
// (0,-h), (R,-h), (0,h); its boundary there is the base and the slant only.
double cone_sd2(double R, double h, double r, double z, double g[2])
{
  double br, bz, sr, sz;
  seg_closest(0, -h, R, -h, r, z, &br, &bz);
  seg_closest(R, -h, 0, h, r, z, &sr, &sz);
  double db = std::hypot(r - br, z - bz), ds = std::hypot(r - sr, z - sz);
  bool inside = z >= -h && r * 2 * h + R * z <= R * h;
  bool base = db <= ds;
  double d = base ? db : ds;
  double cr = base ? br : sr, cz = base ? bz : sz;
  if (d > 1e-300) {
    double s = inside ? -1.0 : 1.0;
    g[0] = s * (r - cr) / d;
    g[1] = s * (z - cz) / d;
    // at the rim, exactly on the surface seen from outside (r - cr) may be 0
  } else { // the outward normal of the closest segment, on the surface
    double L = std::hypot(2 * h, R);
    g[0] = base ? 0.0 : 2 * h / L;
    g[1] = base ? -1.0 : R / L;
  }
  return inside ? -d : d;
}

// Lifts a meridian gradient (d/dr, d/dz) at x to 3-D; r = hypot(x0, x1).
Vec3 lift2(const Vec3 &x, double r, const double g[2])
{
  if (r > 0) return Vec3(g[0] * x[0] / r, g[0] * x[1] / r, g[1]);
  return Vec3(g[0], 0, g[1]);
}

double sd_local(const firas_primitive_t *p, const Vec3 &x, Vec3 *grad)
{
  const double *sz = p->size;
  Vec3 gl;
  double d;
  switch (p->type) {
  case FIRAS_PRIM_BOX: {
    Vec3 q = x.cwiseAbs() - Vec3(sz[0], sz[1], sz[2]);
    Vec3 o = q.cwiseMax(0.0);
    double out = o.norm();
    if (out > 0) {
      for (int i = 0; i < 3; i++) gl[i] = sgn(x[i]) * o[i] / out;
      d = out;
    } else {
      int k;
      d = q.maxCoeff(&k);
      gl = Vec3::Zero();
      gl[k] = sgn(x[k]);
    }
    break;
  }
  case FIRAS_PRIM_CYLINDER:
  case FIRAS_PRIM_CONE: {
    double g2[2];
    double r = std::hypot(x[0], x[1]);
    d = p->type == FIRAS_PRIM_CYLINDER ? rect_sd2(sz[0], sz[1], r, x[2], g2)
                                       : cone_sd2(sz[0], sz[1], r, x[2], g2);
    gl = lift2(x, r, g2);
    break;
  }
  case FIRAS_PRIM_SPHERE: {
    double n = x.norm();
    d = n - sz[0];
    gl = n > 0 ? Vec3(x / n) : Vec3::UnitZ();
    break;
  }
  default:
    d = sq_distance(true_sq(p), x, &gl);
    break;
  }
  if (grad) *grad = gl;
  return d;
}

// Support point of the true shape for unit direction n.
Vec3 support_local(const firas_primitive_t *p, const Vec3 &n)
{
  const double *sz = p->size;
  switch (p->type) {
  case FIRAS_PRIM_BOX:
    return Vec3(sgn(n[0]) * sz[0], sgn(n[1]) * sz[1], sgn(n[2]) * sz[2]);
  case FIRAS_PRIM_CYLINDER:
  case FIRAS_PRIM_CONE: {
    double rn = std::hypot(n[0], n[1]);
    double ux = rn > 0 ? n[0] / rn : 1.0, uy = rn > 0 ? n[1] / rn : 0.0;
    if (p->type == FIRAS_PRIM_CYLINDER)
      return Vec3(sz[0] * ux, sz[0] * uy, sgn(n[2]) * sz[1]);
    if (n[2] * sz[1] >= sz[0] * rn - sz[1] * n[2]) return Vec3(0, 0, sz[1]); // apex
    return Vec3(sz[0] * ux, sz[0] * uy, -sz[1]);                             // rim
  }
  case FIRAS_PRIM_SPHERE:
    return sz[0] * n;
  default:
    return sq_support(true_sq(p), n);
  }
}

} // namespace firas_world

using namespace firas_world;

extern "C" {

double firas_primitive_distance(const firas_primitive_t *prim, const double x[3], double grad[3])
{
  double none;
  if (no_point(prim, x, grad, kFar, &none)) return none;
  Vec3 gl;
  double d = sd_local(prim, to_local(prim, x), &gl);
  if (grad) to_world_dir(prim, gl, grad);
  return d;
}

double firas_primitive_distance_warm(const firas_primitive_t *prim, const double x[3],
                                     double grad[3], firas_distance_hint_t *hint)
{
  double none;
  if (!hint || no_point(prim, x, grad, kFar, &none) ||
      (prim->type != FIRAS_PRIM_ELLIPSOID && prim->type != FIRAS_PRIM_SUPERQUADRIC))
    return firas_primitive_distance(prim, x, grad);
  const Vec3 xl = to_local(prim, x);
  Vec3 y = Eigen::Map<const Vec3>(hint->y), gl;
  double d;
  int how = 2;
  if (!hint->valid || !sq_warm(true_sq(prim), xl, y, &d, &gl)) {
    d = sd_local(prim, xl, &gl);
    y = xl - d * gl; // the cold foot point
    how = 1;
  }
  hint->valid = y.allFinite() ? how : 0;
  Eigen::Map<Vec3>(hint->y) = y;
  if (grad) to_world_dir(prim, gl, grad);
  return d;
}

double firas_object_distance(const firas_object_t *obj, const double x[3], double grad[3])
{
  return object_distance(obj, x, grad, [&](const firas_primitive_t *pr, int, double g[3]) {
    return firas_primitive_distance(pr, x, g);
  });
}

double firas_object_distance_warm(const firas_object_t *obj, const double x[3], double grad[3],
                                  firas_distance_hint_t hints[2 * FIRAS_MAX_OBJECT_PRIMS])
{
  return object_distance(obj, x, grad, [&](const firas_primitive_t *pr, int e, double g[3]) {
    return firas_primitive_distance_warm(pr, x, g, hints ? &hints[e] : nullptr);
  });
}

} // extern "C"
