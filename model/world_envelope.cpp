// The envelopes (world.h: firas_primitive_f): their superquadric parameters
// per shape, and the influence levels f0 (firas_primitive_f0), found by a
// maximisation over the unit sphere. Allocation-free and exception-free.
#include "world_internal.hpp"

#include <algorithm>
#include <cmath>

namespace firas_world {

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

// ---- maximisation over the unit sphere ----------------------------------

// Max of F(n) over unit n: a cube-map grid (6 x N x N cell centres, plus the
// 6 axes and 8 diagonals), then a pattern search (in the tangent plane) from
// the best few samples down to 1e-11 rad.
template <class F>
double sphere_max(F &&fn)
{
  constexpr int N = 32, K = 6;
  // The compass searches below took at most 4,336 evaluations for any f0
  // of the shipped scenes and tests, 1.2e5 for a 10 m pole 10 cm thick and
  // 4.5e5 for a 3 m by 1 mm rod (measured). One that has not converged
  // after 10^6, about 0.4 s (a 100 m by 0.1 mm superquadric, whose
  // envelope's values reach 1e24 so that a step's "gain" is rounding), is
  // given up rather than searched for minutes: NaN, which f0_outer and
  // f0_inner pass on and firas_object_init refuses.
  constexpr long kMaxEvals = 1000000;
  long evals = 0;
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
    // Compass search with expansion: a step that gains is doubled for the
    // next (up to the grid's spacing), one that does not is halved. Without
    // the doubling, following a long thin ridge (an elongated shape: a 21 m
    // by 5 cm superquadric took 1.5 s) costs its length over the step.
    const double step0 = step;
    while (step > 1e-11) {
      bool moved = false;
      if ((evals += 8) > kMaxEvals) return kNaN;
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
      step = moved ? std::min(step0, 2 * step) : 0.5 * step;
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
  return m + kF0Margin * (1 + std::fabs(m)); // NaN stays NaN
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
    if (std::isnan(m)) return m; // not converged (std::min would hide it)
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
    if (!(s->size[i] > 0 && s->size[i] <= FIRAS_MAX_PRIM_SIZE)) return false;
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

void set_envelope(const firas_prim_spec_t *spec, firas_primitive_t *out)
{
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
}

} // namespace firas_world

using namespace firas_world;

extern "C" {

double firas_primitive_f(const firas_primitive_t *prim, const double x[3], double grad[3])
{
  double none;
  if (no_point(prim, x, grad, kTermMax, &none)) return none;
  Vec3 gl;
  double f = env_local(prim, to_local(prim, x), grad ? &gl : nullptr);
  if (grad) to_world_dir(prim, gl, grad);
  return f;
}

double firas_primitive_f0(const firas_primitive_t *prim, double influence_m)
{
  if (!prim || !std::isfinite(influence_m) || !(influence_m > 0)) return 0.0;
  double f0 = f0_outer(prim, std::min(influence_m, kFar));
  return std::isnan(f0) ? 0.0 : f0;
}

} // extern "C"
