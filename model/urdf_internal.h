/*
 * Private to the scenario loader: an arm imported from a URDF file
 * (docs/urdf.md). scenario_arm.c reads the scenario's "arm" keys into a
 * scn_urdf_arm_t; urdf.cpp parses the URDF with urdfdom and writes the
 * chain into the scenario (base, joints, tool), every error one line
 * through scn_fail() naming the URDF file and the element.
 */
#ifndef FIRAS_URDF_INTERNAL_H
#define FIRAS_URDF_INTERNAL_H

/* C++ includers: wrap this header in extern "C" (after <math.h> and
 * <cJSON.h>, which scenario_internal.h includes). */
#include "scenario_internal.h"

#define SCN_URDF_MAX_OVERRIDES 32 /* entries of locked_joints, capsules, ... */
#define SCN_URDF_MAX_DIRS 16      /* arm.package_path's directories */
#define SCN_URDF_PATH_MAX 4096

/* arm.locked_joints.NAME: the position a joint off the chain is fixed at. */
typedef struct {
  char name[FIRAS_NAME_LEN];
  double value; /* rad or m */
} scn_urdf_lock_t;

/* arm.joint_limits.NAME: [lower, upper] replacing the URDF's. */
typedef struct {
  char name[FIRAS_NAME_LEN];
  double lower, upper;
} scn_urdf_limits_t;

/* arm.capsules.NAME: a link's capsule, link frame, m. */
typedef struct {
  char name[FIRAS_NAME_LEN];
  double start[3], tip[3], radius;
} scn_urdf_capsule_t;

/* What the scenario's arm says, read and range-checked by scenario_arm.c. */
typedef struct {
  const char *urdf; /* arm.urdf as written (a path or a URI) */
  char base_link[FIRAS_NAME_LEN], tip_link[FIRAS_NAME_LEN];
  double tool[3];   /* in tip_link's frame, m */
  /* arm.package_path, each resolved against the scenario's folder */
  int num_dirs;
  char dirs[SCN_URDF_MAX_DIRS][SCN_URDF_PATH_MAX];
  int num_locks, num_limits, num_capsules;
  scn_urdf_lock_t locks[SCN_URDF_MAX_OVERRIDES];
  scn_urdf_limits_t limits[SCN_URDF_MAX_OVERRIDES];
  scn_urdf_capsule_t capsules[SCN_URDF_MAX_OVERRIDES];
} scn_urdf_arm_t;

/* The scenario's folder ("." for a text with no file), from c->source. */
void scn_scenario_dir(const ctx_t *c, char out[SCN_URDF_PATH_MAX]);

/*
 * Imports the arm a describes (path "arm" in messages) into s->joints,
 * s->num_joints and s->tool (s->base is the scenario's, set by the caller).
 * Reads the URDF file and the collision meshes of links without a capsule
 * override. Allocates while loading only, frees it all before returning.
 * Returns FIRAS_OK, FIRAS_ERR_SCENARIO (one line in c's buffer) or
 * FIRAS_ERR_NOMEM.
 */
firas_status_t scn_urdf_import(const ctx_t *c, const scn_urdf_arm_t *a,
                               firas_scenario_t *s);

/* The inertia checks of a hand-written link (scenario_arm.c): positive
 * definite and physically possible; `what` prefixes the message. */
firas_status_t scn_check_inertia(const ctx_t *c, const char *path,
                                 const char *what, const double v[6]);

#endif
