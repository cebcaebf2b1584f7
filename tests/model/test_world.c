/* model/world: envelopes f and their gradients, true signed distances, the
 * influence levels f0, objects with voids, and meshes, for every primitive
 * type, against finite differences, closed-form values and geometric
 * properties (containment, closedness, orientation). Prints the measured
 * envelope gaps and influence reaches quoted in docs/world.md. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firas/world.h"

extern long alloc_counter;

/* ---- the shapes under test --------------------------------------------- */

enum { NSHAPES = 9 };
static const char *shape_name[NSHAPES] = {
    "box",       "cylinder",     "cone",          "sphere",       "ellipsoid",
    "superquadric", "flat box", "slender cone", "squat cone"};

static firas_prim_spec_t shape_spec(int k)
{
  firas_prim_spec_t s;
  memset(&s, 0, sizeof s);
  const double xyz[3] = {0.4, -0.2, 0.3}, rpy[3] = {0.3, -0.5, 1.1};
  memcpy(s.pose.xyz, xyz, sizeof xyz);
  memcpy(s.pose.rpy, rpy, sizeof rpy);
  switch (k) {
  case 0: s.type = FIRAS_PRIM_BOX; s.size[0] = 0.3; s.size[1] = 0.2; s.size[2] = 0.1; break;
  case 1: s.type = FIRAS_PRIM_CYLINDER; s.size[0] = 0.15; s.size[1] = 0.25; break;
  case 2: s.type = FIRAS_PRIM_CONE; s.size[0] = 0.2; s.size[1] = 0.3; break;
  case 3: s.type = FIRAS_PRIM_SPHERE; s.size[0] = s.size[1] = s.size[2] = 0.2; break;
  case 4: s.type = FIRAS_PRIM_ELLIPSOID; s.size[0] = 0.3; s.size[1] = 0.15; s.size[2] = 0.1; break;
  case 5:
    s.type = FIRAS_PRIM_SUPERQUADRIC;
    s.size[0] = 0.25; s.size[1] = 0.2; s.size[2] = 0.15;
    s.exponents[0] = 2.5; s.exponents[1] = 4; s.exponents[2] = 8;
    break;
  case 6: s.type = FIRAS_PRIM_BOX; s.size[0] = 0.5; s.size[1] = 0.4; s.size[2] = 0.02; break;
  case 7: s.type = FIRAS_PRIM_CONE; s.size[0] = 0.05; s.size[1] = 0.4; break;
  default: s.type = FIRAS_PRIM_CONE; s.size[0] = 0.4; s.size[1] = 0.1; break;
  }
  return s;
}

static firas_primitive_t P;
static double scale; /* largest half-extent, m */

static void make(int k)
{
  firas_prim_spec_t s = shape_spec(k);
  ck_assert_int_eq(firas_primitive_init(&s, &P), FIRAS_OK);
  scale = fmax(s.size[0], fmax(s.size[1], s.size[2]));
  srand48(77 + k);
}

static void to_world(const double l[3], double w[3])
{
  for (int i = 0; i < 3; i++)
    w[i] = P.p[i] + P.R[3 * i] * l[0] + P.R[3 * i + 1] * l[1] + P.R[3 * i + 2] * l[2];
}

static void rand_unit(double u[3])
{
  double n;
  do {
    for (int i = 0; i < 3; i++) u[i] = 2 * drand48() - 1;
    n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  } while (n < 1e-3 || n > 1);
  for (int i = 0; i < 3; i++) u[i] /= n;
}

