/*
 * Automatic PSP placement (firas_psps_auto, model/psps.c): coverage of every
 * link capsule with no gap, checked in the world at many configurations, on
 * every shipped scenario and on generated chains; the tool point; the size
 * limit.
 *
 * usage: test_psps [coverage|rules]   (no argument: all)
 */
#include "check_main.h"
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/world.h"

#ifndef FIRAS_SCENARIO_DIR
#error "FIRAS_SCENARIO_DIR must name the scenarios/ directory"
#endif

static firas_scenario_t sc;
static firas_psp_spec_t psps[FIRAS_MAX_PSPS + 8];

#define ck_assert_close(a, b, tol)                                             \
  ck_assert_msg(fabs((a) - (b)) <= (tol), "%s = %.12g, expected %.12g (+-%g)", \
                #a, (double)(a), (double)(b), (double)(tol))

/* ---- generated chains ---------------------------------------------------- */

/*
 * n joints with varied geometry: revolute and prismatic, axes along x, y, z
 * and oblique, radii 0.02 .. 0.05 (growing and shrinking), links of length
 * 0 .. 0.31 along oblique directions, joints at the previous tip or offset
 * from it, a tool beyond the last tip. `zero_every` > 0 makes every such
 * link zero-length.
 */
static void chain_json(int n, int zero_every, char *buf, size_t len)
{
  size_t off = 0;
#define OUT(...) off += (size_t)snprintf(buf + off, off < len ? len - off : 0, __VA_ARGS__)
  static const char *axes[] = {"[0,0,1]", "[0,1,0]", "[1,0,0]", "[0.6,0,0.8]"};
  static const double radii[] = {0.05, 0.03, 0.04, 0.02, 0.045};
  static const double dirs[][3] = {
      {0, 0, 1}, {0.6, 0, 0.8}, {0, 0.8, 0.6}, {0.48, 0.6, 0.64}};
  double prev_tip[3] = {0, 0, 0};
  OUT("{\"name\": \"gen%d\", \"gravity\": [0, 0, -9.81], \"arm\": {"
      "\"base\": {\"xyz\": [0.1, -0.2, 0.3], \"rpy\": [0.1, 0.2, 0.3]}, "
      "\"joints\": [", n);
  for (int i = 0; i < n; i++) {
    int prismatic = i % 3 == 2;
    double L = (zero_every > 0 && i % zero_every == zero_every - 1)
                   ? 0.0 : 0.07 + 0.06 * (i % 5);
    const double *d = dirs[i % 4];
    double o[3] = {prev_tip[0], prev_tip[1], prev_tip[2]};
    if (i % 4 == 1) o[0] += 0.02; /* a joint away from the previous tip */
    OUT("%s{\"name\": \"j%d\", \"type\": \"%s\", "
        "\"origin\": {\"xyz\": [%.17g, %.17g, %.17g], \"rpy\": [%.2f, %.2f, %.2f]}, "
        "\"axis\": %s, \"limits\": {\"lower\": %s, \"upper\": %s, "
        "\"effort\": 100, \"velocity\": 3}, \"link\": {\"mass\": 1.0, "
        "\"com\": [0, 0, 0], \"shape\": {\"tip\": [%.17g, %.17g, %.17g], "
        "\"radius\": %.17g}}}",
        i ? "," : "", i, prismatic ? "prismatic" : "revolute", o[0], o[1], o[2],
        0.1 * (i % 4), -0.2 * (i % 3), 0.3 * (i % 2), axes[i % 4],
        prismatic ? "-0.25" : "-2.5", prismatic ? "0.3" : "2.5", L * d[0],
        L * d[1], L * d[2], radii[i % 5]);
    for (int k = 0; k < 3; k++) prev_tip[k] = L * d[k];
  }
  OUT("], \"tool\": [%.17g, %.17g, %.17g]}, \"initial\": {\"q\": [",
      prev_tip[0] * 1.2, prev_tip[1] * 1.2, prev_tip[2] * 1.2 + 0.05);
  for (int i = 0; i < n; i++) OUT("%s0.1", i ? ", " : "");
  OUT("]}, \"control\": {\"kp\": 50, \"xi1\": 1, \"xi2\": 20}, "
      /* the goal at the first joint (in reach), tolerant enough to be in
       * the plane of a chain whose tool moves in one */
      "\"plan\": [{\"op\": \"move\", \"goal\": [0.1, -0.2, 0.3], "
      "\"tolerance\": 0.5, \"timeout\": 8}], \"sim\": {\"dt\": 0.001}}");
#undef OUT
  ck_assert_uint_lt(off, len);
}

static void load_chain(int n, int zero_every)
{
  static char json[65536];
  char err[FIRAS_ERR_LEN];
  chain_json(n, zero_every, json, sizeof json);
  ck_assert_msg(firas_scenario_parse(json, "chain", &sc, err, sizeof err) ==
                    FIRAS_OK, "%s", err);
}

/* ---- coverage ------------------------------------------------------------ */

static double dist3(const double a[3], const double b[3])
{
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Smallest distance from x to the surface of any PSP sphere (< 0 inside). */
static double to_psps(const double (*centres)[3], int num, const double x[3])
{
  double best = INFINITY;
  for (int k = 0; k < num; k++)
    best = fmin(best, dist3(centres[k], x) - psps[k].radius);
  return best;
}

static unsigned long long rng_state = 12345;
static double uniform(void)
{
  rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rng_state >> 11) / 9007199254740992.0;
}

#define AXIS_SAMPLES 160
#define RING 8

/*
 * For sc's automatic PSPs, at q0 and `configs` random configurations:
 *  - every point of every link's axis lies inside some PSP sphere (the
 *    spheres touch: no gap at all, well within the contract's "no gap
 *    wider than the link radius", i.e. within 1.5 r of a PSP centre);
 *  - every point of every capsule's surface is within (sqrt 2 - 1) r of
 *    some PSP sphere (what touching spheres guarantee).
 * Returns the worst axis and surface figures, in link radii.
 */
static void check_coverage(const char *what, int configs, double *worst_axis,
                           double *worst_surface)
{
  int num = 0;
  ck_assert_msg(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num) == FIRAS_OK,
                "%s: placement failed (%d needed)", what, num);
  ck_assert_int_gt(num, 0);
  firas_model_t *model = NULL;
  firas_data_t *data = NULL;
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  double (*centres)[3] = malloc(sizeof(double[3]) * (size_t)num);
  ck_assert_ptr_nonnull(centres);
  *worst_axis = -INFINITY;
  *worst_surface = -INFINITY;
  for (int c = 0; c <= configs; c++) {
    double q[FIRAS_MAX_JOINTS];
    for (int i = 0; i < sc.num_joints; i++) {
      const firas_joint_spec_t *j = &sc.joints[i];
      q[i] = c == 0 ? sc.q0[i] : j->lower + (j->upper - j->lower) * uniform();
    }
    ck_assert_int_eq(firas_fk(model, data, q), FIRAS_OK);
    for (int k = 0; k < num; k++)
      firas_point_position(model, data, psps[k].link, psps[k].point,
                           centres[k]);
    for (int i = 0; i < sc.num_joints; i++) {
      const firas_joint_spec_t *j = &sc.joints[i];
      const double *t = j->tip, *st = j->start, r = j->radius;
      const double ax[3] = {t[0] - st[0], t[1] - st[1], t[2] - st[2]};
      /* two unit vectors across the axis, for rings on the surface */
      double L = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
      double a[3] = {0, 0, 1}, e1[3], e2[3];
      if (L > 0)
        for (int k = 0; k < 3; k++) a[k] = ax[k] / L;
      double h[3] = {fabs(a[0]) < 0.9 ? 1.0 : 0.0, fabs(a[0]) < 0.9 ? 0.0 : 1.0,
                     0};
      e1[0] = a[1] * h[2] - a[2] * h[1];
      e1[1] = a[2] * h[0] - a[0] * h[2];
      e1[2] = a[0] * h[1] - a[1] * h[0];
      double n1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (int k = 0; k < 3; k++) e1[k] /= n1;
      e2[0] = a[1] * e1[2] - a[2] * e1[1];
      e2[1] = a[2] * e1[0] - a[0] * e1[2];
      e2[2] = a[0] * e1[1] - a[1] * e1[0];
      for (int s = 0; s <= AXIS_SAMPLES; s++) {
        double u = (double)s / AXIS_SAMPLES;
        double pl[3] = {st[0] + u * ax[0], st[1] + u * ax[1], st[2] + u * ax[2]},
               pw[3];
        firas_point_position(model, data, i, pl, pw);
        double d = to_psps((const double(*)[3])centres, num, pw);
        ck_assert_msg(d <= r / 2, "%s: config %d, link %d, axis at %.4f: "
                      "%.4g m from every PSP sphere, more than r/2 = %.4g "
                      "(the contract's gap rule)", what, c, i, u, d, r / 2);
        ck_assert_msg(d <= 1e-9, "%s: config %d, link %d, axis at %.4f: "
                      "outside every PSP sphere by %.4g m (a gap)", what, c, i,
                      u, d);
        *worst_axis = fmax(*worst_axis, d / r);
        for (int g = 0; g < RING; g++) {
          double ang = 2 * 3.14159265358979323846 * g / RING;
          double sl[3];
          for (int k = 0; k < 3; k++)
            sl[k] = pl[k] + r * (cos(ang) * e1[k] + sin(ang) * e2[k]);
          firas_point_position(model, data, i, sl, pw);
          double ds = to_psps((const double(*)[3])centres, num, pw);
          /* the spheres contain the whole capsule */
          ck_assert_msg(ds <= 1e-9,
                        "%s: config %d, link %d, surface at %.4f: %.4g m "
                        "outside every PSP sphere", what, c, i, u, ds);
          *worst_surface = fmax(*worst_surface, ds / r);
        }
      }
    }
  }
  free(centres);
  firas_data_destroy(data);
  firas_model_destroy(model);
}

