/*
 * The decision level's world representation (paper: the top level holds
 * the representation of the environment the lower levels draw on), without
 * the bus: the latest observation of every scenario object (OBJECTS, the
 * plant's sensor), checked, versioned, and when WORLD must go out: on every
 * new observation and at least every WORLD_PERIOD_NS of wall time (a
 * restarted strategic or execution level learns the world within it even
 * when nothing is observed). main.c moves the bytes; tests drive this
 * directly. Internal to decision/ and its tests. Nothing here allocates.
 */
#ifndef FIRAS_DECISION_WORLD_MODEL_H
#define FIRAS_DECISION_WORLD_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "firas/bus.h" /* firas_poses_msg_t */
#include "firas/scenario.h"

#define WORLD_PERIOD_NS 100000000LL /* WORLD at least every 100 ms */
#define WORLD_QUAT_TOL 1e-6         /* |q| within this of 1 */

typedef struct {
  int num_objects;          /* the scenario's */
  firas_poses_msg_t world;  /* what WORLD carries: the observation's utime
                               and tick, the version, the poses */
  int observed;             /* 1 once an observation was taken */
  int64_t last_publish_ns;  /* wall time of the last WORLD */
  int64_t changes;          /* observations that changed the world */
} world_model_t;

/* Empty (nothing observed, version 0) for a scenario of num_objects. */
void world_model_init(world_model_t *w, int num_objects);

/* What world_model_on_objects made of an observation. */
typedef enum {
  WORLD_NEW = 0,    /* taken: publish WORLD now (version +1 if it changed) */
  WORLD_REPEAT,     /* the tick of the last one again (a lockstep plant
                       offering its state again): WORLD again, unchanged
                       (a level may wait for it) */
  WORLD_REFUSED     /* invalid or older: `why` says which field */
} world_result_t;

/*
 * An OBJECTS (decoded, fixed storage). Checked before use: num_objects
 * equal to the scenario's, present 0 or 1, every number finite, unit
 * quaternions (WORLD_QUAT_TOL), tick and utime not older than the last
 * observation's. A new observation replaces the world whole; the version
 * increases when any object's presence or pose differs from the last.
 * `why` (may be NULL) receives one line for a refusal.
 */
world_result_t world_model_on_objects(world_model_t *w, const firas_poses_msg_t *m,
                                      char *why, size_t why_len);

/* 1 when WORLD is due at wall time now_ns without a new observation (one
 * was taken, and WORLD_PERIOD_NS passed since the last WORLD), else 0. */
int world_model_due(const world_model_t *w, int64_t now_ns);

/* WORLD was published at now_ns. */
void world_model_published(world_model_t *w, int64_t now_ns);

/* The message to publish (firas_world_encode_fixed). */
const firas_poses_msg_t *world_model_world(const world_model_t *w);

/* The scenario's objects as the world has them now, for the global
 * planner: out[k] is rest[i] displaced by its observed displacement, for
 * every i present (absent ones left out; before any observation, presence
 * and displacement from the scenario's motion at t = 0). out holds
 * FIRAS_MAX_OBJECTS; indices[k] = i when indices is not NULL. Returns how
 * many, or -1 (NULL, n not the world's count). */
int world_model_objects(const world_model_t *w, const firas_object_spec_t *rest, int n,
                        firas_object_spec_t *out, int *indices);

#endif