/* A random world point within `spread` x the shape's half-extents (local box). */
static void rand_point(double spread, double w[3])
{
  double l[3];
  for (int i = 0; i < 3; i++) l[i] = (2 * drand48() - 1) * spread * scale;
  to_world(l, w);
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* World point on the ray from the envelope centre along local direction u
 * where f = level (bisection). */
static void ray_level(const firas_primitive_t *p, const double u[3], double level, double w[3])
{
  double lo = 0, hi = scale, l[3];
  const firas_primitive_t saved = P;
  P = *p;
  for (;;) {
    for (int i = 0; i < 3; i++) l[i] = p->offset[i] + hi * u[i];
    to_world(l, w);
    if (firas_primitive_f(p, w, NULL) > level) break;
    hi *= 2;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
    double mid = 0.5 * (lo + hi);
    for (int i = 0; i < 3; i++) l[i] = p->offset[i] + mid * u[i];
    to_world(l, w);
    if (firas_primitive_f(p, w, NULL) > level) hi = mid;
    else lo = mid;
  }
  for (int i = 0; i < 3; i++) l[i] = p->offset[i] + lo * u[i];
  to_world(l, w);
  P = saved;
}

/* ---- envelope ----------------------------------------------------------- */

START_TEST(f_gradient_matches_finite_differences)
{
  make(_i);
  double worst = 0;
  for (int n = 0; n < 400; n++) {
    double x[3], g[3];
    rand_point(2.0, x);
    double f = firas_primitive_f(&P, x, g);
    ck_assert(isfinite(f));
    double h = 1e-6 * scale;
    for (int i = 0; i < 3; i++) {
      double xp[3], xm[3];
      memcpy(xp, x, sizeof xp);
      memcpy(xm, x, sizeof xm);
      xp[i] += h;
      xm[i] -= h;
      double fd = (firas_primitive_f(&P, xp, NULL) - firas_primitive_f(&P, xm, NULL)) / (2 * h);
      double err = fabs(fd - g[i]) / (1 + norm3(g));
      if (err > worst) worst = err;
      ck_assert_msg(err < 1e-5, "%s: df/dx%d %g vs fd %g", shape_name[_i], i, g[i], fd);
    }
  }
  printf("world: %-12s grad f vs central differences: worst relative error %.1e\n",
         shape_name[_i], worst);
}
END_TEST

START_TEST(f_sign_inside_on_outside)
{
  make(_i);
  double c[3], x[3], u[3];
  /* envelope centre: f = -1 exactly */
  to_world(P.offset, c);
  ck_assert_double_eq_tol(firas_primitive_f(&P, c, NULL), -1.0, 1e-12);
  /* beyond every semi-axis: outside; on the rays' level 0: f = 0 */
  for (int n = 0; n < 200; n++) {
    rand_unit(u);
    double l[3];
    for (int i = 0; i < 3; i++) l[i] = P.offset[i] + 1.01 * u[i] * norm3(P.axes);
    to_world(l, x);
    ck_assert(firas_primitive_f(&P, x, NULL) > 0);
    for (int i = 0; i < 3; i++) l[i] = P.offset[i] + 0.5 * u[i] * fmin(P.axes[0], fmin(P.axes[1], P.axes[2]));
    to_world(l, x);
    ck_assert(firas_primitive_f(&P, x, NULL) < 0);
  }
}
END_TEST

/* The true surface lies inside the envelope (f <= 0 on it), and the largest
 * distance from the envelope to the true surface is measured and printed. */
START_TEST(envelope_contains_true_shape)
{
  make(_i);
  firas_mesh_t m;
  ck_assert_int_eq(firas_primitive_mesh(&P, 128, &m), FIRAS_OK);
  double fmax = -1;
  for (int v = 0; v < m.num_vertices; v++) {
    double f = firas_primitive_f(&P, &m.vertices[3 * v], NULL);
    if (f > fmax) fmax = f;
  }
  firas_mesh_free(&m);
  ck_assert_msg(fmax <= 1e-12, "%s: true surface outside the envelope, f = %g", shape_name[_i], fmax);
  /* random true-surface points: x - d grad(d) from random points */
  for (int n = 0; n < 2000; n++) {
    double x[3], g[3], y[3];
    rand_point(1.5, x);
    double d = firas_primitive_distance(&P, x, g);
    for (int i = 0; i < 3; i++) y[i] = x[i] - d * g[i];
    ck_assert_msg(firas_primitive_f(&P, y, NULL) <= 1e-9, "%s: f = %g on the surface",
                  shape_name[_i], firas_primitive_f(&P, y, NULL));
  }
  /* gap: points of the envelope (f = 0) and their distance to the shape */
  double gap = 0;
  for (int n = 0; n < 20000; n++) {
    double u[3], w[3];
    rand_unit(u);
    ray_level(&P, u, 0.0, w);
    double d = firas_primitive_distance(&P, w, NULL);
    ck_assert(d >= -1e-9);
    if (d > gap) gap = d;
  }
  printf("world: %-12s envelope axes (%.4g %.4g %.4g) exponents (%g %g %g) offset z %.4g; "
         "max gap envelope-true surface %.4f m = %.1f%% of the largest half-extent\n",
         shape_name[_i], P.axes[0], P.axes[1], P.axes[2], P.exponents[0], P.exponents[1],
         P.exponents[2], P.offset[2], gap, 100 * gap / scale);
  if (P.type == FIRAS_PRIM_SPHERE || P.type == FIRAS_PRIM_ELLIPSOID ||
      P.type == FIRAS_PRIM_SUPERQUADRIC)
    ck_assert(gap < 1e-9);
  else
    ck_assert(gap > 0 && gap < 0.6 * scale);
}
END_TEST

/* ---- true distance ------------------------------------------------------ */

static void check_d(const double l[3], double expect)
{
  double x[3], g[3];
  to_world(l, x);
  double d = firas_primitive_distance(&P, x, g);
  ck_assert_msg(fabs(d - expect) < 1e-12, "distance at local (%g %g %g) = %.15g, expected %.15g",
                l[0], l[1], l[2], d, expect);
  ck_assert_double_eq_tol(norm3(g), 1.0, 1e-12);
  if (expect > 0) ck_assert(firas_primitive_f(&P, x, NULL) > -1);
}

START_TEST(distance_known_points)
{
  /* box 0.3 x 0.2 x 0.1 */
  make(0);
  check_d((double[3]){0, 0, 0}, -0.1);
  check_d((double[3]){0.25, 0, 0}, -0.05);
  check_d((double[3]){0.5, 0, 0}, 0.2);
  check_d((double[3]){0.3, 0.05, 0.02}, 0);
  check_d((double[3]){0.4, 0.3, 0.2}, sqrt(0.03));
  check_d((double[3]){-0.4, 0.3, 0}, sqrt(0.02));
  ck_assert(firas_primitive_f(&P, P.p, NULL) < 0);
  /* cylinder r 0.15, half height 0.25 */
  make(1);
  check_d((double[3]){0.3, 0, 0}, 0.15);
  check_d((double[3]){0, 0, 0.35}, 0.1);
  check_d((double[3]){0.25 * cos(1), 0.25 * sin(1), -0.35}, hypot(0.1, 0.1));
  check_d((double[3]){0, 0, 0}, -0.15);
  check_d((double[3]){0, 0, 0.2}, -0.05);
  check_d((double[3]){0, 0.15, 0.1}, 0);
  /* cone r 0.2, half height 0.3, apex at +z */
  make(2);
  double L = sqrt(0.6 * 0.6 + 0.2 * 0.2), nr = 0.6 / L, nz = 0.2 / L;
  check_d((double[3]){0, 0, 0.5}, 0.2);
  check_d((double[3]){0, 0, -0.4}, 0.1);
  check_d((double[3]){0, 0, 0}, -0.06 / L);
  check_d((double[3]){0.3, 0, -0.4}, hypot(0.1, 0.1));
  check_d((double[3]){0, 0.1 + 0.05 * nr, 0.05 * nz}, 0.05);
  check_d((double[3]){0.1 - 0.02 * nr, 0, -0.02 * nz}, -0.02);
  check_d((double[3]){0.1, 0, 0}, 0);
  check_d((double[3]){0.05, 0, -0.28}, -0.02);
  /* sphere r 0.2 */
  make(3);
  check_d((double[3]){0.5, 0, 0}, 0.3);
  check_d((double[3]){0, 0, 0}, -0.2);
  check_d((double[3]){0.1, -0.1, 0.1}, sqrt(0.03) - 0.2);
  /* ellipsoid, superquadric: on-axis points outside */
  for (int k = 4; k <= 5; k++) {
    make(k);
    check_d((double[3]){P.size[0] + 0.1, 0, 0}, 0.1);
    check_d((double[3]){0, -P.size[1] - 0.07, 0}, 0.07);
    check_d((double[3]){0, 0, P.size[2] + 0.2}, 0.2);
    check_d((double[3]){0, 0, -P.size[2]}, 0);
  }
}
END_TEST

/* An ellipsoid / superquadric with equal axes and exponents 2 is a sphere:
 * the iterative distance must equal |x| - r. */
/* The cylinder's and the cone's closed forms as they were before the tick's
 * hypot calls were cut (model/world_distance.cpp: rect_sd2, cone_sd2,
 * lift2), every hypot taken: the reference the shipped ones must equal bit
 * for bit (the control law's forces are identical, not close). */
static double ref_sgn(double v) { return v < 0 ? -1.0 : 1.0; }

static double ref_rect(double A, double B, double r, double z, double g[2])
{
  double qr = r - A, qz = fabs(z) - B, orr = fmax(qr, 0.0), oz = fmax(qz, 0.0);
  double out = hypot(orr, oz);
  if (out > 0) {
    g[0] = orr / out;
    g[1] = ref_sgn(z) * oz / out;
    return out;
  }
  g[0] = qr >= qz ? 1 : 0;
  g[1] = qr >= qz ? 0 : ref_sgn(z);
  return qr >= qz ? qr : qz;
}

static void ref_seg(double ar, double az, double br, double bz, double pr, double pz,
                    double *cr, double *cz)
{
  double dr = br - ar, dz = bz - az;
  double t = ((pr - ar) * dr + (pz - az) * dz) / (dr * dr + dz * dz);
  t = fmin(1.0, fmax(0.0, t));
  *cr = ar + t * dr;
  *cz = az + t * dz;
}

static double ref_cone(double R, double h, double r, double z, double g[2])
{
  double br, bz, sr, sz;
  ref_seg(0, -h, R, -h, r, z, &br, &bz);
  ref_seg(R, -h, 0, h, r, z, &sr, &sz);
  double db = hypot(r - br, z - bz), ds = hypot(r - sr, z - sz);
  int inside = z >= -h && r * 2 * h + R * z <= R * h, base = db <= ds;
  double d = base ? db : ds, cr = base ? br : sr, cz = base ? bz : sz;
  double L = hypot(2 * h, R);
  double s = inside ? -1.0 : 1.0;
  g[0] = d > 1e-300 ? s * (r - cr) / d : base ? 0.0 : 2 * h / L;
  g[1] = d > 1e-300 ? s * (z - cz) / d : base ? -1.0 : R / L;
  return inside ? -d : d;
}

/* Point k of the walk for shape (A, h): uniform near the shape, then on
 * the axis, beside the side, above the caps, on the surface and the rim. */
static void meridian_point(int k, double A, double h, double x[3])
{
  const double a = 2 * M_PI * drand48();
  double r = 2.5 * A * drand48(), z = 2.5 * h * (2 * drand48() - 1);
  switch (k % 6) {
  case 1: r = 0; z = k % 12 == 1 ? h : z; break; /* the axis, the apex */
  case 2: r = A * (1 + drand48()); z = h * (2 * drand48() - 1); break;
  case 3: r = A * drand48(); z = (drand48() < 0.5 ? -1 : 1) * h * (1 + drand48()); break;
  case 4: r = A; break;
  case 5: r = A; z = drand48() < 0.5 ? -h : h; break;
  }
  x[0] = r * cos(a);
  x[1] = r * sin(a);
  x[2] = z;
}

START_TEST(meridian_distances_bit_for_bit)
{
  for (int shape = 0; shape < 4; shape++) { /* cylinders, cones; both slender and squat */
    firas_prim_spec_t s;
    memset(&s, 0, sizeof s); /* at the origin, unrotated: local = world, bit for bit */
    s.type = shape < 2 ? FIRAS_PRIM_CYLINDER : FIRAS_PRIM_CONE;
    s.size[0] = shape % 2 ? 0.4 : 0.06;
    s.size[1] = shape % 2 ? 0.05 : 0.3;
    ck_assert_int_eq(firas_primitive_init(&s, &P), FIRAS_OK);
    srand48(123 + shape);
    for (int k = 0; k < 60000; k++) {
      double x[3], g[3], g2[2], gr[3];
      meridian_point(k, s.size[0], s.size[1], x);
      const double r = hypot(x[0], x[1]);
      double dr = shape < 2 ? ref_rect(s.size[0], s.size[1], r, x[2], g2)
                            : ref_cone(s.size[0], s.size[1], r, x[2], g2);
      gr[0] = r > 0 ? g2[0] * x[0] / r : g2[0];
      gr[1] = r > 0 ? g2[0] * x[1] / r : 0;
      gr[2] = g2[1];
      const double d = firas_primitive_distance(&P, x, g);
      /* == is bit for bit but for a zero's sign, which the frame's rotation
       * (to_world_dir, with 0 * terms) sets the same way before and after */
      ck_assert_msg(memcmp(&d, &dr, sizeof d) == 0 && g[0] == gr[0] && g[1] == gr[1] &&
                        g[2] == gr[2],
                    "%s at (%.17g %.17g %.17g): %.17g (%.17g %.17g %.17g), before "
                    "%.17g (%.17g %.17g %.17g)", shape < 2 ? "cylinder" : "cone", x[0], x[1],
                    x[2], d, g[0], g[1], g[2], dr, gr[0], gr[1], gr[2]);
    }
  }
}
END_TEST

START_TEST(iterative_distance_on_spheres)
{
  for (int t = 0; t < 2; t++) {
    firas_prim_spec_t s = shape_spec(t ? 5 : 4);
    s.size[0] = s.size[1] = s.size[2] = 0.2;
    s.exponents[0] = s.exponents[1] = s.exponents[2] = 2;
    ck_assert_int_eq(firas_primitive_init(&s, &P), FIRAS_OK);
    scale = 0.2;
    srand48(5);
    for (int n = 0; n < 500; n++) {
      double x[3], g[3];
      rand_point(3.0, x);
      double r = sqrt(pow(x[0] - P.p[0], 2) + pow(x[1] - P.p[1], 2) + pow(x[2] - P.p[2], 2));
      double d = firas_primitive_distance(&P, x, g);
      ck_assert_msg(fabs(d - (r - 0.2)) < 1e-9, "%g vs %g", d, r - 0.2);
    }
  }
}
END_TEST

/* Ellipsoid and superquadric distances: the foot point x - d grad lies on the
 * surface, grad is the surface normal there (a critical point of the
 * distance), and no surface sample (dense mesh) is nearer. */
START_TEST(iterative_distance_is_nearest_point)
{
  make(_i);
  firas_mesh_t m;
  ck_assert_int_eq(firas_primitive_mesh(&P, 256, &m), FIRAS_OK);
  double edge = 0; /* longest mesh edge: no surface point is further from a vertex */
  for (int t = 0; t < m.num_triangles; t++)
    for (int k = 0; k < 3; k++) {
      const double *a = &m.vertices[3 * m.triangles[3 * t + k]], *b = &m.vertices[3 * m.triangles[3 * t + (k + 1) % 3]];
      edge = fmax(edge, sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2)));
    }
  double worst_foot = 0, worst_par = 0;
  for (int n = 0; n < 300; n++) {
    double x[3], g[3], y[3], gf[3];
    rand_point(n % 2 ? 1.0 : 2.5, x);
    double d = firas_primitive_distance(&P, x, g);
    for (int i = 0; i < 3; i++) y[i] = x[i] - d * g[i];
    double fy = firas_primitive_f(&P, y, gf);
    double ng = norm3(gf);
    double par = 1 - (g[0] * gf[0] + g[1] * gf[1] + g[2] * gf[2]) / ng;
    worst_foot = fmax(worst_foot, fabs(fy));
    worst_par = fmax(worst_par, par);
    ck_assert_msg(fabs(fy) < 1e-8, "%s: foot point f = %g", shape_name[_i], fy);
    ck_assert_msg(par < 1e-8, "%s: grad not normal, 1 - cos = %g", shape_name[_i], par);
    double best = INFINITY;
    for (int v = 0; v < m.num_vertices; v++) {
      const double *p = &m.vertices[3 * v];
      double dd = sqrt(pow(x[0] - p[0], 2) + pow(x[1] - p[1], 2) + pow(x[2] - p[2], 2));
      if (dd < best) best = dd;
    }
    ck_assert_msg(fabs(d) <= best + 1e-12, "%s: a surface point is nearer (%g < %g)",
                  shape_name[_i], best, fabs(d));
    ck_assert_msg(best <= fabs(d) + edge, "%s: distance %g far below samples %g",
                  shape_name[_i], fabs(d), best);
  }
  firas_mesh_free(&m);
  printf("world: %-12s iterative distance: foot |f| <= %.1e, 1 - cos(normal) <= %.1e\n",
         shape_name[_i], worst_foot, worst_par);
}
END_TEST