static int ends_with(const char *s, const char *suffix)
{
  size_t a = strlen(s), b = strlen(suffix);
  return a >= b && strcmp(s + a - b, suffix) == 0;
}

START_TEST(test_coverage_shipped)
{
  DIR *d = opendir(FIRAS_SCENARIO_DIR);
  ck_assert_ptr_nonnull(d);
  int count = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!ends_with(e->d_name, ".json")) continue;
    char path[1024], err[FIRAS_ERR_LEN];
    snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, e->d_name);
    ck_assert_msg(firas_scenario_load(path, &sc, err, sizeof err) == FIRAS_OK,
                  "%s", err);
    double wa, ws;
    check_coverage(e->d_name, 8, &wa, &ws);
    int num = 0;
    firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num);
    printf("%-24s %2d joints, %3d PSPs; worst axis %+.3f r, surface %.3f r\n",
           e->d_name, sc.num_joints, num, wa, ws);
    count++;
  }
  closedir(d);
  ck_assert_int_ge(count, 3);
}
END_TEST

START_TEST(test_coverage_chain12)
{
  double wa, ws;
  load_chain(12, 0);
  ck_assert_int_eq(sc.num_joints, 12);
  check_coverage("chain12", 10, &wa, &ws);
  printf("chain12: worst axis %+.3f r, surface %.3f r\n", wa, ws);
  /* with zero-length links among them */
  load_chain(12, 3);
  check_coverage("chain12 with zero-length links", 6, &wa, &ws);
  load_chain(FIRAS_MAX_JOINTS, 2);
  check_coverage("chain16", 4, &wa, &ws);
}
END_TEST

