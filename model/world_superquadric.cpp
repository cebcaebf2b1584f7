// The superquadric sum_i |x_i/a_i|^e_i = 1: the true shape of spheres,
// ellipsoids and superquadrics, and every envelope (world_internal.hpp).
// Allocation-free and exception-free.
#include "world_internal.hpp"

#include <algorithm>
#include <cmath>

namespace firas_world {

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

} // namespace firas_world