/* The warm start (firas_primitive_distance_warm): equal bit for bit to the
 * cold call where it does not apply (box, cylinder, cone, sphere, points
 * inside); for ellipsoid and superquadric within 1e-9 m of the cold
 * distance, from a stale hint (random points) and along a walk (a point
 * moved a little per step, where the warm start must be taken), its
 * gradient the normal at its foot point (1 - cos < 1e-10). */
static void warm_vs_cold(const double x[3], firas_distance_hint_t *h, double *worst_d,
                         double *worst_par, int *warm)
{
  double gc[3], gw[3], gf[3], y[3];
  const double dc = firas_primitive_distance(&P, x, gc);
  const double dw = firas_primitive_distance_warm(&P, x, gw, h);
  const int smooth = P.type == FIRAS_PRIM_ELLIPSOID || P.type == FIRAS_PRIM_SUPERQUADRIC;
  if (!smooth || dc < 0) {
    ck_assert_msg(dc == dw && !memcmp(gc, gw, sizeof gc), "%s: warm %.17g != cold %.17g",
                  P.type == FIRAS_PRIM_BOX ? "box" : "shape", dw, dc);
    return;
  }
  *warm += h->valid == 2;
  *worst_d = fmax(*worst_d, fabs(dw - dc));
  ck_assert_msg(fabs(dw - dc) <= 1e-9, "warm %.17g vs cold %.17g", dw, dc);
  for (int i = 0; i < 3; i++) y[i] = x[i] - dw * gw[i];
  firas_primitive_f(&P, y, gf);
  const double par = 1 - (gw[0] * gf[0] + gw[1] * gf[1] + gw[2] * gf[2]) / norm3(gf);
  *worst_par = fmax(*worst_par, par);
  ck_assert_msg(par < 1e-10, "warm gradient not normal: 1 - cos = %g", par);
}

