/* The evolutive procedure: the active objects and PSPs (active_set.h). */
#include "active_set.h"

#include <string.h>

/* Smallest clearance of object i's bounding ball from the route, m. */
static double route_gap(const strat_world_t *w, int i, const double tool[3],
                        const double (*route)[3], int num_route)
{
  double best = strat_point_segment(w->centre[i], tool, tool) - w->radius[i];
  const double *from = tool;
  for (int k = 0; k < num_route; k++) {
    double d = strat_point_segment(w->centre[i], from, route[k]) - w->radius[i];
    if (d < best)
      best = d;
    from = route[k];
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
    double infl = sc->objects[i].influence;
    double enter = infl + margin, stay = infl + 1.5 * margin;
    double reach = a->object[i] ? stay : enter;
    double tool_r = sc->joints[n - 1].radius;
    int on = full;
    if (!on && route_gap(w, i, tool, route, num_route) - tool_r <= reach) {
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