/* ---- rules --------------------------------------------------------------- */

START_TEST(test_spacing_and_ends)
{
  load_chain(12, 0);
  int num = 0;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  for (int k = 0; k < num; k++) {
    ck_assert(psps[k].link >= 0 && psps[k].link < sc.num_joints);
    ck_assert(psps[k].radius >= 0);
  }
  for (int i = 0; i < sc.num_joints; i++) {
    const firas_joint_spec_t *j = &sc.joints[i];
    int first = -1, last = -1;
    for (int k = 0; k < num - 1; k++) /* the tool's is the last */
      if (psps[k].link == i) {
        if (first < 0) first = k;
        if (last >= 0) { /* at most r apart, each covering its stretch */
          const double s = dist3(psps[k].point, psps[last].point);
          ck_assert_double_le(s, j->radius * (1 + 1e-12));
          ck_assert_close(psps[k].radius, sqrt(j->radius * j->radius + s * s / 4), 1e-12);
        }
        last = k;
      }
    ck_assert_int_ge(last, 0);
    const double zero[3] = {0, 0, 0};
    /* the tip is always a PSP; the origin is one unless the previous
     * link's tip PSP is the same point for every q */
    ck_assert_double_le(dist3(psps[last].point, j->tip), 1e-15);
    int shared = i > 0 && j->type == FIRAS_JOINT_REVOLUTE &&
                 dist3(j->origin.xyz, sc.joints[i - 1].tip) < 1e-12 &&
                 j->radius <= sc.joints[i - 1].radius &&
                 psps[first].radius <= sc.joints[i - 1].radius * 1.2;
    if (!shared) ck_assert_double_le(dist3(psps[first].point, zero), 1e-15);
  }
}
END_TEST