START_TEST(warm_distance_matches_cold)
{
  make(_i);
  firas_distance_hint_t h = {{0, 0, 0}, 0};
  double worst_d = 0, worst_par = 0, x[3];
  int warm = 0, walk_warm = 0;
  for (int n = 0; n < 400; n++) { /* stale hints: the previous random point's */
    rand_point(n % 2 ? 1.2 : 3.0, x);
    warm_vs_cold(x, &h, &worst_d, &worst_par, &warm);
  }
  for (int n = 0; n < 2000; n++) { /* a walk, 1e-3 of the size per step */
    if (n % 200 == 0) rand_point(2.0, x);
    for (int i = 0; i < 3; i++) x[i] += 1e-3 * scale * (2 * drand48() - 1);
    warm_vs_cold(x, &h, &worst_d, &worst_par, &walk_warm);
  }
  if (P.type == FIRAS_PRIM_ELLIPSOID || P.type == FIRAS_PRIM_SUPERQUADRIC) {
    ck_assert_msg(walk_warm > 1000, "%s: the warm start was taken %d times of 2000",
                  shape_name[_i], walk_warm);
    printf("world: %-12s warm distance: |warm - cold| <= %.1e m, 1 - cos(normal) <= %.1e; "
           "warm start taken %d/400 (random), %d/2000 (walk)\n",
           shape_name[_i], worst_d, worst_par, warm, walk_warm);
  }
}
END_TEST

/* NULL hint: the cold call exactly; NULL or non-finite input as the cold. */
START_TEST(warm_distance_arguments)
{
  make(4);
  double x[3] = {1, 2, 3}, g1[3], g2[3];
  firas_distance_hint_t h = {{NAN, 0, 0}, 1}; /* a garbage hint still answers */
  const double d = firas_primitive_distance(&P, x, g1);
  ck_assert(firas_primitive_distance_warm(&P, x, g2, NULL) == d && !memcmp(g1, g2, sizeof g1));
  ck_assert_double_eq_tol(firas_primitive_distance_warm(&P, x, g2, &h), d, 1e-9);
  ck_assert(firas_primitive_distance_warm(NULL, x, g2, &h) == 0);
  const double bad[3] = {NAN, 0, 0};
  ck_assert(firas_primitive_distance_warm(&P, bad, g2, &h) == 1e100);
  ck_assert(g2[0] == 0 && g2[1] == 0 && g2[2] == 0);
  firas_object_t obj;
  firas_object_spec_t os;
  memset(&os, 0, sizeof os);
  os.num_primitives = 1;
  os.primitives[0] = shape_spec(5);
  os.eta = 1;
  os.influence = 0.1;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_OK);
  firas_distance_hint_t hs[2 * FIRAS_MAX_OBJECT_PRIMS] = {{{0, 0, 0}, 0}};
  ck_assert(firas_object_distance_warm(&obj, x, g2, NULL) == firas_object_distance(&obj, x, g1));
  for (int k = 0; k < 3; k++)
    ck_assert_double_eq_tol(firas_object_distance_warm(&obj, x, g2, hs),
                            firas_object_distance(&obj, x, g1), 1e-9);
  ck_assert_int_eq(hs[0].valid, 2);
}
END_TEST

START_TEST(distance_gradient_matches_finite_differences)
{
  make(_i);
  int compared = 0;
  for (int n = 0; n < 600; n++) {
    double x[3], g[3];
    rand_point(2.0, x);
    double d = firas_primitive_distance(&P, x, g);
    ck_assert(isfinite(d));
    ck_assert_double_eq_tol(norm3(g), 1.0, 1e-9);
    double h = 1e-6 * scale, fd[3];
    int smooth = 1;
    for (int i = 0; i < 3 && smooth; i++) {
      double xp[3], xm[3];
      memcpy(xp, x, sizeof xp);
      memcpy(xm, x, sizeof xm);
      xp[i] += h;
      xm[i] -= h;
      double dp = firas_primitive_distance(&P, xp, NULL), dm = firas_primitive_distance(&P, xm, NULL);
      /* skip points on a ridge of the distance (the medial axis) */
      if (fabs((dp - d) - (d - dm)) > 1e-4 * h) smooth = 0;
      fd[i] = (dp - dm) / (2 * h);
    }
    if (!smooth) continue;
    compared++;
    for (int i = 0; i < 3; i++)
      ck_assert_msg(fabs(fd[i] - g[i]) < 1e-5, "%s: dd/dx%d %g vs fd %g", shape_name[_i], i, g[i], fd[i]);
  }
  ck_assert_int_gt(compared, 400);
}
END_TEST

/* ---- influence ---------------------------------------------------------- */

/* Every point within d of the true surface has f <= f0(d); on the level set
 * f = f0 every point is at least d away; f0 is continuous in d. */
