// The capsule around a link's collision geometry (capsule.h).
//
// One box, cylinder or sphere: the closed form of the least radius and,
// for it, the shortest segment (see capsule.h for why that order).
//
// A union: the axis line L is the principal direction of the geometry's
// points (box corners, points of the cylinders' rims, sphere poles, mesh
// vertices) through their centroid; the choice of L only shapes the fit,
// never its containment. For L, the radius is the farthest any element
// reaches from L, and the segment [t0, t1] on L the shortest such that
// every element lies within that radius of it. A point p at axial
// coordinate s and distance rho from L needs t1 >= s - sqrt(R^2 - rho^2)
// and t0 <= s + sqrt(R^2 - rho^2); a sphere (c, r) is inside iff its
// centre is within R - r of the segment; a box and a mesh iff their
// vertices are (the capsule is convex); a cylinder iff its two rim
// circles are, and over a circle (angle phi) the extremes of rho^2 and of
// s -+ sqrt(R^2 - rho^2) are at roots of trigonometric polynomials of
// degree 2 and 4 (rho^2 and s are of degree 2 and 1), found exactly as
// the eigenvalues of their companion matrices: no sampling.
#include "firas/capsule.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "firas/model.h"

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Cplx = std::complex<double>;

// Rounding of the closed forms and of the roots, covered by inflating the
// radius by this much relative to the geometry's size.
constexpr double SLACK = 1e-10;
constexpr int RIM_PCA_POINTS = 8; // per rim, for the direction only

struct Frame {
  Mat3 R;
  Vec3 t;
};

bool finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool valid(const firas_geom_t &g)
{
  if (!finite3(g.pose.xyz) || !finite3(g.pose.rpy)) return false;
  switch (g.kind) {
  case FIRAS_GEOM_BOX:
  case FIRAS_GEOM_CYLINDER:
  case FIRAS_GEOM_SPHERE: {
    int used = g.kind == FIRAS_GEOM_BOX ? 3 : g.kind == FIRAS_GEOM_CYLINDER ? 2 : 1;
    for (int i = 0; i < used; ++i)
      if (!(std::isfinite(g.size[i]) && g.size[i] > 0)) return false;
    return true;
  }
  case FIRAS_GEOM_MESH:
    if (g.vertices == nullptr || g.num_vertices == 0) return false;
    for (size_t i = 0; i < g.num_vertices; ++i)
      if (!finite3(g.vertices + 3 * i)) return false;
    return true;
  }
  return false;
}

Frame frame_of(const firas_geom_t &g)
{
  RowMat3 R;
  firas_rpy_to_matrix(g.pose.rpy, R.data());
  return {Mat3(R), Vec3(g.pose.xyz[0], g.pose.xyz[1], g.pose.xyz[2])};
}

// Calls f(point) for each vertex of a box or mesh, in the link frame.
template <class F> void for_each_vertex(const firas_geom_t &g, const Frame &fr, F f)
{
  if (g.kind == FIRAS_GEOM_BOX) {
    for (int k = 0; k < 8; ++k) {
      Vec3 c((k & 1 ? 1 : -1) * g.size[0], (k & 2 ? 1 : -1) * g.size[1],
             (k & 4 ? 1 : -1) * g.size[2]);
      f(Vec3(fr.R * c + fr.t));
    }
  } else if (g.kind == FIRAS_GEOM_MESH) {
    for (size_t i = 0; i < g.num_vertices; ++i)
      f(Vec3(fr.R * Eigen::Map<const Vec3>(g.vertices + 3 * i) + fr.t));
  }
}

// ---- trigonometric polynomials: f(phi) = sum_k F[k+N] e^{i k phi} ---------

template <int N> struct Trig {
  Cplx F[2 * N + 1] = {};
  void add_cos(int k, double a) { F[N + k] += a / 2; F[N - k] += a / 2; }
  void add_sin(int k, double b) { F[N + k] += Cplx(0, -b / 2); F[N - k] += Cplx(0, b / 2); }
  Trig derivative() const
  {
    Trig d;
    for (int k = -N; k <= N; ++k) d.F[N + k] = Cplx(0, k) * F[N + k];
    return d;
  }
  double operator()(double phi) const
  {
    Cplx s = 0;
    for (int k = -N; k <= N; ++k) s += F[N + k] * std::polar(1.0, k * phi);
    return s.real();
  }
};

