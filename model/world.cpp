// The environment behind include/firas/world.h: primitives with their
// superquadric envelopes f, true signed distances, influence levels f0,
// objects with voids, and meshes. docs/world.md gives every formula.
//
// Everything except the mesh builders is allocation-free and exception-free
// (Eigen fixed-size types only). The mesh builders use std::vector inside a
// try block and hand back malloc'd arrays (freed by firas_mesh_free).
#include "firas/world.h"

#include "firas/model.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
// Each |u|^e term of f (and its derivative) is clamped here: f stays finite
// for any finite input, however far (3 terms of 1e200 cannot overflow).
constexpr double kTermMax = 1e200;
// Points further than this from a primitive are evaluated at this distance
// along the same direction (keeps every intermediate finite).
constexpr double kFar = 1e100;

bool finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

double sgn(double v) { return v < 0 ? -1.0 : 1.0; } // sgn(0) = +1

Mat3 rot(const firas_primitive_t *p) { return Eigen::Map<const RowMat3>(p->R); }

Vec3 to_local(const firas_primitive_t *p, const double x[3])
{
  Vec3 d = Eigen::Map<const Vec3>(x) - Eigen::Map<const Vec3>(p->p);
  double m = d.cwiseAbs().maxCoeff();
  if (m > kFar) d *= kFar / m;
  return rot(p).transpose() * d;
}