START_TEST(f0_covers_the_influence_distance)
{
  make(_i);
  firas_mesh_t m;
  ck_assert_int_eq(firas_primitive_mesh(&P, 64, &m), FIRAS_OK);
  const double ds[3] = {0.02, 0.1, 0.4};
  for (int k = 0; k < 3; k++) {
    double d = ds[k], f0 = firas_primitive_f0(&P, d), fseen = -1;
    ck_assert(f0 > 0 && isfinite(f0));
    int kept = 0;
    for (int n = 0; n < 20000; n++) {
      /* around a random surface vertex, any direction, up to 1.2 d */
      const double *v = &m.vertices[3 * (lrand48() % m.num_vertices)];
      double u[3], x[3], g[3];
      rand_unit(u);
      double t = 1.2 * d * drand48();
      for (int i = 0; i < 3; i++) x[i] = v[i] + t * u[i];
      if (n % 4 == 0) { /* exactly at distance d along the normal */
        firas_primitive_distance(&P, v, g);
        for (int i = 0; i < 3; i++) x[i] = v[i] + d * g[i];
      }
      double sd = firas_primitive_distance(&P, x, NULL);
      if (sd > d) continue;
      kept++;
      double f = firas_primitive_f(&P, x, NULL);
      if (f > fseen) fseen = f;
      ck_assert_msg(f <= f0, "%s d=%g: f = %.12g > f0 = %.12g at distance %g", shape_name[_i], d, f,
                    f0, sd);
    }
    ck_assert_int_gt(kept, 5000);
    /* level set f = f0: distance >= d everywhere; the worst reach beyond d */
    double reach = 0, least = INFINITY;
    for (int n = 0; n < 4000; n++) {
      double u[3], w[3];
      rand_unit(u);
      ray_level(&P, u, f0, w);
      double sd = firas_primitive_distance(&P, w, NULL);
      reach = fmax(reach, sd);
      least = fmin(least, sd);
    }
    ck_assert_msg(least >= d * (1 - 1e-6) - 1e-9, "%s: f = f0 at distance %g < d = %g",
                  shape_name[_i], least, d);
    printf("world: %-12s d = %.2f m: f0 = %.6g; the zone f <= f0 reaches %.4f m (%.2f d) at "
           "worst, %.4f m at best; sampled max f within d = %.4g\n",
           shape_name[_i], d, f0, reach, reach / d, least, fseen);
    /* continuity and monotonicity */
    double a = firas_primitive_f0(&P, d * (1 + 1e-6)), b = firas_primitive_f0(&P, d * (1 + 1e-3));
    ck_assert(a >= f0 * (1 - 1e-9) && b > f0);
    ck_assert_msg(a - f0 <= 10 * (b - f0) * 1e-3 + 1e-9, "%s: f0 jumps", shape_name[_i]);
  }
  firas_mesh_free(&m);
}
END_TEST

/* As a void (inside a large box): the inner envelope lies inside the void,
 * and every point inside the void within d of its wall has -f <= f0_void. */
START_TEST(void_envelope_and_f0)
{
  firas_object_spec_t os;
  memset(&os, 0, sizeof os);
  os.num_primitives = 1;
  os.primitives[0].type = FIRAS_PRIM_BOX;
  memcpy(os.primitives[0].pose.xyz, (double[3]){0.4, -0.2, 0.3}, sizeof(double[3]));
  os.primitives[0].size[0] = os.primitives[0].size[1] = os.primitives[0].size[2] = 1.0;
  os.num_voids = 1;
  os.voids[0] = shape_spec(_i);
  os.eta = 1;
  os.influence = 0.05;
  static firas_object_t obj;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_OK);
  make(_i);
  P = obj.voids[0];
  const firas_primitive_t *V = &obj.voids[0];
  double f0v = obj.f0_void[0];
  ck_assert(f0v > 0 && f0v <= 1);
  /* inner envelope inside the void: f = 0 points have void distance <= 0 */
  double gap = 0;
  for (int n = 0; n < 5000; n++) {
    double u[3], w[3];
    rand_unit(u);
    ray_level(V, u, 0.0, w);
    double sd = firas_primitive_distance(V, w, NULL);
    ck_assert_msg(sd <= 1e-12, "%s void: envelope outside the void (%g)", shape_name[_i], sd);
    /* the void's level -f = f0v must lie at least d inside the wall */
    ray_level(V, u, -f0v, w);
    sd = firas_primitive_distance(V, w, NULL);
    ck_assert_msg(sd <= -os.influence * (1 - 1e-6) || f0v >= 1, "%s void: -f = f0 at %g",
                  shape_name[_i], sd);
  }
  /* points in the void within d of its wall: -f <= f0v */
  int kept = 0;
  for (int n = 0; n < 20000; n++) {
    double x[3];
    rand_point(1.0, x);
    double sd = firas_primitive_distance(V, x, NULL);
    if (sd >= 0 || sd < -os.influence) continue;
    kept++;
    ck_assert(-firas_primitive_f(V, x, NULL) <= f0v);
    ck_assert(firas_object_distance(&obj, x, NULL) > 0);
  }
  ck_assert_int_gt(kept, 50);
  /* the largest distance from the true void wall to its inner envelope */
  firas_mesh_t wall, env;
  ck_assert_int_eq(firas_primitive_mesh(V, 64, &wall), FIRAS_OK);
  ck_assert_int_eq(firas_envelope_mesh(V, 0.0, 256, &env), FIRAS_OK);
  for (int a = 0; a < wall.num_vertices; a++) {
    ck_assert(firas_primitive_f(V, &wall.vertices[3 * a], NULL) >= -1e-12);
    double best = INFINITY;
    for (int b = 0; b < env.num_vertices; b++) {
      const double *p = &wall.vertices[3 * a], *q = &env.vertices[3 * b];
      double dd = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                  (p[2] - q[2]) * (p[2] - q[2]);
      if (dd < best) best = dd;
    }
    gap = fmax(gap, sqrt(best));
  }
  printf("world: %-12s as a void: inner envelope axes (%.4g %.4g %.4g) exponents (%g %g %g) "
         "offset z %.4g; max gap wall-envelope ~%.4f m (%.1f%%); f0_void(d = 0.05) = %.6g\n",
         shape_name[_i], V->axes[0], V->axes[1], V->axes[2], V->exponents[0], V->exponents[1],
         V->exponents[2], V->offset[2], gap, 100 * gap / scale, f0v);
  firas_mesh_free(&wall);
  firas_mesh_free(&env);
}
END_TEST

/* ---- meshes ------------------------------------------------------------- */

static int cmp(const void *x, const void *y)
{
  long a = *(const long *)x, b = *(const long *)y;
  return a < b ? -1 : a > b;
}

/* Every directed edge appears once and its reverse once: closed, consistently
 * oriented. Returns the signed volume. */