template <int A, int B> Trig<A + B> product(const Trig<A> &x, const Trig<B> &y)
{
  Trig<A + B> p;
  for (int i = -A; i <= A; ++i)
    for (int j = -B; j <= B; ++j) p.F[A + B + i + j] += x.F[A + i] * y.F[B + j];
  return p;
}

template <int A, int B> Trig<(A > B ? A : B)> sum(const Trig<A> &x, double wx,
                                                 const Trig<B> &y, double wy)
{
  constexpr int M = A > B ? A : B;
  Trig<M> s;
  for (int i = -A; i <= A; ++i) s.F[M + i] += wx * x.F[A + i];
  for (int j = -B; j <= B; ++j) s.F[M + j] += wy * y.F[B + j];
  return s;
}

// Appends to phis the angles of the roots of f (z^N f as a polynomial in
// z = e^{i phi}; every real root is on the unit circle, others only add
// candidates). Returns the new count. An f that is zero adds nothing.
template <int N> int root_angles(const Trig<N> &f, double *phis, int n)
{
  double big = 0;
  for (const Cplx &c : f.F) big = std::fmax(big, std::abs(c));
  if (big == 0) return n;
  int lo = 0, hi = 2 * N; // lowest and highest power of z kept
  while (hi > lo && std::abs(f.F[hi]) <= 1e-14 * big) --hi;
  while (lo < hi && std::abs(f.F[lo]) <= 1e-14 * big) ++lo;
  int deg = hi - lo;
  if (deg == 0) return n;
  Eigen::Matrix<Cplx, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * N, 2 * N> C(deg, deg);
  C.setZero();
  for (int i = 1; i < deg; ++i) C(i, i - 1) = 1;
  for (int i = 0; i < deg; ++i) C(i, deg - 1) = -f.F[lo + i] / f.F[hi];
  Eigen::ComplexEigenSolver<decltype(C)> es(C, false);
  for (int i = 0; i < deg; ++i) phis[n++] = std::arg(es.eigenvalues()[i]);
  return n;
}

// A rim circle, relative to the line (o, d): the point at angle phi is
// c + u cos phi + v sin phi; s(phi) its axial coordinate, rho2(phi) its
// squared distance from the line.
struct Rim {
  Trig<1> s;
  Trig<2> rho2;
};

Rim rim_on_line(const Vec3 &c, const Vec3 &u, const Vec3 &v, const Vec3 &o, const Vec3 &d)
{
  Vec3 w = c - o;
  double sc = w.dot(d), al = u.dot(d), be = v.dot(d);
  Vec3 wp = w - sc * d, a = u - al * d, b = v - be * d;
  Rim r;
  r.s.F[1] = sc;
  r.s.add_cos(1, al);
  r.s.add_sin(1, be);
  r.rho2.F[2] = wp.squaredNorm() + (a.squaredNorm() + b.squaredNorm()) / 2;
  r.rho2.add_cos(1, 2 * wp.dot(a));
  r.rho2.add_sin(1, 2 * wp.dot(b));
  r.rho2.add_cos(2, (a.squaredNorm() - b.squaredNorm()) / 2);
  r.rho2.add_sin(2, a.dot(b));
  return r;
}

// Candidate angles where s or rho2 may be extreme (with fixed ones, which
// cover the degenerate polynomials that vanish).
int base_angles(const Rim &r, double *phis)
{
  const double q = std::atan2(1.0, 1.0);
  int n = 0;
  for (int k = 0; k < 4; ++k) phis[n++] = 2 * q * k;
  Trig<1> ds = r.s.derivative();
  return root_angles(ds, phis, n);
}

double rim_max_rho2(const Rim &r)
{
  double phis[16];
  int n = base_angles(r, phis);
  n = root_angles(r.rho2.derivative(), phis, n);
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::fmax(m, r.rho2(phis[i]));
  return m;
}

