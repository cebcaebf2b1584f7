/*
 * The unlocking procedure's candidates (paper III), in the paper's order:
 * first a weighting of the attractive gains per axis, then intermediate
 * objective points chosen from the geometry of the object holding the
 * arm. docs/strategic.md says how and why. Internal to strategic/.
 */
#ifndef FIRAS_STRATEGIC_UNLOCK_H
#define FIRAS_STRATEGIC_UNLOCK_H

#include "geometry.h"

#define STRAT_MAX_DETOUR 3   /* points of one intermediate-point attempt */
#define STRAT_MAX_PLANS 8

typedef struct {
  int kind;           /* FIRAS_UNLOCK_ATTEMPT_T_KIND_* */
  double kp[3];       /* the gains it runs with, N/m */
  int num_points;     /* intermediate points passed in order, then the goal */
  double points[STRAT_MAX_DETOUR][3];
  int object;         /* scenario object it was chosen from (-1: none) */
} strat_plan_t;

/* What the lock looks like. */
typedef struct {
  double tool[3], goal[3];
  int object;          /* the object holding the arm (-1: none known) */
  double lo[3], hi[3]; /* the box around it and the objects clustered with
                          it (boxes within `clearance` of each other): what
                          a detour goes round, world, m */
  double normal[3];    /* unit: the holding object's push on the arm (its
                          distance gradient at the closest PSP), world */
  int planar;          /* the tool moves in a plane ... */
  double plane_normal[3]; /* ... of this normal */
  double clearance;    /* how far from the object's box a point is put, m */
  double base[3];      /* the arm's base, world, m */
  double reach;        /* the arm's reach from its base, m */
  double tool_radius;  /* the tool link's radius, m */
} strat_lock_t;

/* Fills up to max plans in the order to try them; returns how many. kp is
 * the action's attractive stiffness; gain_plans at most that many gain
 * weightings. Points inside an object, or beyond the arm's reach, are
 * never proposed. */
int strat_unlock_plans(const strat_world_t *w, const strat_lock_t *lock,
                       const double kp[3], int gain_plans, strat_plan_t *out,
                       int max);

/* The box of object i grown by every object whose box comes within gap of
 * it, and of those in turn (a cluster: a detour round one of them would
 * run into the next). */
void strat_cluster_box(const strat_world_t *w, int i, double gap,
                       double lo[3], double hi[3]);

#endif