static double check_closed(const firas_mesh_t *m, const char *what)
{
  int nt = m->num_triangles;
  long *e = malloc(sizeof(long) * 3 * nt);
  ck_assert_ptr_nonnull(e);
  for (int t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      long a = m->triangles[3 * t + k], b = m->triangles[3 * t + (k + 1) % 3];
      ck_assert(a >= 0 && a < m->num_vertices && a != b);
      e[3 * t + k] = a * m->num_vertices + b;
    }
  qsort(e, 3 * nt, sizeof(long), cmp);
  for (int i = 1; i < 3 * nt; i++) ck_assert_msg(e[i] != e[i - 1], "%s: edge used twice", what);
  for (int i = 0; i < 3 * nt; i++) {
    long a = e[i] / m->num_vertices, b = e[i] % m->num_vertices, r = b * m->num_vertices + a;
    ck_assert_msg(bsearch(&r, e, 3 * nt, sizeof(long), cmp) != NULL, "%s: open edge", what);
  }
  free(e);
  double vol = 0;
  for (int t = 0; t < nt; t++) {
    const double *a = &m->vertices[3 * m->triangles[3 * t]], *b = &m->vertices[3 * m->triangles[3 * t + 1]],
                 *c = &m->vertices[3 * m->triangles[3 * t + 2]];
    vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
            a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return vol;
}

static double true_volume(const firas_primitive_t *p)
{
  const double *s = p->size;
  switch (p->type) {
  case FIRAS_PRIM_BOX: return 8 * s[0] * s[1] * s[2];
  case FIRAS_PRIM_CYLINDER: return 2 * M_PI * s[0] * s[0] * s[1];
  case FIRAS_PRIM_CONE: return M_PI * s[0] * s[0] * 2 * s[1] / 3;
  case FIRAS_PRIM_SPHERE: return 4 * M_PI / 3 * s[0] * s[0] * s[0];
  case FIRAS_PRIM_ELLIPSOID: return 4 * M_PI / 3 * s[0] * s[1] * s[2];
  default: return -1;
  }
}

START_TEST(primitive_mesh_on_surface_closed_outward)
{
  make(_i);
  const int res[2] = {8, 64};
  for (int r = 0; r < 2; r++) {
    firas_mesh_t m;
    ck_assert_int_eq(firas_primitive_mesh(&P, res[r], &m), FIRAS_OK);
    ck_assert_int_gt(m.num_triangles, 0);
    for (int v = 0; v < m.num_vertices; v++) {
      double d = firas_primitive_distance(&P, &m.vertices[3 * v], NULL);
      ck_assert_msg(fabs(d) < 1e-9, "%s: vertex %d at distance %g", shape_name[_i], v, d);
    }
    double vol = check_closed(&m, shape_name[_i]), tv = true_volume(&P);
    ck_assert(vol > 0);
    if (res[r] == 64 && tv > 0)
      ck_assert_msg(fabs(vol - tv) < 0.02 * tv, "%s: volume %g vs %g", shape_name[_i], vol, tv);
    firas_mesh_free(&m);
  }
  /* envelope level sets */
  const double levels[3] = {-0.5, 0, 2.0};
  for (int l = 0; l < 3; l++) {
    firas_mesh_t m;
    ck_assert_int_eq(firas_envelope_mesh(&P, levels[l], 32, &m), FIRAS_OK);
    for (int v = 0; v < m.num_vertices; v++) {
      double f = firas_primitive_f(&P, &m.vertices[3 * v], NULL);
      ck_assert_msg(fabs(f - levels[l]) < 1e-9 * (1 + fabs(levels[l])), "%s: envelope vertex f = %g",
                    shape_name[_i], f);
    }
    ck_assert(check_closed(&m, "envelope") > 0);
    firas_mesh_free(&m);
  }
}
END_TEST

/* ---- objects ------------------------------------------------------------ */

static firas_object_spec_t enclosure(double void_top_shift)
{
  firas_object_spec_t os;
  memset(&os, 0, sizeof os);
  os.num_primitives = 1;
  os.primitives[0].type = FIRAS_PRIM_BOX;
  os.primitives[0].size[0] = 0.5;
  os.primitives[0].size[1] = 0.4;
  os.primitives[0].size[2] = 0.3;
  os.num_voids = 1;
  os.voids[0].type = FIRAS_PRIM_BOX;
  os.voids[0].size[0] = 0.45;
  os.voids[0].size[1] = 0.35;
  os.voids[0].size[2] = 0.25 + void_top_shift;
  os.voids[0].pose.xyz[2] = void_top_shift;
  os.eta = 1;
  os.influence = 0.04;
  return os;
}

START_TEST(hollow_box_distance_and_mesh)
{
  firas_object_spec_t os = enclosure(0);
  static firas_object_t obj;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_OK);
  double g[3];
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0, 0, 0}, g), 0.25, 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0.44, 0, 0}, g), 0.01, 1e-12);
  ck_assert_double_eq_tol(g[0], -1, 1e-12); /* away from the wall, into the void */
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0.47, 0, 0}, g), -0.02, 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0, 0.39, 0}, g), -0.01, 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0, 0, -0.29}, g), -0.01, 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0.7, 0, 0}, g), 0.2, 1e-12);
  ck_assert_double_eq_tol(g[0], 1, 1e-12);
  /* random points: the sign says material or free */
  srand48(3);
  for (int n = 0; n < 5000; n++) {
    double x[3] = {1.2 * (2 * drand48() - 1), 1.2 * (2 * drand48() - 1), 1.2 * (2 * drand48() - 1)};
    int in_outer = fabs(x[0]) < 0.5 && fabs(x[1]) < 0.4 && fabs(x[2]) < 0.3;
    int in_void = fabs(x[0]) < 0.45 && fabs(x[1]) < 0.35 && fabs(x[2]) < 0.25;
    double d = firas_object_distance(&obj, x, NULL);
    ck_assert((d < 0) == (in_outer && !in_void));
  }
  firas_mesh_t m;
  ck_assert_int_eq(firas_object_mesh(&obj, 16, &m), FIRAS_OK);
  firas_mesh_t a, b;
  ck_assert_int_eq(firas_primitive_mesh(&obj.primitives[0], 16, &a), FIRAS_OK);
  ck_assert_int_eq(firas_primitive_mesh(&obj.voids[0], 16, &b), FIRAS_OK);
  ck_assert_int_eq(m.num_triangles, a.num_triangles + b.num_triangles);
  double vol = check_closed(&m, "hollow box");
  double expect = 8 * (0.5 * 0.4 * 0.3 - 0.45 * 0.35 * 0.25);
  ck_assert_double_eq_tol(vol, expect, 1e-12);
  for (int v = 0; v < m.num_vertices; v++) {
    double d = firas_object_distance(&obj, &m.vertices[3 * v], NULL);
    ck_assert(fabs(d) < 1e-12);
  }
  printf("world: hollow box mesh: %d triangles, volume %.6f m^3 (walls)\n", m.num_triangles, vol);
  firas_mesh_free(&m);
  firas_mesh_free(&a);
  firas_mesh_free(&b);
}
END_TEST

START_TEST(open_enclosure_mesh_has_an_opening)
{
  /* the void runs through the top: the top face is open */
  firas_object_spec_t os = enclosure(0.1);
  static firas_object_t obj;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_OK);
  ck_assert(firas_object_distance(&obj, (double[3]){0, 0, 0.29}, NULL) > 0);
  ck_assert(firas_object_distance(&obj, (double[3]){0, 0, 0.35}, NULL) > 0);
  firas_mesh_t m;
  ck_assert_int_eq(firas_object_mesh(&obj, 32, &m), FIRAS_OK);
  ck_assert_int_gt(m.num_triangles, 0);
  for (int t = 0; t < m.num_triangles; t++) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 3; i++) c[i] += m.vertices[3 * m.triangles[3 * t + k] + i] / 3;
    /* nothing over the opening, nothing above the box */
    ck_assert(!(fabs(c[0]) < 0.44 && fabs(c[1]) < 0.34 && c[2] > 0.29));
    ck_assert(c[2] <= 0.3 + 1e-12);
    ck_assert(fabs(firas_object_distance(&obj, c, NULL)) < 0.02);
  }
  firas_mesh_free(&m);
}
END_TEST