START_TEST(test_zero_length_link)
{
  load_chain(6, 3); /* links 2 and 5 have their tip at the origin */
  ck_assert_close(sc.joints[2].tip[2], 0, 0);
  int num = 0, on2 = 0;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  for (int k = 0; k < num; k++) on2 += psps[k].link == 2;
  /* joint 2 is prismatic: its origin moves off link 1's tip, so it keeps
   * its own single PSP */
  ck_assert_int_eq(sc.joints[2].type, FIRAS_JOINT_PRISMATIC);
  ck_assert_int_eq(on2, 1);
  /* a single-joint arm whose only link is a sphere: one PSP, plus the
   * tool's unless the tool is at the origin */
  load_chain(1, 1);
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  ck_assert_int_eq(num, 2);
  ck_assert_close(psps[0].radius, sc.joints[0].radius, 0);
  sc.tool[0] = sc.tool[1] = sc.tool[2] = 0;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  ck_assert_int_eq(num, 1);
}
END_TEST

START_TEST(test_tool_point)
{
  char path[1024], err[FIRAS_ERR_LEN];
  int num = 0;
  /* theta4: the tool is 0.05 m beyond the last tip, outside the capsule */
  snprintf(path, sizeof path, "%s/theta4.json", FIRAS_SCENARIO_DIR);
  ck_assert_msg(firas_scenario_load(path, &sc, err, sizeof err) == FIRAS_OK,
                "%s", err);
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  int last = sc.num_joints - 1;
  ck_assert_int_eq(psps[num - 1].link, last);
  ck_assert_double_le(dist3(psps[num - 1].point, sc.tool), 0);
  ck_assert_close(psps[num - 1].radius, 0, 0);
  /* the loader stores the same list */
  ck_assert_int_eq(sc.psps_given, 0);
  ck_assert_int_eq(sc.num_psps, num);
  for (int k = 0; k < num; k++) {
    ck_assert_int_eq(sc.psps[k].link, psps[k].link);
    ck_assert_double_le(dist3(sc.psps[k].point, psps[k].point), 0);
    ck_assert_close(sc.psps[k].radius, psps[k].radius, 0);
  }
  /* on the axis, inside the capsule: the link's radius less nothing */
  double r = sc.joints[last].radius;
  sc.tool[0] = 0;
  sc.tool[1] = 0;
  sc.tool[2] = sc.joints[last].tip[2] / 2;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  ck_assert_close(psps[num - 1].radius, r, 1e-15);
  /* off the axis by r/2: the sphere about it that fits in the capsule */
  sc.tool[0] = r / 2;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num), FIRAS_OK);
  ck_assert_close(psps[num - 1].radius, r / 2, 1e-15);
  /* at the tip: the tip's PSP serves as the tool's, not repeated */
  memcpy(sc.tool, sc.joints[last].tip, sizeof sc.tool);
  int with_tip = 0;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &with_tip),
                   FIRAS_OK);
  ck_assert_int_eq(with_tip, num - 1);
  ck_assert_double_le(dist3(psps[with_tip - 1].point, sc.tool), 0);
}
END_TEST

START_TEST(test_size_limit)
{
  load_chain(12, 0);
  int num = 0, needed = 0;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &needed),
                   FIRAS_OK);
  /* too small a buffer: FIRAS_ERR_SIZE, the count needed, no overrun */
  firas_psp_spec_t canary = {77, {7, 7, 7}, 7};
  for (int k = 0; k < FIRAS_MAX_PSPS + 8; k++) psps[k] = canary;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, 5, &num), FIRAS_ERR_SIZE);
  ck_assert_int_eq(num, needed);
  ck_assert_int_ne(psps[4].link, 77);
  ck_assert_int_eq(psps[5].link, 77);
  ck_assert_int_eq(firas_psps_auto(&sc, NULL, 0, &num), FIRAS_ERR_SIZE);
  ck_assert_int_eq(num, needed);
  ck_assert_int_eq(firas_psps_auto(&sc, psps, needed, &num), FIRAS_OK);
  /* bad arguments */
  ck_assert_int_eq(firas_psps_auto(NULL, psps, 5, &num), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_psps_auto(&sc, psps, 5, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_psps_auto(&sc, NULL, 5, &num), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_psps_auto(&sc, psps, -1, &num), FIRAS_ERR_INVALID_ARG);
  sc.joints[3].radius = 0;
  ck_assert_int_eq(firas_psps_auto(&sc, psps, FIRAS_MAX_PSPS, &num),
                   FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* ---- runner -------------------------------------------------------------- */

const firas_tcase_t firas_tcases[] = {
    {"psps", "coverage", 120, NULL, NULL,
     {FIRAS_TEST(test_coverage_shipped), FIRAS_TEST(test_coverage_chain12)}},
    {"psps", "rules", 0, NULL, NULL,
     {FIRAS_TEST(test_spacing_and_ends), FIRAS_TEST(test_zero_length_link), FIRAS_TEST(test_tool_point), FIRAS_TEST(test_size_limit)}},
    {NULL}};