void to_world_dir(const firas_primitive_t *p, const Vec3 &gl, double g[3])
{
  Vec3 w = rot(p) * gl;
  g[0] = w[0];
  g[1] = w[1];
  g[2] = w[2];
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

// g = sum |x_i/a_i|^e_i - 1 and its gradient.
double sq_g(const SQ &q, const Vec3 &x, Vec3 *grad)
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

Vec3 sq_normal(const SQ &q, const Vec3 &y)
{
  Vec3 g;
  sq_g(q, y, &g);
  double n = g.norm();
  return n > 0 && std::isfinite(n) ? Vec3(g / n) : Vec3::UnitZ();
}

// t > 0 with sum |t w_i / a_i|^e_i = L (L > 0, w a unit direction):
// Newton on log t of a convex increasing function, started right of the root
// (so it converges monotonically).
double sq_radial(const SQ &q, const Vec3 &w, double L)
{
  double lw[3];
  bool use[3];
  double tau = kInf;
  for (int i = 0; i < 3; i++) {
    double wi = std::fabs(w[i]) / q.a[i];
    use[i] = wi > 0;
    if (!use[i]) continue;
    lw[i] = std::log(wi);
    tau = std::min(tau, std::log(L) / q.e[i] - lw[i]); // that term alone reaches L
  }
  if (!std::isfinite(tau)) return 0;
  for (int it = 0; it < 100; it++) {
    double H = -L, dH = 0;
    for (int i = 0; i < 3; i++) {
      if (!use[i]) continue;
      double T = std::exp(q.e[i] * (lw[i] + tau));
      H += T;
      dH += q.e[i] * T;
    }
    double step = H / dH;
    tau -= step;
    // quadratic convergence: after a step below 1e-9 the error is ~1e-18
    if (std::fabs(step) < 1e-10) break;
  }
  return std::exp(tau);
}

// Support point of the superquadric for unit direction n: argmax n.x on the
// surface. Lagrange: |x_i|/a_i = (c_i/lambda)^(1/(e_i-1)), c_i = |n_i| a_i/e_i,
// lambda from sum (c_i/lambda)^(e_i/(e_i-1)) = 1 (Newton on log lambda).
Vec3 sq_support(const SQ &q, const Vec3 &n)
{
  double lc[3], p[3];
  bool use[3];
  double mu = -kInf;
  for (int i = 0; i < 3; i++) {
    double c = std::fabs(n[i]) * q.a[i] / q.e[i];
    use[i] = c > 0;
    if (!use[i]) continue;
    lc[i] = std::log(c);
    p[i] = q.e[i] / (q.e[i] - 1);
    mu = std::max(mu, lc[i] + std::log(3.0) / p[i]);
  }
  if (!std::isfinite(mu)) return Vec3(q.a[0], 0, 0);
  for (int it = 0; it < 100; it++) {
    double G = -1, dG = 0;
    for (int i = 0; i < 3; i++) {
      if (!use[i]) continue;
      double T = std::exp(p[i] * (lc[i] - mu));
      G += T;
      dG -= p[i] * T;
    }
    double step = G / dG;
    mu -= step;
    if (std::fabs(step) < 1e-10) break;
  }
  Vec3 y;
  for (int i = 0; i < 3; i++)
    y[i] = use[i] ? sgn(n[i]) * q.a[i] * std::exp((lc[i] - mu) / (q.e[i] - 1)) : 0.0;
  return y;
}

// Descends |x - y| over surface points y: tangent steps retracted onto the
// surface by radial projection (the surface is star-shaped about its
// centre), Barzilai-Borwein step lengths, monotone. (A Gauss-map ascent on
// the support function stalls where the surface is nearly flat, e.g. near
// the axis points of an exponent-8 superquadric; this does not.)
template <class Seen>
void sq_descend(const SQ &q, const Vec3 &x, Vec3 y, double scale, Seen &&seen)
{
  seen(y);
  double D = (x - y).norm();
  Vec3 nrm = sq_normal(q, y);
  Vec3 r = x - y;
  Vec3 t = r - r.dot(nrm) * nrm;
  double beta = 1.0;
  for (int it = 0; it < 200 && t.norm() > 1e-14 * scale; it++) {
    bool ok = false;
    Vec3 y2;
    double D2 = D;
    for (int bt = 0; bt < 25; bt++) {
      Vec3 z = y + beta * t;
      double zn = z.norm();
      if (zn > 0) {
        Vec3 w = z / zn;
        y2 = sq_radial(q, w, 1.0) * w;
        D2 = (x - y2).norm();
        if (D2 < D) {
          ok = true;
          break;
        }
      }
      beta *= 0.5;
    }
    if (!ok) break;
    seen(y2);
    bool tiny = D - D2 <= 1e-15 * scale;
    if (tiny) break;
    Vec3 n2 = sq_normal(q, y2);
    Vec3 r2 = x - y2;
    Vec3 t2 = r2 - r2.dot(n2) * n2;
    Vec3 sy = y2 - y, dg = t - t2; // gradient of |x - y|^2 / 2 is -t
    double den = sy.dot(dg);
    beta = den > 0 ? sy.squaredNorm() / den : 2 * beta;
    beta = std::min(std::max(beta, 1e-6), 1e3);
    y = y2;
    D = D2;
    t = t2;
  }
}

// Signed distance to the superquadric surface. The magnitude is the smallest
// |x - y| over the surface points y visited, so it is never below the true
// distance and converges onto it. Descends from the radial projection of x
// (outside a convex body the only local minimum facing x is the global one);
// inside, also from the three axis vertices of x's octant, keeping the
// nearest.
double sq_distance(const SQ &q, const Vec3 &x, Vec3 *grad)
{
  double scale = std::max(q.a[0], std::max(q.a[1], q.a[2]));
  bool inside = sq_g(q, x, nullptr) < 0;
  double best = kInf;
  Vec3 best_y(q.a[0], 0, 0);
  auto seen = [&](const Vec3 &y) {
    double d = (x - y).norm();
    if (d < best) {
      best = d;
      best_y = y;
    }
  };
  double xn = x.norm();
  Vec3 y0(0, 0, q.a[2]);
  if (xn > 1e-12 * scale) {
    Vec3 w = x / xn;
    y0 = sq_radial(q, w, 1.0) * w;
  }
  seen(y0);
  sq_descend(q, x, y0, scale, seen);
  if (inside) {
    // the nearest point lies in x's octant (reflection symmetry)
    for (int i = 0; i < 3; i++) {
      Vec3 v = Vec3::Zero();
      v[i] = sgn(x[i]) * q.a[i];
      sq_descend(q, x, v, scale, seen);
    }
  }
  if (grad) *grad = sq_normal(q, best_y);
  return inside ? -best : best;
}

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

SQ envelope_sq(const firas_primitive_t *p)
{
  SQ q;
  for (int i = 0; i < 3; i++) {
    q.a[i] = p->axes[i];
    q.e[i] = p->exponents[i];
  }
  return q;
}

double env_local(const firas_primitive_t *p, const Vec3 &xl, Vec3 *grad)
{
  SQ q = envelope_sq(p);
  return sq_g(q, xl - Eigen::Map<const Vec3>(p->offset), grad);
}

// 2-D signed distance to the box [-A, A] x [-B, B] restricted to r >= 0 (the
// cylinder's meridian section); g receives (d/dr, d/dz).
double rect_sd2(double A, double B, double r, double z, double g[2])
{
  double qr = r - A, qz = std::fabs(z) - B;
  double orr = std::max(qr, 0.0), oz = std::max(qz, 0.0);
  double out = std::hypot(orr, oz);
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
  // the outward normal of the closest segment, for points on the surface
  double L = std::hypot(2 * h, R);
  double nr = base ? 0.0 : 2 * h / L, nz = base ? -1.0 : R / L;
  if (d > 1e-300) {
    double s = inside ? -1.0 : 1.0;
    g[0] = s * (r - cr) / d;
    g[1] = s * (z - cz) / d;
    // at the rim, exactly on the surface seen from outside (r - cr) may be 0
  } else {
    g[0] = nr;
    g[1] = nz;
  }
  return inside ? -d : d;
}

// Lifts a meridian gradient (d/dr, d/dz) to 3-D.
Vec3 lift2(const Vec3 &x, const double g[2])
{
  double r = std::hypot(x[0], x[1]);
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
    gl = lift2(x, g2);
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

// ---- maximisation over the unit sphere ----------------------------------

// Max of F(n) over unit n: a cube-map grid (6 x N x N cell centres, plus the
// 6 axes and 8 diagonals), then a pattern search (in the tangent plane) from
// the best few samples down to 1e-11 rad.
template <class F>
double sphere_max(F &&fn)
{
  constexpr int N = 32, K = 6;
  double bv[K];
  Vec3 bn[K];
  for (int k = 0; k < K; k++) bv[k] = -kInf;
  auto keep = [&](const Vec3 &n, double v) {
    if (!(v > bv[K - 1])) return;
    int k = K - 1;
    while (k > 0 && bv[k - 1] < v) {
      bv[k] = bv[k - 1];
      bn[k] = bn[k - 1];
      k--;
    }
    bv[k] = v;
    bn[k] = n;
  };
  for (int face = 0; face < 6; face++) {
    int ax = face / 2;
    double s = face % 2 ? -1.0 : 1.0;
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) {
        Vec3 c;
        c[ax] = s;
        c[(ax + 1) % 3] = std::tan(kPi / 4 * ((i + 0.5) * 2.0 / N - 1));
        c[(ax + 2) % 3] = std::tan(kPi / 4 * ((j + 0.5) * 2.0 / N - 1));
        Vec3 n = c.normalized();
        keep(n, fn(n));
      }
  }
  for (int ax = 0; ax < 3; ax++)
    for (int s = -1; s <= 1; s += 2) {
      Vec3 n = Vec3::Zero();
      n[ax] = s;
      keep(n, fn(n));
    }
  for (int m = 0; m < 8; m++) {
    Vec3 n((m & 1) ? -1 : 1, (m & 2) ? -1 : 1, (m & 4) ? -1 : 1);
    n.normalize();
    keep(n, fn(n));
  }
  double best = bv[0];
  for (int k = 0; k < K; k++) {
    if (!std::isfinite(bv[k])) continue;
    Vec3 n0 = bn[k];
    Vec3 t1 = n0.unitOrthogonal(), t2 = n0.cross(t1);
    double a = 0, b = 0, v = bv[k];
    double step = 2.0 / N;
    static const double dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                      {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
    while (step > 1e-11) {
      bool moved = false;
      for (const auto &d : dirs) {
        double a2 = a + step * d[0], b2 = b + step * d[1];
        Vec3 n = (n0 + a2 * t1 + b2 * t2).normalized();
        double v2 = fn(n);
        if (v2 > v) {
          v = v2;
          a = a2;
          b = b2;
          moved = true;
          break;
        }
      }
      if (!moved) step *= 0.5;
    }
    best = std::max(best, v);
  }
  return best;
}

// Relative safety margin added to every computed f0 (the maximisation is
// converged far below it).
constexpr double kF0Margin = 1e-7;

double f0_outer(const firas_primitive_t *p, double d)
{
  double m = sphere_max([&](const Vec3 &n) {
    return env_local(p, support_local(p, n) + d * n, nullptr);
  });
  return m + kF0Margin * (1 + std::fabs(m));
}

// Level of -f that a void's barrier reaches at distance d inside the void's
// wall: the max of -f over the inner parallel body's boundary (docs/world.md).
double f0_inner(const firas_primitive_t *p, double d)
{
  const double *sz = p->size;
  double m;
  auto e8 = [](double u) {
    double t, dt;
    pow_term(u, 8, &t, &dt);
    return t;
  };
  switch (p->type) {
  case FIRAS_PRIM_BOX: {
    m = -kInf;
    for (int i = 0; i < 3; i++) {
      if (sz[i] - d <= 0) return 1.0;
      m = std::max(m, 1 - e8((sz[i] - d) / p->axes[i]));
    }
    break;
  }
  case FIRAS_PRIM_CYLINDER: {
    double R = sz[0], h = sz[1];
    if (R - d <= 0 || h - d <= 0) return 1.0;
    double u = (R - d) / p->axes[0];
    m = std::max(1 - u * u, 1 - e8((h - d) / p->axes[2]));
    break;
  }
  case FIRAS_PRIM_CONE: {
    // Inner parallel body: the cone with base raised by d and slant moved in
    // by d (apex down by d / sin(half angle)); envelope centre must be in it.
    double R = sz[0], h = sz[1];
    double sina = R / std::hypot(R, 2 * h), tana = R / (2 * h);
    double zb = -h + d, za = h - d / sina;
    double g2[2];
    if (za <= zb || cone_sd2(R, h, 0, p->offset[2], g2) > -d) return 1.0;
    double A = p->axes[0], C = p->axes[2], zc = p->offset[2];
    double ub = (zb - zc) / C;
    double mb = 1 - ub * ub; // base disc centre
    // slant: -f(z) = 1 - ((za - z) tana / A)^2 - ((z - zc)/C)^2, concave
    double k2 = (tana / A) * (tana / A), c2 = 1 / (C * C);
    double z = (za * k2 + zc * c2) / (k2 + c2);
    z = std::min(za, std::max(zb, z));
    double rr = (za - z) * tana / A, uz = (z - zc) / C;
    m = std::max(mb, 1 - rr * rr - uz * uz);
    break;
  }
  default: {
    SQ q = true_sq(p);
    if (d >= std::min(q.a[0], std::min(q.a[1], q.a[2]))) return 1.0;
    m = sphere_max([&](const Vec3 &n) {
      return -env_local(p, support_local(p, n) - d * n, nullptr);
    });
    break;
  }
  }
  m = std::min(1.0, m);
  return std::min(1.0, m + kF0Margin * (1 + std::fabs(m)));
}

// ---- envelope parameters -------------------------------------------------

// lambda with lambda^-2 + lambda^-8 = 1: the cylinder envelope's scale
// (rim on the envelope, equal relative gap across and along the axis).
double cylinder_scale()
{
  double u = 1.4; // u = lambda^2: u^4 - u^3 - 1 = 0
  for (int i = 0; i < 50; i++) u -= (u * u * u * u - u * u * u - 1) / (4 * u * u * u - 3 * u * u);
  return std::sqrt(u);
}

// Cone envelope (r/s_r)^2 + |(z - o)/s_z|^e <= 1 with o < 0, the apex on the
// top pole (s_z = h - o) and the base rim on the envelope: picks e in
// {2, 4, 6, 8} and o on a grid of (-2h, 0) minimising the largest distance
// from the envelope to the cone (measured in the meridian plane).
void cone_envelope(double R, double h, double *s_r, double *s_z, double *e_z, double *o_z)
{
  double best = kInf;
  for (int e = 2; e <= 8; e += 2) {
    for (int k = 1; k < 160; k++) {
      double o = -2 * h * k / 160.0;
      double sz = h - o;
      double q = std::fabs(h + o) / sz;
      double den = 1 - std::pow(q, e);
      if (den <= 1e-6) continue;
      double sr = R / std::sqrt(den);
      double gap = 0;
      for (int m = 0; m <= 128; m++) {
        double th = -kPi / 2 + kPi * m / 128;
        double s = std::sin(th);
        double r = sr * std::cos(th), z = o + sz * sgn(s) * std::pow(std::fabs(s), 2.0 / e);
        double g2[2];
        gap = std::max(gap, cone_sd2(R, h, std::max(r, 0.0), z, g2));
        if (gap >= best) break;
      }
      if (gap < best) {
        best = gap;
        *s_r = sr;
        *s_z = sz;
        *e_z = e;
        *o_z = o;
      }
    }
  }
}

bool valid_size(const firas_prim_spec_t *s)
{
  int n;
  switch (s->type) {
  case FIRAS_PRIM_SPHERE: n = 1; break;
  case FIRAS_PRIM_CYLINDER:
  case FIRAS_PRIM_CONE: n = 2; break;
  default: n = 3; break;
  }
  for (int i = 0; i < n; i++)
    if (!std::isfinite(s->size[i]) || !(s->size[i] > 0)) return false;
  return true;
}

// Inner envelopes for voids: the envelope lies inside the true void, so a
// point kept inside it (-f > 0) never reaches the void's wall.
void make_inner(firas_primitive_t *p)
{
  const double *sz = p->size;
  switch (p->type) {
  case FIRAS_PRIM_BOX:
    for (int i = 0; i < 3; i++) p->axes[i] = sz[i];
    break;
  case FIRAS_PRIM_CYLINDER:
    p->axes[0] = p->axes[1] = sz[0];
    p->axes[2] = sz[1];
    break;
  case FIRAS_PRIM_CONE:
    // largest inscribed ellipsoid of the cone (centre at a quarter height)
    p->axes[0] = p->axes[1] = sz[0] / std::sqrt(2.0);
    p->axes[2] = sz[1] / 2;
    for (int i = 0; i < 3; i++) p->exponents[i] = 2;
    p->offset[0] = p->offset[1] = 0;
    p->offset[2] = -sz[1] / 2;
    break;
  default:
    break; // the true shape is its envelope
  }
}

// ---- meshes ---------------------------------------------------------------

struct MeshBuf {
  std::vector<double> v;
  std::vector<int> t;
  int add(const Vec3 &p)
  {
    v.push_back(p[0]);
    v.push_back(p[1]);
    v.push_back(p[2]);
    return (int)(v.size() / 3 - 1);
  }
  void tri(int a, int b, int c)
  {
    if (a == b || b == c || a == c) return;
    t.push_back(a);
    t.push_back(b);
    t.push_back(c);
  }
};

// A closed cube-lattice surface (N x N quads per face, seams shared): map
// takes a point of the cube [-1, 1]^3 surface to the surface point (local).
template <class Map>
void cube_surface(int N, Map &&map, MeshBuf &m)
{
  std::vector<int> idx((size_t)(N + 1) * (N + 1) * (N + 1), -1);
  auto vid = [&](int i, int j, int k) {
    int &id = idx[((size_t)i * (N + 1) + j) * (N + 1) + k];
    if (id < 0) id = m.add(map(Vec3(2.0 * i / N - 1, 2.0 * j / N - 1, 2.0 * k / N - 1)));
    return id;
  };
  for (int ax = 0; ax < 3; ax++)
    for (int side = 0; side < 2; side++) {
      int u = (ax + 1) % 3, w = (ax + 2) % 3;
      for (int a = 0; a < N; a++)
        for (int b = 0; b < N; b++) {
          int c[4][3];
          int uv[4][2] = {{a, b}, {a + 1, b}, {a + 1, b + 1}, {a, b + 1}};
          for (int q = 0; q < 4; q++) {
            c[q][ax] = side ? 0 : N;
            c[q][u] = uv[q][0];
            c[q][w] = uv[q][1];
          }
          int id[4];
          for (int q = 0; q < 4; q++) id[q] = vid(c[q][0], c[q][1], c[q][2]);
          if (side == 0) { // outward +ax: (u, w) order is counter-clockwise
            m.tri(id[0], id[1], id[2]);
            m.tri(id[0], id[2], id[3]);
          } else {
            m.tri(id[0], id[2], id[1]);
            m.tri(id[0], id[3], id[2]);
          }
        }
    }
}

// Equal-angle warp of a cube point, normalised to a direction.
Vec3 cube_dir(const Vec3 &c)
{
  Vec3 w(std::tan(kPi / 4 * c[0]), std::tan(kPi / 4 * c[1]), std::tan(kPi / 4 * c[2]));
  return w.normalized();
}

// A surface of revolution about z from a meridian profile (r_k, z_k) going
// from the top (r = 0 there: a single pole vertex) to the bottom pole.
void revolution(const std::vector<double> &pr, const std::vector<double> &pz, int M,
                MeshBuf &m)
{
  size_t K = pr.size();
  std::vector<int> first(K);
  for (size_t k = 0; k < K; k++) {
    if (pr[k] == 0) {
      first[k] = m.add(Vec3(0, 0, pz[k]));
    } else {
      first[k] = -1;
      for (int j = 0; j < M; j++) {
        double ph = 2 * kPi * j / M;
        int id = m.add(Vec3(pr[k] * std::cos(ph), pr[k] * std::sin(ph), pz[k]));
        if (j == 0) first[k] = id;
      }
    }
  }
  auto at = [&](size_t k, int j) { return pr[k] == 0 ? first[k] : first[k] + (j % M); };
  for (size_t k = 0; k + 1 < K; k++)
    for (int j = 0; j < M; j++) {
      int A = at(k, j), B = at(k + 1, j), C = at(k + 1, j + 1), D = at(k, j + 1);
      m.tri(A, B, C);
      m.tri(A, C, D);
    }
}

int lattice_n(int resolution) { return std::max(2, resolution / 4); }

// True surface in the primitive frame.
void true_mesh_local(const firas_primitive_t *p, int res, MeshBuf &m)
{
  const double *sz = p->size;
  int N = lattice_n(res);
  switch (p->type) {
  case FIRAS_PRIM_BOX:
    cube_surface(N, [&](const Vec3 &c) { return Vec3(c[0] * sz[0], c[1] * sz[1], c[2] * sz[2]); }, m);
    break;
  case FIRAS_PRIM_CYLINDER:
  case FIRAS_PRIM_CONE: {
    double R = sz[0], h = sz[1];
    int nr = std::max(1, res / 8);
    double seg = 2 * kPi * R / res; // arc length of one segment
    std::vector<double> pr, pz;
    if (p->type == FIRAS_PRIM_CYLINDER) {
      int nz = std::max(1, std::min(4 * res, (int)std::ceil(2 * h / seg)));
      for (int k = 0; k <= nr; k++) { pr.push_back(R * k / nr); pz.push_back(h); }
      for (int k = 1; k <= nz; k++) { pr.push_back(R); pz.push_back(h - 2 * h * k / nz); }
    } else {
      int ns = std::max(1, std::min(4 * res, (int)std::ceil(std::hypot(R, 2 * h) / seg)));
      for (int k = 0; k <= ns; k++) {
        pr.push_back(k == ns ? R : R * k / ns);
        pz.push_back(k == ns ? -h : h - 2 * h * k / ns);
      }
    }
    for (int k = 1; k <= nr; k++) { pr.push_back(R * (nr - k) / nr); pz.push_back(-h); }
    revolution(pr, pz, res, m);
    break;
  }
  default: {
    SQ q = true_sq(p);
    cube_surface(N, [&](const Vec3 &c) {
      Vec3 w = cube_dir(c);
      return Vec3(sq_radial(q, w, 1.0) * w);
    }, m);
    break;
  }
  }
}

firas_status_t export_mesh(const firas_primitive_t *p, MeshBuf &m, firas_mesh_t *out)
{
  if (p) { // local -> world
    Mat3 R = rot(p);
    Vec3 t = Eigen::Map<const Vec3>(p->p);
    for (size_t i = 0; i < m.v.size(); i += 3) {
      Vec3 w = R * Vec3(m.v[i], m.v[i + 1], m.v[i + 2]) + t;
      m.v[i] = w[0];
      m.v[i + 1] = w[1];
      m.v[i + 2] = w[2];
    }
  }
  size_t nv = m.v.size() / 3, nt = m.t.size() / 3;
  double *v = (double *)std::malloc(std::max<size_t>(1, m.v.size()) * sizeof(double));
  int *t = (int *)std::malloc(std::max<size_t>(1, m.t.size()) * sizeof(int));
  if (!v || !t) {
    std::free(v);
    std::free(t);
    return FIRAS_ERR_NOMEM;
  }
  if (!m.v.empty()) std::memcpy(v, m.v.data(), m.v.size() * sizeof(double));
  if (!m.t.empty()) std::memcpy(t, m.t.data(), m.t.size() * sizeof(int));
  out->num_vertices = (int)nv;
  out->vertices = v;
  out->num_triangles = (int)nt;
  out->triangles = t;
  return FIRAS_OK;
}

bool valid_res(int r) { return r >= 8 && r <= 512; }

} // namespace

extern "C" {

firas_status_t firas_primitive_init(const firas_prim_spec_t *spec, firas_primitive_t *out)
{
  if (!spec || !out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (spec->type < FIRAS_PRIM_BOX || spec->type > FIRAS_PRIM_SUPERQUADRIC) return FIRAS_ERR_INVALID_ARG;
  if (!finite3(spec->pose.xyz) || !finite3(spec->pose.rpy) || !valid_size(spec)) return FIRAS_ERR_INVALID_ARG;
  if (spec->type == FIRAS_PRIM_SUPERQUADRIC)
    for (int i = 0; i < 3; i++)
      if (!std::isfinite(spec->exponents[i]) || !(spec->exponents[i] >= 2)) return FIRAS_ERR_INVALID_ARG;
  out->type = spec->type;
  firas_rpy_to_matrix(spec->pose.rpy, out->R);
  for (int i = 0; i < 3; i++) {
    out->p[i] = spec->pose.xyz[i];
    out->size[i] = spec->size[i];
  }
  const double *sz = spec->size;
  switch (spec->type) {
  case FIRAS_PRIM_BOX: {
    // corners on the envelope: sum (a_i / s_i)^8 = 1 with one scale for all
    double lam = std::pow(3.0, 1.0 / 8);
    for (int i = 0; i < 3; i++) {
      out->axes[i] = lam * sz[i];
      out->exponents[i] = 8;
    }
    break;
  }
  case FIRAS_PRIM_CYLINDER: {
    double lam = cylinder_scale();
    out->axes[0] = out->axes[1] = lam * sz[0];
    out->axes[2] = lam * sz[1];
    out->exponents[0] = out->exponents[1] = 2;
    out->exponents[2] = 8;
    break;
  }
  case FIRAS_PRIM_CONE: {
    double sr = sz[0], szz = sz[1], ez = 2, oz = -sz[1] / 2;
    cone_envelope(sz[0], sz[1], &sr, &szz, &ez, &oz);
    out->axes[0] = out->axes[1] = sr;
    out->axes[2] = szz;
    out->exponents[0] = out->exponents[1] = 2;
    out->exponents[2] = ez;
    out->offset[2] = oz;
    break;
  }
  case FIRAS_PRIM_SPHERE:
    for (int i = 0; i < 3; i++) {
      out->size[i] = sz[0];
      out->axes[i] = sz[0];
      out->exponents[i] = 2;
    }
    break;
  case FIRAS_PRIM_ELLIPSOID:
    for (int i = 0; i < 3; i++) {
      out->axes[i] = sz[i];
      out->exponents[i] = 2;
    }
    break;
  case FIRAS_PRIM_SUPERQUADRIC:
    for (int i = 0; i < 3; i++) {
      out->axes[i] = sz[i];
      out->exponents[i] = spec->exponents[i];
    }
    break;
  }
  return FIRAS_OK;
}

double firas_primitive_f(const firas_primitive_t *prim, const double x[3], double grad[3])
{
  if (!prim || !x || !finite3(x)) {
    if (grad) grad[0] = grad[1] = grad[2] = 0;
    return prim && x ? kTermMax : 0.0;
  }
  Vec3 gl;
  double f = env_local(prim, to_local(prim, x), grad ? &gl : nullptr);
  if (grad) to_world_dir(prim, gl, grad);
  return f;
}

double firas_primitive_distance(const firas_primitive_t *prim, const double x[3], double grad[3])
{
  if (!prim || !x || !finite3(x)) {
    if (grad) grad[0] = grad[1] = grad[2] = 0;
    return prim && x ? kFar : 0.0;
  }
  Vec3 gl;
  double d = sd_local(prim, to_local(prim, x), &gl);
  if (grad) to_world_dir(prim, gl, grad);
  return d;
}

double firas_primitive_f0(const firas_primitive_t *prim, double influence_m)
{
  if (!prim || !std::isfinite(influence_m) || !(influence_m > 0)) return 0.0;
  return f0_outer(prim, std::min(influence_m, kFar));
}

firas_status_t firas_object_init(const firas_object_spec_t *spec, firas_object_t *out)
{
  if (!spec || !out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (spec->num_primitives < 1 || spec->num_primitives > FIRAS_MAX_OBJECT_PRIMS ||
      spec->num_voids < 0 || spec->num_voids > FIRAS_MAX_OBJECT_PRIMS ||
      !std::isfinite(spec->eta) || !(spec->eta > 0) || !std::isfinite(spec->influence) ||
      !(spec->influence > 0) ||
      (spec->contact != FIRAS_CONTACT_PHYSICAL && spec->contact != FIRAS_CONTACT_SENSED))
    return FIRAS_ERR_INVALID_ARG;
  for (int i = 0; i < spec->num_primitives; i++) {
    firas_status_t st = firas_primitive_init(&spec->primitives[i], &out->primitives[i]);
    if (st != FIRAS_OK) return st;
    out->f0[i] = f0_outer(&out->primitives[i], spec->influence);
  }
  for (int j = 0; j < spec->num_voids; j++) {
    firas_status_t st = firas_primitive_init(&spec->voids[j], &out->voids[j]);
    if (st != FIRAS_OK) return st;
    make_inner(&out->voids[j]);
    out->f0_void[j] = f0_inner(&out->voids[j], spec->influence);
  }
  out->num_primitives = spec->num_primitives;
  out->num_voids = spec->num_voids;
  out->eta = spec->eta;
  out->influence = spec->influence;
  out->contact = spec->contact;
  return FIRAS_OK;
}

double firas_object_distance(const firas_object_t *obj, const double x[3], double grad[3])
{
  if (grad) grad[0] = grad[1] = grad[2] = 0;
  if (!obj || !x || obj->num_primitives < 1) return kFar;
  // (union of primitives) minus (union of voids): max(min_i d_i, -min_j v_j)
  double dp = kInf, gp[3] = {0, 0, 1}, g[3];
  for (int i = 0; i < obj->num_primitives && i < FIRAS_MAX_OBJECT_PRIMS; i++) {
    double d = firas_primitive_distance(&obj->primitives[i], x, g);
    if (d < dp) {
      dp = d;
      std::memcpy(gp, g, sizeof g);
    }
  }
  double dv = kInf, gv[3] = {0, 0, 1};
  for (int j = 0; j < obj->num_voids && j < FIRAS_MAX_OBJECT_PRIMS; j++) {
    double d = firas_primitive_distance(&obj->voids[j], x, g);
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

firas_status_t firas_primitive_mesh(const firas_primitive_t *prim, int resolution, firas_mesh_t *out)
{
  if (!out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (!prim || !valid_res(resolution)) return FIRAS_ERR_INVALID_ARG;
  try {
    MeshBuf m;
    true_mesh_local(prim, resolution, m);
    return export_mesh(prim, m, out);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
}

firas_status_t firas_envelope_mesh(const firas_primitive_t *prim, double level, int resolution,
                                   firas_mesh_t *out)
{
  if (!out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (!prim || !valid_res(resolution) || !std::isfinite(level) || !(level > -1))
    return FIRAS_ERR_INVALID_ARG;
  try {
    MeshBuf m;
    SQ q = envelope_sq(prim);
    Vec3 o = Eigen::Map<const Vec3>(prim->offset);
    cube_surface(lattice_n(resolution), [&](const Vec3 &c) {
      Vec3 w = cube_dir(c);
      return Vec3(o + sq_radial(q, w, 1 + level) * w);
    }, m);
    return export_mesh(prim, m, out);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
}

firas_status_t firas_object_mesh(const firas_object_t *obj, int resolution, firas_mesh_t *out)
{
  if (!out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (!obj || !valid_res(resolution) || obj->num_primitives < 1 ||
      obj->num_primitives > FIRAS_MAX_OBJECT_PRIMS || obj->num_voids < 0 ||
      obj->num_voids > FIRAS_MAX_OBJECT_PRIMS)
    return FIRAS_ERR_INVALID_ARG;
  constexpr double eps = 1e-9; // m: a face flush with another surface is dropped
  try {
    MeshBuf all;
    int np = obj->num_primitives, nv = obj->num_voids;
    for (int s = 0; s < np + nv; s++) {
      bool is_void = s >= np;
      const firas_primitive_t *p = is_void ? &obj->voids[s - np] : &obj->primitives[s];
      MeshBuf m;
      true_mesh_local(p, resolution, m);
      Mat3 R = rot(p);
      Vec3 t = Eigen::Map<const Vec3>(p->p);
      std::vector<int> remap(m.v.size() / 3, -1);
      for (size_t k = 0; k < m.t.size(); k += 3) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < 3; a++) {
          int vi = m.t[k + a];
          c += R * Vec3(m.v[3 * vi], m.v[3 * vi + 1], m.v[3 * vi + 2]) + t;
        }
        c /= 3;
        bool keep;
        if (!is_void) {
          // outside every void, not inside another primitive
          keep = true;
          for (int j = 0; j < nv && keep; j++)
            keep = firas_primitive_distance(&obj->voids[j], c.data(), nullptr) > eps;
          for (int i = 0; i < np && keep; i++)
            if (i != s) keep = firas_primitive_distance(&obj->primitives[i], c.data(), nullptr) >= -eps;
        } else {
          // inside the material: inside some primitive, not inside another void
          keep = false;
          for (int i = 0; i < np && !keep; i++)
            keep = firas_primitive_distance(&obj->primitives[i], c.data(), nullptr) < -eps;
          for (int j = 0; j < nv && keep; j++)
            if (j != s - np) keep = firas_primitive_distance(&obj->voids[j], c.data(), nullptr) >= -eps;
        }
        if (!keep) continue;
        int id[3];
        for (int a = 0; a < 3; a++) {
          int vi = m.t[k + a];
          if (remap[vi] < 0)
            remap[vi] = all.add(R * Vec3(m.v[3 * vi], m.v[3 * vi + 1], m.v[3 * vi + 2]) + t);
          id[a] = remap[vi];
        }
        if (is_void)
          all.tri(id[0], id[2], id[1]); // turned inward: a cavity
        else
          all.tri(id[0], id[1], id[2]);
      }
    }
    return export_mesh(nullptr, all, out);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
}

void firas_mesh_free(firas_mesh_t *mesh)
{
  if (!mesh) return;
  std::free(mesh->vertices);
  std::free(mesh->triangles);
  std::memset(mesh, 0, sizeof *mesh);
}

} // extern "C"