START_TEST(object_union_and_influence)
{
  /* two overlapping boxes: the distance is that of the union; f0 per prim */
  firas_object_spec_t os;
  memset(&os, 0, sizeof os);
  os.num_primitives = 2;
  for (int i = 0; i < 2; i++) {
    os.primitives[i].type = FIRAS_PRIM_BOX;
    os.primitives[i].size[0] = 0.2;
    os.primitives[i].size[1] = 0.2;
    os.primitives[i].size[2] = 0.2;
    os.primitives[i].pose.xyz[0] = i ? 0.3 : 0;
  }
  os.eta = 2;
  os.influence = 0.1;
  os.contact = FIRAS_CONTACT_SENSED;
  static firas_object_t obj;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_OK);
  ck_assert_int_eq(obj.num_primitives, 2);
  ck_assert_int_eq(obj.contact, FIRAS_CONTACT_SENSED);
  ck_assert_double_eq(obj.eta, 2);
  for (int i = 0; i < 2; i++)
    ck_assert_double_eq_tol(obj.f0[i], firas_primitive_f0(&obj.primitives[i], 0.1), 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0.15, 0, 0}, NULL), -0.05, 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0.3, 0, 0}, NULL), -0.2, 1e-12);
  ck_assert_double_eq_tol(firas_object_distance(&obj, (double[3]){0.7, 0, 0}, NULL), 0.2, 1e-12);
  firas_mesh_t m;
  ck_assert_int_eq(firas_object_mesh(&obj, 16, &m), FIRAS_OK);
  for (int t = 0; t < m.num_triangles; t++) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 3; i++) c[i] += m.vertices[3 * m.triangles[3 * t + k] + i] / 3;
    ck_assert(firas_object_distance(&obj, c, NULL) > -1e-12); /* no internal face */
  }
  firas_mesh_free(&m);
}
END_TEST

/* firas_capsules_clearance against brute force: three random capsules near
 * the shape under test, and a second object (a sphere) beside it. The
 * result is a clearance actually attained at the point it names, at most
 * half the spacing above the minimum over 2000 samples per axis, and not
 * below that minimum by more than the samples' own resolution. */
START_TEST(capsule_clearance_matches_brute_force)
{
  make(_i);
  firas_object_spec_t os[2];
  memset(os, 0, sizeof os);
  os[0].num_primitives = os[1].num_primitives = 1;
  os[0].primitives[0] = shape_spec(_i);
  os[1].primitives[0].type = FIRAS_PRIM_SPHERE;
  os[1].primitives[0].size[0] = os[1].primitives[0].size[1] =
      os[1].primitives[0].size[2] = 0.1;
  memcpy(os[1].primitives[0].pose.xyz, (double[3]){0.4, 0.3, 0.3}, 3 * sizeof(double));
  static firas_object_t objs[2];
  for (int j = 0; j < 2; j++) {
    os[j].eta = os[j].influence = 0.1;
    ck_assert_int_eq(firas_object_init(&os[j], &objs[j]), FIRAS_OK);
  }
  const double h = 0.005;
  const int S = 2000;
  for (int trial = 0; trial < 4; trial++) {
    firas_capsule_t caps[3];
    double brute = INFINITY, res_max = 0;
    for (int c = 0; c < 3; c++) {
      rand_point(2.0, caps[c].a);
      rand_point(2.0, caps[c].b);
      caps[c].radius = 0.01 + 0.04 * drand48();
      double L = 0;
      for (int i = 0; i < 3; i++)
        L += (caps[c].b[i] - caps[c].a[i]) * (caps[c].b[i] - caps[c].a[i]);
      res_max = fmax(res_max, sqrt(L) / S);
      for (int k = 0; k <= S; k++)
        for (int j = 0; j < 2; j++) {
          double x[3];
          for (int i = 0; i < 3; i++)
            x[i] = caps[c].a[i] + (caps[c].b[i] - caps[c].a[i]) * k / S;
          brute = fmin(brute, firas_object_distance(&objs[j], x, NULL) - caps[c].radius);
        }
    }
    firas_clearance_t r;
    ck_assert_int_eq(firas_capsules_clearance(caps, 3, objs, 2, h, &r), FIRAS_OK);
    ck_assert(r.capsule >= 0 && r.capsule < 3 && r.object >= 0 && r.object < 2);
    ck_assert(r.evals > 0);
    ck_assert_double_eq(firas_object_distance(&objs[r.object], r.point, NULL) -
                            caps[r.capsule].radius, r.distance);
    ck_assert_msg(r.distance <= brute + h / 2 && r.distance >= brute - res_max / 2 - 1e-9,
                  "%s: clearance %.9g, brute force %.9g", shape_name[_i], r.distance, brute);
  }
  /* no pair, and the argument checks */
  firas_capsule_t cap = {{0, 0, 0}, {0, 0, 1}, 0.01};
  firas_clearance_t r;
  ck_assert_int_eq(firas_capsules_clearance(&cap, 1, objs, 0, h, &r), FIRAS_OK);
  ck_assert(r.distance == INFINITY && r.capsule == -1 && r.object == -1);
  ck_assert_int_eq(firas_capsules_clearance(&cap, 1, objs, 2, 0, &r), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_capsules_clearance(NULL, 1, objs, 2, h, &r), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_capsules_clearance(&cap, 1, objs, 2, h, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_capsules_clearance(&cap, FIRAS_MAX_CLEARANCE_CAPSULES + 1, objs, 2, h, &r),
                   FIRAS_ERR_SIZE);
}
END_TEST

/* ---- robustness --------------------------------------------------------- */

static void all_finite(const double x[3])
{
  double g[3];
  double f = firas_primitive_f(&P, x, g);
  ck_assert(isfinite(f) && isfinite(g[0]) && isfinite(g[1]) && isfinite(g[2]));
  double d = firas_primitive_distance(&P, x, g);
  ck_assert(isfinite(d) && isfinite(g[0]) && isfinite(g[1]) && isfinite(g[2]));
  ck_assert(norm3(g) > 0.5);
}

START_TEST(no_nan_anywhere)
{
  make(_i);
  const double *s = P.size;
  double special[][3] = {{0, 0, 0},
                         {s[0], s[1], s[2]},
                         {s[0], 0, 0},
                         {0, 0, s[1]},
                         {0, 0, -s[1]},
                         {s[0], 0, s[1]},
                         {s[0], 0, -s[1]},
                         {0, 0, s[2]},
                         {P.offset[0], P.offset[1], P.offset[2]}};
  for (size_t k = 0; k < sizeof special / sizeof special[0]; k++) {
    double w[3];
    to_world(special[k], w);
    all_finite(w);
  }
  for (int n = 0; n < 100; n++) {
    double u[3], l[3], w[3];
    rand_unit(u);
    const double far[4] = {1e6, 1e12, 1e150, 1e300};
    for (int k = 0; k < 4; k++) {
      for (int i = 0; i < 3; i++) l[i] = far[k] * u[i];
      to_world(l, w);
      all_finite(w);
      ck_assert(firas_primitive_f(&P, w, NULL) > 0);
      ck_assert(firas_primitive_distance(&P, w, NULL) > 0);
    }
    for (int i = 0; i < 3; i++) l[i] = 1e6 * u[i];
    to_world(l, w);
    double d = firas_primitive_distance(&P, w, NULL);
    ck_assert(fabs(d - 1e6) < 1.0);
  }
  ck_assert(isfinite(firas_primitive_f0(&P, 1e-9)) && firas_primitive_f0(&P, 1e-9) > 0);
  ck_assert(isfinite(firas_primitive_f0(&P, 1e3)));
}
END_TEST

/* A size above FIRAS_MAX_PRIM_SIZE is refused; a superquadric so elongated
 * that its f0 search does not converge (the scenario fuzzer's 401 m by 5 cm
 * one ran for minutes) is refused by firas_object_init, f0 0, after a
 * bounded search; a long thin rod that does converge keeps its f0. */
START_TEST(size_bound_and_unconverged_f0)
{
  firas_prim_spec_t s = shape_spec(5);
  firas_primitive_t p;
  s.size[0] = FIRAS_MAX_PRIM_SIZE;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_OK);
  s.size[0] = 401;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s.size[0] = nextafter(FIRAS_MAX_PRIM_SIZE, INFINITY);
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);

  static firas_object_spec_t os;
  static firas_object_t obj;
  memset(&os, 0, sizeof os);
  os.num_primitives = 1;
  os.eta = 1;
  os.influence = 0.1;
  firas_prim_spec_t *q = &os.primitives[0];
  q->type = FIRAS_PRIM_SUPERQUADRIC;
  q->exponents[0] = q->exponents[1] = 4;
  q->exponents[2] = 2;
  q->pose.rpy[0] = 0.1, q->pose.rpy[1] = 0.2, q->pose.rpy[2] = 0.3;
  q->size[0] = 100, q->size[1] = q->size[2] = 1e-4;
  ck_assert_int_eq(firas_primitive_init(q, &p), FIRAS_OK);
  ck_assert_double_eq(firas_primitive_f0(&p, 0.1), 0);
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_ERR_INVALID_ARG);
  q->size[0] = 3, q->size[1] = 1e-3, q->size[2] = 5e-4;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_OK);
  ck_assert(isfinite(obj.f0[0]) && obj.f0[0] > 0);
  ck_assert_double_eq(obj.f0[0], firas_primitive_f0(&obj.primitives[0], 0.1));
}
END_TEST

