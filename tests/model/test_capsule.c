/*
 * The capsule around a link's collision geometry (capsule.h, model/
 * capsule.cpp) and mesh files (model/mesh_file.c): single primitives give
 * their smallest capsule; random unions at random poses hold thousands of
 * points of every element's surface and no longer do at 1% less radius or
 * a 1% shorter segment; degenerate and bad inputs; the vendored STL
 * meshes against a count from their own bytes; a COLLADA file.
 *
 * usage: test_capsule [primitives|unions|degenerate|meshes]   (no argument: all)
 */
#include "check_main.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/capsule.h"
#include "firas/model.h"

#ifndef FIRAS_SCENARIO_DIR
#error "FIRAS_SCENARIO_DIR must name the scenarios/ directory"
#endif

extern long alloc_counter; /* tests/alloc_counter.c */

#define ck_assert_close(a, b, tol)                                             \
  ck_assert_msg(fabs((a) - (b)) <= (tol), "%s = %.12g, expected %.12g (+-%g)", \
                #a, (double)(a), (double)(b), (double)(tol))

static double urand(double lo, double hi) { return lo + (hi - lo) * (rand() / (double)RAND_MAX); }

static double seg_dist(const firas_capsule_t *c, const double p[3])
{
  double d[3], w[3], dd = 0, wd = 0;
  for (int k = 0; k < 3; k++) {
    d[k] = c->b[k] - c->a[k];
    w[k] = p[k] - c->a[k];
    dd += d[k] * d[k];
    wd += w[k] * d[k];
  }
  double u = dd > 0 ? wd / dd : 0;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  double s = 0;
  for (int k = 0; k < 3; k++) s += (w[k] - u * d[k]) * (w[k] - u * d[k]);
  return sqrt(s);
}

/* p = pose * local */
static void place(const firas_pose_t *pose, const double local[3], double p[3])
{
  double R[9];
  firas_rpy_to_matrix(pose->rpy, R);
  for (int i = 0; i < 3; i++)
    p[i] = pose->xyz[i] + R[3 * i] * local[0] + R[3 * i + 1] * local[1] + R[3 * i + 2] * local[2];
}

static void random_pose(firas_pose_t *p, double spread)
{
  for (int k = 0; k < 3; k++) {
    p->xyz[k] = urand(-spread, spread);
    p->rpy[k] = urand(-M_PI, M_PI);
  }
}

/* ---- surface samples ------------------------------------------------------- */

#define MAX_SAMPLES 40000
static double samples[MAX_SAMPLES][3];
static int num_samples;

static void add_local(const firas_geom_t *g, double x, double y, double z)
{
  if (num_samples >= MAX_SAMPLES) return;
  double l[3] = {x, y, z};
  place(&g->pose, l, samples[num_samples++]);
}

static void sample_box(const firas_geom_t *g, int n)
{
  const double *s = g->size;
  for (int k = 0; k < 8; k++) /* the corners, exactly */
    add_local(g, (k & 1 ? 1 : -1) * s[0], (k & 2 ? 1 : -1) * s[1], (k & 4 ? 1 : -1) * s[2]);
  for (int i = 0; i < n; i++) { /* a face point */
    double l[3] = {urand(-s[0], s[0]), urand(-s[1], s[1]), urand(-s[2], s[2])};
    int f = rand() % 3;
    l[f] = (rand() & 1 ? 1 : -1) * s[f];
    add_local(g, l[0], l[1], l[2]);
  }
}

static void sample_cylinder(const firas_geom_t *g, int n)
{
  double r = g->size[0], h = g->size[1];
  for (int i = 0; i < n; i++) {
    double phi = 2 * M_PI * i / n, c = cos(phi), s = sin(phi);
    add_local(g, r * c, r * s, h); /* both rims, evenly */
    add_local(g, r * c, r * s, -h);
    add_local(g, r * c, r * s, urand(-h, h));                /* side */
    double q = r * sqrt(urand(0, 1));
    add_local(g, q * c, q * s, rand() & 1 ? h : -h); /* a cap */
  }
}

static void sample_sphere(const firas_geom_t *g, int n)
{
  double r = g->size[0];
  for (int i = 0; i < n; i++) { /* a Fibonacci sphere: even cover */
    double z = 1 - (2.0 * i + 1) / n, q = sqrt(1 - z * z), phi = i * 2.399963229728653;
    add_local(g, r * q * cos(phi), r * q * sin(phi), r * z);
  }
}

static void sample_mesh(const firas_geom_t *g, int n)
{
  const double *v = g->vertices;
  for (size_t i = 0; i < g->num_vertices; i++) add_local(g, v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  for (int i = 0; i < n && g->num_vertices >= 3; i++) { /* points of random triangles */
    const double *a = v + 3 * (rand() % g->num_vertices), *b = v + 3 * (rand() % g->num_vertices),
                 *c = v + 3 * (rand() % g->num_vertices);
    double u = urand(0, 1), w = urand(0, 1 - u);
    add_local(g, a[0] + u * (b[0] - a[0]) + w * (c[0] - a[0]),
              a[1] + u * (b[1] - a[1]) + w * (c[1] - a[1]),
              a[2] + u * (b[2] - a[2]) + w * (c[2] - a[2]));
  }
}

static void sample_all(const firas_geom_t *g, size_t n, int per)
{
  num_samples = 0;
  for (size_t i = 0; i < n; i++) {
    if (g[i].kind == FIRAS_GEOM_BOX) sample_box(&g[i], per);
    if (g[i].kind == FIRAS_GEOM_CYLINDER) sample_cylinder(&g[i], per);
    if (g[i].kind == FIRAS_GEOM_SPHERE) sample_sphere(&g[i], per);
    if (g[i].kind == FIRAS_GEOM_MESH) sample_mesh(&g[i], per);
  }
}

/* How many samples lie outside c (beyond its radius by more than tol). */
static int outside(const firas_capsule_t *c, double tol)
{
  int out = 0;
  for (int i = 0; i < num_samples; i++)
    if (seg_dist(c, samples[i]) > c->radius + tol) out++;
  return out;
}

/* ---- single primitives ------------------------------------------------------ */

static firas_geom_t prim(firas_geom_kind_t kind, double a, double b, double c)
{
  firas_geom_t g = {kind, {{0, 0, 0}, {0, 0, 0}}, {a, b, c}, NULL, 0};
  return g;
}

/* The segment is {a, b} = {p, q} in either order. */
static void assert_segment(const firas_capsule_t *c, const double p[3], const double q[3])
{
  int swap = (c->a[0] - p[0]) * (c->a[0] - p[0]) + (c->a[1] - p[1]) * (c->a[1] - p[1]) +
                 (c->a[2] - p[2]) * (c->a[2] - p[2]) >
             1e-18;
  const double *x = swap ? q : p, *y = swap ? p : q;
  for (int k = 0; k < 3; k++) {
    ck_assert_close(c->a[k], x[k], 1e-9);
    ck_assert_close(c->b[k], y[k], 1e-9);
  }
}

/*
 * A sphere r: the sphere itself. A cylinder r, h: radius r, the segment +-h
 * on its axis; a box: the radius of its cross-section about its longest
 * edge, the segment that edge's half-length each way. The least radius
 * (for the cylinder: a capsule's width 2 R across its axis must hold the
 * disc, and at R = r only the cylinder's own axis does; for the box, no
 * direction of 200000 random ones does better on 300 random boxes) and,
 * for it, the shortest segment (a shorter one leaves the end faces'
 * corners or rims out).
 */
START_TEST(test_primitives)
{
  firas_capsule_t c;
  for (int trial = 0; trial < 200; trial++) {
    firas_geom_t g[3] = {prim(FIRAS_GEOM_SPHERE, urand(0.01, 0.3), 0, 0),
                         prim(FIRAS_GEOM_CYLINDER, urand(0.01, 0.3), urand(0.01, 0.3), 0),
                         prim(FIRAS_GEOM_BOX, urand(0.01, 0.3), urand(0.01, 0.3), urand(0.01, 0.3))};
    for (int i = 0; i < 3; i++) {
      random_pose(&g[i].pose, 1.0);
      ck_assert_int_eq(firas_capsule_around(&g[i], 1, &c), FIRAS_OK);
      double p[3], q[3], e[3] = {0, 0, 0}, radius;
      if (g[i].kind == FIRAS_GEOM_SPHERE) {
        radius = g[i].size[0];
      } else if (g[i].kind == FIRAS_GEOM_CYLINDER) {
        radius = g[i].size[0];
        e[2] = g[i].size[1];
      } else {
        int ax = 0;
        for (int k = 1; k < 3; k++)
          if (g[i].size[k] > g[i].size[ax]) ax = k;
        radius = hypot(g[i].size[(ax + 1) % 3], g[i].size[(ax + 2) % 3]);
        e[ax] = g[i].size[ax];
      }
      place(&g[i].pose, e, p);
      for (int k = 0; k < 3; k++) e[k] = -e[k];
      place(&g[i].pose, e, q);
      ck_assert_close(c.radius, radius, 1e-9);
      assert_segment(&c, p, q);
      sample_all(&g[i], 1, 2000);
      ck_assert_int_eq(outside(&c, 0), 0);
    }
  }
}
END_TEST

/* ---- random unions ------------------------------------------------------------ */

static double mesh_buf[8][64 * 3];

static firas_geom_t random_element(int slot)
{
  firas_geom_t g = prim((firas_geom_kind_t)(rand() % 4), urand(0.005, 0.2), urand(0.005, 0.3),
                        urand(0.005, 0.2));
  random_pose(&g.pose, 0.3);
  if (g.kind == FIRAS_GEOM_MESH) {
    g.num_vertices = 1 + (size_t)(rand() % 64);
    double stretch = urand(0.02, 0.4);
    for (size_t i = 0; i < 3 * g.num_vertices; i++)
      mesh_buf[slot][i] = urand(-0.05, 0.05) * (i % 3 == 0 ? stretch / 0.05 : 1);
    g.vertices = mesh_buf[slot];
  }
  return g;
}

/*
 * Every sampled surface point inside; at 0.99 of the radius some are not;
 * with the segment 1% of the radius shorter at one end, some are not in
 * 90% of the cases (the capsule is tight for its axis). No allocation.
 */
START_TEST(test_unions)
{
  srand(12);
  int tight_ends = 0, ends = 0;
  for (int trial = 0; trial < 300; trial++) {
    firas_geom_t g[8];
    size_t n = 1 + (size_t)(rand() % 8);
    for (size_t i = 0; i < n; i++) g[i] = random_element((int)i);
    firas_capsule_t c;
    long allocs = alloc_counter;
    firas_status_t st = firas_capsule_around(g, n, &c);
    allocs = alloc_counter - allocs; /* before Check's own */
    ck_assert_int_eq(st, FIRAS_OK);
    ck_assert_int_eq(allocs, 0);
    sample_all(g, n, 3000 / (int)n);
    ck_assert_msg(outside(&c, 0) == 0, "trial %d: %d of %d points outside", trial,
                  outside(&c, 0), num_samples);
    firas_capsule_t s = c;
    s.radius *= 0.99;
    ck_assert_msg(outside(&s, 0) > 0, "trial %d: radius not tight", trial);
    double len = 0;
    for (int k = 0; k < 3; k++) len += (c.b[k] - c.a[k]) * (c.b[k] - c.a[k]);
    len = sqrt(len);
    if (len < 0.05 * c.radius) continue; /* a ball: no segment to shorten */
    for (int end = 0; end < 2; end++) {
      s = c;
      double *moved = end ? s.b : s.a, *other = end ? s.a : s.b;
      for (int k = 0; k < 3; k++) moved[k] += (other[k] - moved[k]) * 0.01 * c.radius / len;
      tight_ends += outside(&s, 0) > 0;
      ends++;
    }
  }
  /* An end set by a sphere or a rim touches it at one point that the
   * samples only come near: most ends, not all, show it. */
  ck_assert_msg(ends > 300 && tight_ends >= 0.9 * ends, "%d of %d ends tight", tight_ends, ends);
}
END_TEST

/* ---- degenerate and bad inputs ------------------------------------------------ */

START_TEST(test_degenerate)
{
  firas_capsule_t c;
  /* one point: a capsule of radius 0 at it */
  double one[3] = {0.1, -0.2, 0.3};
  firas_geom_t m = {FIRAS_GEOM_MESH, {{0.5, 0, 0}, {0, 0, M_PI / 2}}, {0, 0, 0}, one, 1};
  ck_assert_int_eq(firas_capsule_around(&m, 1, &c), FIRAS_OK);
  double p[3] = {0.5 + 0.2, 0.1, 0.3}; /* Rz(90) (0.1, -0.2, 0.3) + (0.5, 0, 0) */
  assert_segment(&c, p, p);
  ck_assert(c.radius >= 0 && c.radius < 1e-9);
  /* collinear points: their extremes, radius ~0 */
  double line[5 * 3];
  for (int i = 0; i < 5; i++) {
    double t = (double)(i * 7 % 5) / 4; /* 0 .. 1 out of order */
    line[3 * i] = 1 + t;
    line[3 * i + 1] = 2 * t;
    line[3 * i + 2] = -t;
  }
  m = (firas_geom_t){FIRAS_GEOM_MESH, {{0, 0, 0}, {0, 0, 0}}, {0, 0, 0}, line, 5};
  ck_assert_int_eq(firas_capsule_around(&m, 1, &c), FIRAS_OK);
  double e0[3] = {1, 0, 0}, e1[3] = {2, 2, -1};
  assert_segment(&c, e0, e1);
  ck_assert(c.radius < 1e-9);
  /* the same sphere twice: itself */
  firas_geom_t two[2] = {prim(FIRAS_GEOM_SPHERE, 0.1, 0, 0), prim(FIRAS_GEOM_SPHERE, 0.1, 0, 0)};
  ck_assert_int_eq(firas_capsule_around(two, 2, &c), FIRAS_OK);
  ck_assert_close(c.radius, 0.1, 1e-9);
  ck_assert(seg_dist(&c, (double[3]){0, 0, 0}) < 1e-9 && seg_dist(&c, c.a) < 1e-9);
  /* bad inputs */
  firas_geom_t b = prim(FIRAS_GEOM_BOX, 0.1, 0.1, 0.1);
  ck_assert_int_eq(firas_capsule_around(&b, 0, &c), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_capsule_around(NULL, 1, &c), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_capsule_around(&b, 1, NULL), FIRAS_ERR_INVALID_ARG);
  firas_geom_t bad[] = {prim(FIRAS_GEOM_BOX, 0.1, NAN, 0.1), prim(FIRAS_GEOM_BOX, 0.1, 0, 0.1),
                        prim(FIRAS_GEOM_CYLINDER, -0.1, 0.1, 0), prim(FIRAS_GEOM_SPHERE, INFINITY, 0, 0),
                        prim(FIRAS_GEOM_MESH, 0, 0, 0), prim(FIRAS_GEOM_SPHERE, 0.1, 0, 0)};
  bad[5].pose.rpy[1] = NAN;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    firas_geom_t pair[2] = {b, bad[i]};
    ck_assert_int_eq(firas_capsule_around(&bad[i], 1, &c), FIRAS_ERR_INVALID_ARG);
    ck_assert_int_eq(firas_capsule_around(pair, 2, &c), FIRAS_ERR_INVALID_ARG);
  }
  double nan_vertex[6] = {0, 0, 0, 0, NAN, 0};
  m = (firas_geom_t){FIRAS_GEOM_MESH, {{0, 0, 0}, {0, 0, 0}}, {0, 0, 0}, nan_vertex, 2};
  ck_assert_int_eq(firas_capsule_around(&m, 1, &c), FIRAS_ERR_INVALID_ARG);
  m.vertices = NULL;
  ck_assert_int_eq(firas_capsule_around(&m, 1, &c), FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* ---- mesh files ---------------------------------------------------------------- */

#define ROBOTS FIRAS_SCENARIO_DIR "/robots/example-robot-data/robots/"

static const char *const stls[] = {
    ROBOTS "panda_description/meshes/collision/link0.stl",
    ROBOTS "panda_description/meshes/collision/link1.stl",
    ROBOTS "panda_description/meshes/collision/link2.stl",
    ROBOTS "panda_description/meshes/collision/link3.stl",
    ROBOTS "panda_description/meshes/collision/link4.stl",
    ROBOTS "panda_description/meshes/collision/link5.stl",
    ROBOTS "panda_description/meshes/collision/link6.stl",
    ROBOTS "panda_description/meshes/collision/link7.stl",
    ROBOTS "panda_description/meshes/collision/hand.stl",
    ROBOTS "panda_description/meshes/collision/finger.stl",
    ROBOTS "ur_description/meshes/ur5/collision/base.stl",
    ROBOTS "ur_description/meshes/ur5/collision/shoulder.stl",
    ROBOTS "ur_description/meshes/ur5/collision/upperarm.stl",
    ROBOTS "ur_description/meshes/ur5/collision/forearm.stl",
    ROBOTS "ur_description/meshes/ur5/collision/wrist1.stl",
    ROBOTS "ur_description/meshes/ur5/collision/wrist2.stl",
    ROBOTS "ur_description/meshes/ur5/collision/wrist3.stl",
};

/* A binary STL by hand: 80 bytes, uint32 T, T x (normal, 3 vertices: 12
 * floats, 2 bytes); *lo, *hi its vertices' bounding box. Returns T. */
static long stl_by_hand(const char *file, double lo[3], double hi[3])
{
  FILE *f = fopen(file, "rb");
  ck_assert_msg(f != NULL, "%s: cannot open", file);
  unsigned char head[84];
  ck_assert_int_eq(fread(head, 1, 84, f), 84);
  uint32_t t = (uint32_t)head[80] | (uint32_t)head[81] << 8 | (uint32_t)head[82] << 16 |
               (uint32_t)head[83] << 24;
  for (int k = 0; k < 3; k++) {
    lo[k] = INFINITY;
    hi[k] = -INFINITY;
  }
  for (uint32_t i = 0; i < t; i++) {
    float rec[12];
    unsigned char attr[2];
    ck_assert_int_eq(fread(rec, sizeof(float), 12, f), 12);
    ck_assert_int_eq(fread(attr, 1, 2, f), 2);
    for (int v = 1; v < 4; v++)
      for (int k = 0; k < 3; k++) {
        lo[k] = fmin(lo[k], rec[3 * v + k]);
        hi[k] = fmax(hi[k], rec[3 * v + k]);
      }
  }
  ck_assert_int_eq(fgetc(f), EOF); /* exactly 84 + 50 T bytes */
  fclose(f);
  return (long)t;
}

/* Every vendored collision STL: 3 vertices per triangle of its header, the
 * bounding box of its bytes (a link's size: 1 cm .. 1 m), the scale
 * applied; the fitted capsule holds every vertex, within the box's diagonal. */
START_TEST(test_stl)
{
  for (size_t i = 0; i < sizeof stls / sizeof stls[0]; i++) {
    double lo[3], hi[3], *v = NULL, scale[3] = {1, 1, 1}, diag = 0;
    long t = stl_by_hand(stls[i], lo, hi);
    size_t n = 0;
    char err[256] = "";
    ck_assert_msg(firas_mesh_vertices(stls[i], scale, &v, &n, err, sizeof err) == FIRAS_OK,
                  "%s", err);
    ck_assert_msg(t > 10 && (long)n == 3 * t, "%s: %zu vertices, %ld triangles", stls[i], n, t);
    double vlo[3] = {INFINITY, INFINITY, INFINITY}, vhi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t j = 0; j < n; j++)
      for (int k = 0; k < 3; k++) {
        vlo[k] = fmin(vlo[k], v[3 * j + k]);
        vhi[k] = fmax(vhi[k], v[3 * j + k]);
      }
    for (int k = 0; k < 3; k++) {
      ck_assert_close(vlo[k], lo[k], 1e-6);
      ck_assert_close(vhi[k], hi[k], 1e-6);
      ck_assert_msg(hi[k] - lo[k] > 0.01 && hi[k] - lo[k] < 1.0, "%s: extent %g", stls[i],
                    hi[k] - lo[k]);
      diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    }
    firas_geom_t g = {FIRAS_GEOM_MESH, {{0, 0, 0}, {0, 0, 0}}, {0, 0, 0}, v, n};
    firas_capsule_t c;
    ck_assert_int_eq(firas_capsule_around(&g, 1, &c), FIRAS_OK);
    for (size_t j = 0; j < n; j++) ck_assert(seg_dist(&c, v + 3 * j) <= c.radius);
    ck_assert(c.radius < sqrt(diag));
    free(v);
    double s2[3] = {2, 1, 0.5};
    ck_assert_int_eq(firas_mesh_vertices(stls[i], s2, &v, &n, err, sizeof err), FIRAS_OK);
    double mx = -INFINITY, mz = -INFINITY;
    for (size_t j = 0; j < n; j++) {
      mx = fmax(mx, v[3 * j]);
      mz = fmax(mz, v[3 * j + 2]);
    }
    ck_assert_close(mx, 2 * hi[0], 1e-6);
    ck_assert_close(mz, 0.5 * hi[2], 1e-6);
    free(v);
  }
}
END_TEST

/* A COLLADA triangle in mm, Z up: the unit applied, the up axis not. */
START_TEST(test_dae_and_errors)
{
  const char *file = "test_capsule_triangle.dae";
  FILE *f = fopen(file, "w");
  ck_assert(f != NULL);
  fputs("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
        "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
        "<asset><unit name=\"millimeter\" meter=\"0.001\"/><up_axis>Z_UP</up_axis></asset>\n"
        "<library_geometries><geometry id=\"tri\"><mesh>\n"
        "<source id=\"pos\"><float_array id=\"pos-a\" count=\"9\">0 0 0 100 0 0 0 200 "
        "300</float_array>\n"
        "<technique_common><accessor source=\"#pos-a\" count=\"3\" stride=\"3\">"
        "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
        "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
        "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
        "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
        "<p>0 1 2</p></triangles>\n"
        "</mesh></geometry></library_geometries>\n"
        "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\">"
        "<instance_geometry url=\"#tri\"/></node></visual_scene></library_visual_scenes>\n"
        "<scene><instance_visual_scene url=\"#s\"/></scene>\n"
        "</COLLADA>\n",
        f);
  fclose(f);
  double one[3] = {1, 1, 1}, *v = NULL;
  size_t n = 0;
  char err[256] = "";
  ck_assert_msg(firas_mesh_vertices(file, one, &v, &n, err, sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(n, 3);
  double want[3][3] = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.2, 0.3}};
  for (size_t j = 0; j < 3; j++) {
    int found = 0;
    for (size_t i = 0; i < 3; i++)
      found |= fabs(v[3 * i] - want[j][0]) + fabs(v[3 * i + 1] - want[j][1]) +
                   fabs(v[3 * i + 2] - want[j][2]) <
               1e-6; /* floats */
    ck_assert_msg(found, "vertex (%g, %g, %g) not read", want[j][0], want[j][1], want[j][2]);
  }
  free(v);
  remove(file);
  /* errors: a missing file, a file assimp cannot read, bad arguments */
  ck_assert_int_eq(firas_mesh_vertices("no/such.stl", one, &v, &n, err, sizeof err), FIRAS_ERR_IO);
  ck_assert_msg(strncmp(err, "no/such.stl: ", 13) == 0 && strchr(err, '\n') == NULL, "%s", err);
  ck_assert_ptr_null(v);
  f = fopen("test_capsule_junk.stl", "w");
  fputs("not a mesh\n", f);
  fclose(f);
  ck_assert_int_eq(firas_mesh_vertices("test_capsule_junk.stl", one, &v, &n, err, sizeof err),
                   FIRAS_ERR_IO);
  remove("test_capsule_junk.stl");
  double zero[3] = {1, 0, 1}, nan3[3] = {1, NAN, 1};
  ck_assert_int_eq(firas_mesh_vertices(stls[0], zero, &v, &n, err, sizeof err), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_mesh_vertices(stls[0], nan3, &v, &n, err, sizeof err), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_mesh_vertices(NULL, one, &v, &n, err, sizeof err), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_mesh_vertices(stls[0], one, NULL, &n, err, sizeof err), FIRAS_ERR_INVALID_ARG);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"capsule", "primitives", 60, NULL, NULL, {FIRAS_TEST(test_primitives)}},
    {"capsule", "unions", 120, NULL, NULL, {FIRAS_TEST(test_unions)}},
    {"capsule", "degenerate", 0, NULL, NULL, {FIRAS_TEST(test_degenerate)}},
    {"capsule", "meshes", 60, NULL, NULL, {FIRAS_TEST(test_stl), FIRAS_TEST(test_dae_and_errors)}},
    {NULL}};
