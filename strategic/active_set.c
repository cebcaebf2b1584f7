/* The evolutive procedure: the active objects and PSPs (active_set.h). */
#include "active_set.h"

#include <math.h>
#include <string.h>

/* Clearance of object i from the route swept by the tool's link radius
 * (tool to route[0] to ...), m: exact where its bounding ball says it can
 * be within `reach`. */
static double route_gap(const strat_world_t *w, int i, const double tool[3],
                        const double (*route)[3], int num_route,
                        const firas_object_t *obj, double tool_r, double reach)
{
  double best = INFINITY;
  int nseg = num_route > 0 ? num_route : 1; /* no route: the tool's ball */
  for (int k = 0; k < nseg; k++) {
    const double *from = k == 0 ? tool : route[k - 1];
    const double *to = num_route > 0 ? route[k] : tool;
    firas_capsule_t seg = {{from[0], from[1], from[2]}, {to[0], to[1], to[2]},
                           tool_r};
    double d = strat_capsule_ball_gap(w, i, &seg);
    if (d <= reach)
      d = strat_capsule_clearance(&seg, obj);
    if (d < best)
      best = d;
  }
  return best;
}

/* Clearance of link l from object i, exact only when the ball says it can
 * be within `reach`. */
static double link_gap(const strat_world_t *w, const firas_capsule_t *cap,
                       int i, const int *use_voids, double reach)
{
  double lb = strat_capsule_ball_gap(w, i, cap);
  if (lb > reach)
    return lb;
  const firas_object_t *o = use_voids[i] ? &w->with_voids[i] : &w->solid[i];
  return strat_capsule_clearance(cap, o);
}

int strat_active_update(const strat_world_t *w, const firas_scenario_t *sc,
                        const firas_capsule_t *caps, const double tool[3],
                        const double (*route)[3], int num_route,
                        const int *use_voids, double margin, int full,
                        strat_active_t *a)
{
  strat_active_t next;
  memset(&next, 0, sizeof next);
  const int n = sc->num_joints;
  int by_route = 0;
  for (int i = 0; i < w->num_objects; i++) {
    if (!w->present[i])
      continue; /* absent (WORLD): never active */
    /* a moving object: what it can travel before the next selection too */
    double infl = sc->objects[i].influence + w->travel[i];
    double enter = infl + margin, stay = infl + 1.5 * margin;
    double reach = a->object[i] ? stay : enter;
    const firas_object_t *obj = use_voids[i] ? &w->with_voids[i] : &w->solid[i];
    int on = full;
    if (!on && route_gap(w, i, tool, route, num_route, obj,
                         sc->joints[n - 1].radius, reach) <= reach) {
      on = 1;
      by_route = 1;
    }
    for (int l = 0; l < n; l++) {
      double lreach = a->link[l] ? stay : enter;
      if (!full && !on && link_gap(w, &caps[l], i, use_voids, reach) > reach)
        continue;
      on = 1;
      if (full || link_gap(w, &caps[l], i, use_voids, lreach) <= lreach)
        next.link[l] = 1;
    }
    next.object[i] = on;
  }
  if (by_route)
    next.link[n - 1] = 1;
  for (int i = 0; i < w->num_objects; i++)
    next.num_objects += next.object[i];
  for (int l = 0; l < n; l++)
    next.num_links += next.link[l];
  int changed = memcmp(next.object, a->object, sizeof next.object) != 0 ||
                memcmp(next.link, a->link, sizeof next.link) != 0;
  *a = next;
  return changed;
}