// The rim's needs on the segment ends for radius R: t1 >= max s - sqrt(R^2
// - rho2), t0 <= min s + sqrt(R^2 - rho2). Both extremes are at roots of
// 4 s'^2 (R^2 - rho2) - (rho2')^2 (or where s' = 0, or fixed angles).
void rim_ends(const Rim &r, double R2, double *t0, double *t1)
{
  Trig<1> ds = r.s.derivative();
  Trig<2> drho = r.rho2.derivative();
  Trig<0> R2c;
  R2c.F[0] = R2;
  Trig<2> gap = sum(R2c, 1.0, r.rho2, -1.0);
  Trig<4> q = sum(product(product(ds, ds), gap), 4.0, product(drho, drho), -1.0);
  double phis[16];
  int n = base_angles(r, phis);
  n = root_angles(q, phis, n);
  for (int i = 0; i < n; ++i) {
    double s = r.s(phis[i]), h = std::sqrt(std::fmax(0.0, R2 - r.rho2(phis[i])));
    *t1 = std::fmax(*t1, s - h);
    *t0 = std::fmin(*t0, s + h);
  }
}

// The two rims of a cylinder: centre, and the two radius vectors.
void cylinder_rims(const firas_geom_t &g, const Frame &fr, Vec3 c[2], Vec3 *u, Vec3 *v)
{
  c[0] = fr.t + fr.R.col(2) * g.size[1];
  c[1] = fr.t - fr.R.col(2) * g.size[1];
  *u = fr.R.col(0) * g.size[0];
  *v = fr.R.col(1) * g.size[0];
}

// ---- the axis line ----------------------------------------------------------

struct Moments {
  Vec3 ref = Vec3::Zero(), sum = Vec3::Zero();
  Mat3 sq = Mat3::Zero();
  double n = 0;
  void add(const Vec3 &p)
  {
    if (n == 0) ref = p; // shifted sums, for precision far from the origin
    Vec3 x = p - ref;
    sum += x;
    sq += x * x.transpose();
    n += 1;
  }
};

void add_element_points(const firas_geom_t &g, const Frame &fr, Moments *m)
{
  if (g.kind == FIRAS_GEOM_SPHERE) {
    for (int k = 0; k < 6; ++k)
      m->add(fr.t + (k & 1 ? 1 : -1) * g.size[0] * Mat3::Identity().col(k / 2));
  } else if (g.kind == FIRAS_GEOM_CYLINDER) {
    Vec3 c[2], u, v;
    cylinder_rims(g, fr, c, &u, &v);
    for (int e = 0; e < 2; ++e)
      for (int k = 0; k < RIM_PCA_POINTS; ++k) {
        double phi = 2 * M_PI * k / RIM_PCA_POINTS;
        m->add(c[e] + std::cos(phi) * u + std::sin(phi) * v);
      }
  } else {
    for_each_vertex(g, fr, [m](const Vec3 &p) { m->add(p); });
  }
}

// The principal direction d through the centroid o; *size bounds the
// points' spread (for the slack).
void principal_line(const firas_geom_t *geom, size_t n, Vec3 *o, Vec3 *d, double *size)
{
  Moments m;
  for (size_t i = 0; i < n; ++i) add_element_points(geom[i], frame_of(geom[i]), &m);
  Vec3 mean = m.sum / m.n;
  Mat3 cov = m.sq / m.n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  *d = es.eigenvectors().col(2).normalized(); // eigenvalues ascending
  *o = m.ref + mean;
  *size = std::sqrt(std::fmax(0.0, cov.trace())) + m.ref.norm() + mean.norm();
}

// ---- the union --------------------------------------------------------------

// The farthest any element reaches from the line (o, d), m.
double union_radius(const firas_geom_t *geom, size_t n, const Vec3 &o, const Vec3 &d)
{
  Mat3 P = Mat3::Identity() - d * d.transpose();
  double R = 0;
  for (size_t i = 0; i < n; ++i) {
    const firas_geom_t &g = geom[i];
    Frame fr = frame_of(g);
    if (g.kind == FIRAS_GEOM_SPHERE) {
      R = std::fmax(R, (P * (fr.t - o)).norm() + g.size[0]);
    } else if (g.kind == FIRAS_GEOM_CYLINDER) {
      Vec3 c[2], u, v;
      cylinder_rims(g, fr, c, &u, &v);
      for (int e = 0; e < 2; ++e)
        R = std::fmax(R, std::sqrt(rim_max_rho2(rim_on_line(c[e], u, v, o, d))));
    } else {
      for_each_vertex(g, fr, [&](const Vec3 &p) { R = std::fmax(R, (P * (p - o)).norm()); });
    }
  }
  return R;
}

