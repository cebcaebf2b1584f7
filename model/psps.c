/*
 * Automatic PSP placement (world.h: firas_psps_auto).
 *
 * Along every link capsule (radius r), from its start to its tip, PSPs
 * are placed evenly, both ends included, at most PSP_SPACING_RADII * r = r
 * apart (the contract allows a gap up to r). Each PSP's radius is that of
 * the sphere that covers its stretch of the capsule, sqrt(r^2 + (s/2)^2)
 * with s the spacing (at most 1.118 r): the spheres together contain the
 * whole capsule, so a PSP clearance > 0 proves the link clear, and the
 * clearance the PSPs see is never more than 0.118 r below the link's.
 * (With spheres of the link radius itself, a box edge could touch the link
 * between two of them while both stayed clear.)
 * A link of zero length (tip at the start) gets one PSP there.
 *
 * A link's first PSP is left out when it would repeat the previous link's
 * last one: the joint is revolute (its origin stays on the previous link
 * whatever q is), its capsule starts at its origin, that origin is the
 * previous link's tip, and the previous
 * radius is at least this one. The point is then covered, and the two
 * would only count the same repulsion twice.
 *
 * The tool point comes last, on the last link, with the radius of the
 * largest sphere about it inside the last link's capsule (the link radius
 * on the axis, 0 when the tool is outside the capsule). If the last PSP
 * placed is already there with at least that radius, it serves as the
 * tool's PSP: either way the tool's PSP is the last one.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "firas/world.h"

#define PSP_SPACING_RADII 1.0
#define SAME_POINT_M 1e-12

static double dist3(const double a[3], const double b[3])
{
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Distance from x to the segment from s to t. */
static double segment_distance(const double s[3], const double t[3],
                               const double x[3])
{
  double e[3] = {t[0] - s[0], t[1] - s[1], t[2] - s[2]};
  double w[3] = {x[0] - s[0], x[1] - s[1], x[2] - s[2]};
  double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  double u = ee > 0 ? (w[0] * e[0] + w[1] * e[1] + w[2] * e[2]) / ee : 0.0;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  double p[3] = {s[0] + u * e[0], s[1] + u * e[1], s[2] + u * e[2]};
  return dist3(p, x);
}

/* Appends one PSP; counts it even when there is no room, so the caller
 * learns how many are needed. */
static void emit(firas_psp_spec_t *out, int max, int *n,
                 firas_psp_spec_t *last, int link, const double p[3], double r)
{
  last->link = link;
  memcpy(last->point, p, sizeof last->point);
  last->radius = r;
  if (*n < max) out[*n] = *last;
  (*n)++;
}

/* *num receives the number of PSPs needed, also when more than max. */
firas_status_t firas_psps_auto(const firas_scenario_t *sc,
                               firas_psp_spec_t *out, int max, int *num)
{
  if (sc == NULL || num == NULL || max < 0 || (out == NULL && max > 0))
    return FIRAS_ERR_INVALID_ARG;
  *num = 0;
  if (sc->num_joints < 1 || sc->num_joints > FIRAS_MAX_JOINTS)
    return FIRAS_ERR_INVALID_ARG;
  int n = 0;
  firas_psp_spec_t prev_psp = {-1, {0, 0, 0}, 0};
  for (int i = 0; i < sc->num_joints; i++) {
    const firas_joint_spec_t *j = &sc->joints[i];
    const double *t = j->tip, *s = j->start, zero[3] = {0, 0, 0};
    double r = j->radius, L = dist3(t, s);
    if (!(r > 0) || !isfinite(r) || !isfinite(L)) return FIRAS_ERR_INVALID_ARG;
    /* intervals: the fewest with spacing <= PSP_SPACING_RADII r (a ratio
     * that is an integer up to rounding takes that integer) */
    double ratio = L / (PSP_SPACING_RADII * r);
    if (ratio > 1e6) return FIRAS_ERR_SIZE; /* far beyond any max */
    int k = L > 0 ? (int)ceil(ratio * (1 - 1e-12)) : 0;
    if (L > 0 && k < 1) k = 1;
    const double half = k > 0 ? 0.5 * L / k : 0.0, R = sqrt(r * r + half * half);
    int first = 0;
    if (i > 0) {
      const firas_joint_spec_t *prev = &sc->joints[i - 1];
      if (j->type == FIRAS_JOINT_REVOLUTE &&
          dist3(s, zero) <= SAME_POINT_M &&
          dist3(j->origin.xyz, prev->tip) <= SAME_POINT_M &&
          R <= prev_psp.radius)
        first = 1;
    }
    for (int m = first; m <= k; m++) {
      double u = k > 0 ? (double)m / k : 0.0;
      double p[3] = {s[0] + u * (t[0] - s[0]), s[1] + u * (t[1] - s[1]),
                     s[2] + u * (t[2] - s[2])};
      emit(out, max, &n, &prev_psp, i, p, R);
    }
  }
  int last = sc->num_joints - 1;
  const firas_joint_spec_t *lj = &sc->joints[last];
  double rt = lj->radius - segment_distance(lj->start, lj->tip, sc->tool);
  if (!(rt > 0)) rt = 0;
  int have = n > 0 && prev_psp.link == last &&
             dist3(prev_psp.point, sc->tool) <= SAME_POINT_M &&
             prev_psp.radius >= rt;
  if (!have) emit(out, max, &n, &prev_psp, last, sc->tool, rt);
  *num = n;
  return n <= max ? FIRAS_OK : FIRAS_ERR_SIZE;
}