START_TEST(bad_arguments)
{
  firas_prim_spec_t s = shape_spec(0);
  firas_primitive_t p;
  ck_assert_int_eq(firas_primitive_init(NULL, &p), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_primitive_init(&s, NULL), FIRAS_ERR_INVALID_ARG);
  s.size[2] = 0;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s.size[2] = NAN;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s = shape_spec(0);
  s.type = (firas_prim_type_t)17;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s = shape_spec(5);
  s.exponents[1] = 1.5;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s = shape_spec(1);
  s.size[1] = -1;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s = shape_spec(3);
  s.pose.rpy[0] = INFINITY;
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_ERR_INVALID_ARG);
  s = shape_spec(0);
  ck_assert_int_eq(firas_primitive_init(&s, &p), FIRAS_OK);
  ck_assert_double_eq(firas_primitive_f0(&p, 0), 0);
  ck_assert_double_eq(firas_primitive_f0(&p, -1), 0);
  firas_mesh_t m;
  ck_assert_int_eq(firas_primitive_mesh(&p, 7, &m), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_envelope_mesh(&p, -1, 16, &m), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_envelope_mesh(&p, NAN, 16, &m), FIRAS_ERR_INVALID_ARG);
  firas_object_spec_t os = enclosure(0);
  static firas_object_t obj;
  os.num_primitives = 0;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_ERR_INVALID_ARG);
  os = enclosure(0);
  os.influence = 0;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_ERR_INVALID_ARG);
  os = enclosure(0);
  os.voids[0].size[0] = 0;
  ck_assert_int_eq(firas_object_init(&os, &obj), FIRAS_ERR_INVALID_ARG);
  firas_mesh_free(NULL);
  memset(&m, 0, sizeof m);
  firas_mesh_free(&m);
  ck_assert_int_eq(firas_primitive_mesh(&p, 8, &m), FIRAS_OK);
  firas_mesh_free(&m);
  firas_mesh_free(&m);
}
END_TEST

START_TEST(evaluation_does_not_allocate)
{
  firas_object_spec_t os = enclosure(0);
  os.num_primitives = 2;
  os.primitives[1] = shape_spec(5);
  os.voids[1] = shape_spec(4);
  os.voids[1].pose.xyz[0] = 0;
  os.voids[1].pose.xyz[1] = 0;
  os.voids[1].pose.xyz[2] = 0;
  os.num_voids = 2;
  static firas_object_t obj;
  firas_prim_spec_t specs[NSHAPES];
  for (int k = 0; k < NSHAPES; k++) specs[k] = shape_spec(k);
  /* (Check's assertions allocate: none inside the counted region) */
  long before = alloc_counter;
  int st = firas_object_init(&os, &obj);
  double x[3] = {0.1, 0.2, 0.05}, g[3], acc = 0;
  for (int k = 0; k < NSHAPES; k++) {
    firas_primitive_t p;
    st |= firas_primitive_init(&specs[k], &p);
    acc += firas_primitive_f(&p, x, g) + firas_primitive_distance(&p, x, g) + firas_primitive_f0(&p, 0.1);
  }
  acc += firas_object_distance(&obj, x, g);
  long after = alloc_counter;
  ck_assert_int_eq(st, FIRAS_OK);
  ck_assert(isfinite(acc));
  ck_assert_int_eq(after - before, 0);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"envelope", "core", 600, NULL, NULL,
     {FIRAS_TEST_LOOP(f_gradient_matches_finite_differences, 0, NSHAPES), FIRAS_TEST_LOOP(f_sign_inside_on_outside, 0, NSHAPES), FIRAS_TEST_LOOP(envelope_contains_true_shape, 0, NSHAPES)}},
    {"distance", "core", 600, NULL, NULL,
     {FIRAS_TEST_LOOP(distance_gradient_matches_finite_differences, 0, NSHAPES), FIRAS_TEST_LOOP(capsule_clearance_matches_brute_force, 0, NSHAPES)}},
    {"distance_exact", "core", 600, NULL, NULL,
     {FIRAS_TEST(distance_known_points), FIRAS_TEST(iterative_distance_on_spheres),
      FIRAS_TEST(meridian_distances_bit_for_bit)}},
    {"influence", "core", 600, NULL, NULL,
     {FIRAS_TEST_LOOP(f0_covers_the_influence_distance, 0, NSHAPES), FIRAS_TEST_LOOP(void_envelope_and_f0, 0, NSHAPES)}},
    {"mesh", "core", 600, NULL, NULL, {FIRAS_TEST_LOOP(primitive_mesh_on_surface_closed_outward, 0, NSHAPES)}},
    {"object", "core", 600, NULL, NULL,
     {FIRAS_TEST(hollow_box_distance_and_mesh), FIRAS_TEST(open_enclosure_mesh_has_an_opening), FIRAS_TEST(object_union_and_influence)}},
    {"robust", "core", 600, NULL, NULL, {FIRAS_TEST_LOOP(no_nan_anywhere, 0, NSHAPES)}},
    {"robust_args", "core", 600, NULL, NULL,
     {FIRAS_TEST(bad_arguments), FIRAS_TEST(size_bound_and_unconverged_f0),
      FIRAS_TEST(evaluation_does_not_allocate)}},
    /* iterative distances: ellipsoid and superquadric only */
    {"distance_iterative", "core", 600, NULL, NULL,
     {FIRAS_TEST_LOOP(iterative_distance_is_nearest_point, 4, 6),
      FIRAS_TEST_LOOP(warm_distance_matches_cold, 0, NSHAPES), FIRAS_TEST(warm_distance_arguments)}},
    {NULL}};