void point_ends(double s, double rho, double R, double *t0, double *t1)
{
  double h = std::sqrt(std::fmax(0.0, R * R - rho * rho));
  *t1 = std::fmax(*t1, s - h);
  *t0 = std::fmin(*t0, s + h);
}

void union_ends(const firas_geom_t *geom, size_t n, const Vec3 &o, const Vec3 &d,
                double R, double *t0, double *t1)
{
  Mat3 P = Mat3::Identity() - d * d.transpose();
  *t0 = INFINITY;
  *t1 = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    const firas_geom_t &g = geom[i];
    Frame fr = frame_of(g);
    if (g.kind == FIRAS_GEOM_SPHERE) {
      Vec3 w = fr.t - o;
      point_ends(w.dot(d), (P * w).norm(), std::fmax(0.0, R - g.size[0]), t0, t1);
    } else if (g.kind == FIRAS_GEOM_CYLINDER) {
      Vec3 c[2], u, v;
      cylinder_rims(g, fr, c, &u, &v);
      for (int e = 0; e < 2; ++e) rim_ends(rim_on_line(c[e], u, v, o, d), R * R, t0, t1);
    } else {
      for_each_vertex(g, fr, [&](const Vec3 &p) {
        Vec3 w = p - o;
        point_ends(w.dot(d), (P * w).norm(), R, t0, t1);
      });
    }
  }
}

void set_capsule(const Vec3 &a, const Vec3 &b, double radius, firas_capsule_t *out)
{
  for (int k = 0; k < 3; ++k) {
    out->a[k] = a[k];
    out->b[k] = b[k];
  }
  out->radius = radius;
}

void capsule_of_union(const firas_geom_t *geom, size_t n, firas_capsule_t *out)
{
  Vec3 o, d;
  double size;
  principal_line(geom, n, &o, &d, &size);
  double R = union_radius(geom, n, o, d);
  double t0, t1;
  union_ends(geom, n, o, d, R, &t0, &t1);
  // t1 < t0: all of it fits in a ball of radius R about any point between.
  if (t1 < t0) t0 = t1 = (t0 + t1) / 2;
  set_capsule(o + t0 * d, o + t1 * d, R + SLACK * (R + size), out);
}

// ---- one primitive ----------------------------------------------------------

void capsule_of_primitive(const firas_geom_t &g, firas_capsule_t *out)
{
  Frame fr = frame_of(g);
  if (g.kind == FIRAS_GEOM_SPHERE) {
    set_capsule(fr.t, fr.t, g.size[0] * (1 + SLACK), out);
    return;
  }
  // The least radius: about the axis (cylinder) or the longest edge (box);
  // the segment then has to reach the end faces.
  int axis = 2;
  double radius = g.size[0], half = g.size[1];
  if (g.kind == FIRAS_GEOM_BOX) {
    axis = 0;
    for (int k = 1; k < 3; ++k)
      if (g.size[k] > g.size[axis]) axis = k;
    double a = g.size[(axis + 1) % 3], b = g.size[(axis + 2) % 3];
    radius = std::hypot(a, b);
    half = g.size[axis];
  }
  Vec3 e = fr.R.col(axis) * half;
  set_capsule(fr.t - e, fr.t + e, radius * (1 + SLACK), out);
}

} // namespace

extern "C" firas_status_t firas_capsule_around(const firas_geom_t *geom, size_t n,
                                               firas_capsule_t *out)
{
  if (geom == nullptr || out == nullptr || n == 0) return FIRAS_ERR_INVALID_ARG;
  for (size_t i = 0; i < n; ++i)
    if (!valid(geom[i])) return FIRAS_ERR_INVALID_ARG;
  if (n == 1 && geom[0].kind != FIRAS_GEOM_MESH)
    capsule_of_primitive(geom[0], out);
  else
    capsule_of_union(geom, n, out);
  return FIRAS_OK;
}
