/**
 * @file scenario.h
 * @brief A run's description, loaded from a scenario JSON file.
 *
 * Keys, units and defaults are documented in docs/scenarios.md. Loading
 * validates everything; a bad file yields FIRAS_ERR_SCENARIO and one line
 * "FILE: JSON.PATH: what was expected" in the caller's error buffer.
 * The struct is plain data of fixed size: copy it freely.
 */
#ifndef FIRAS_SCENARIO_H
#define FIRAS_SCENARIO_H

#include <stddef.h>

#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FIRAS_MAX_JOINTS 16
#define FIRAS_MAX_PLAN 32
#define FIRAS_NAME_LEN 64
#define FIRAS_ERR_LEN 512

typedef struct {
  double xyz[3]; /**< translation, m */
  double rpy[3]; /**< URDF fixed-axis roll, pitch, yaw, rad: R = Rz(y) Ry(p) Rx(r) */
} firas_pose_t;

typedef enum {
  FIRAS_JOINT_REVOLUTE = 0,
  FIRAS_JOINT_PRISMATIC = 1
} firas_joint_type_t;

/** One joint and the link it moves (URDF style). */
typedef struct {
  char name[FIRAS_NAME_LEN];
  firas_joint_type_t type;
  firas_pose_t origin; /**< joint frame in the parent link frame */
  double axis[3];      /**< unit axis in the joint frame (normalised on load) */
  double lower, upper; /**< position limits, rad or m; lower < upper */
  double effort;       /**< torque/force limit, N.m or N; > 0 */
  double velocity;     /**< speed limit, rad/s or m/s; > 0 */
  /* link */
  double mass;       /**< kg, > 0 */
  double com[3];     /**< centre of mass in the link frame, m */
  double inertia[6]; /**< ixx iyy izz ixy ixz iyz about the com, link axes, kg.m^2 */
  int inertia_given; /**< 0: inertia was computed as a solid capsule */
  double start[3];   /**< capsule runs from start (link frame, m; [0, 0, 0]
                            unless the file or a URDF's geometry says otherwise) */
  double tip[3];     /**< ... to tip (link frame), m */
  double radius;     /**< capsule radius, m; > 0 */
} firas_joint_spec_t;

/* ---- Environment (obstacles issue) ------------------------------------ */

#define FIRAS_MAX_OBJECTS 32
#define FIRAS_MAX_OBJECT_PRIMS 8 /**< primitives per object; voids likewise */
#define FIRAS_MAX_PRIM_SIZE 100.0 /**< m: a primitive's size entries are in (0, 100] */
#define FIRAS_MAX_PSPS 256

typedef enum {
  FIRAS_PRIM_BOX = 0,      /**< size: half-extents a, b, c */
  FIRAS_PRIM_CYLINDER,     /**< size: radius, half_height (axis z) */
  FIRAS_PRIM_CONE,         /**< size: base radius, half_height (axis z, apex at +z) */
  FIRAS_PRIM_SPHERE,       /**< size: radius (loader copies it to all three) */
  FIRAS_PRIM_ELLIPSOID,    /**< size: semi-axes a, b, c */
  FIRAS_PRIM_SUPERQUADRIC  /**< size: semi-axes a, b, c; exponents given */
} firas_prim_type_t;

/** One primitive: a true shape and its implicit superquadric envelope. */
typedef struct {
  firas_prim_type_t type;
  firas_pose_t pose;   /**< primitive frame in the world */
  double size[3];      /**< m, meaning per type above; all in (0, FIRAS_MAX_PRIM_SIZE] after loading */
  double exponents[3]; /**< superquadric only (given, each >= 2): f = sum |x_i/a_i|^e_i - 1;
                            0 for the other types (their envelope is fixed, see world.h) */
} firas_prim_spec_t;

typedef enum {
  FIRAS_CONTACT_PHYSICAL = 0, /**< the arm bumps into it (ODE contact joints) */
  FIRAS_CONTACT_SENSED = 1    /**< contacts are detected and reported only */
} firas_contact_mode_t;

/** How an object moves (docs/scenarios.md, "objects[i].motion"): a rigid
 *  translation of its scenario geometry by a displacement d(t), m, at sim
 *  time t, s (firas_object_motion_at, motion.h). */
typedef enum {
  FIRAS_MOTION_NONE = 0,  /**< at rest: d = 0 */
  FIRAS_MOTION_LINEAR,    /**< d = velocity (clamp(t - start_s, 0, duration_s)) */
  FIRAS_MOTION_PERIODIC,  /**< d = amplitude sin(2 pi t / period_s + phase) axis */
  FIRAS_MOTION_WAYPOINTS  /**< d linear between timed displacements, held
                               before the first and after the last */
} firas_motion_kind_t;

#define FIRAS_MAX_WAYPOINTS 16 /**< timed displacements of one motion */

typedef struct {
  firas_motion_kind_t kind;
  double velocity[3];  /**< LINEAR: m/s, world frame */
  double start_s;      /**< LINEAR: s of sim time, >= 0 */
  double duration_s;   /**< LINEAR: s, > 0 (INFINITY: for ever) */
  double axis[3];      /**< PERIODIC: unit, world frame (normalised on load) */
  double amplitude;    /**< PERIODIC: m, > 0 */
  double period_s;     /**< PERIODIC: s, > 0 */
  double phase;        /**< PERIODIC: rad */
  int num_waypoints;   /**< WAYPOINTS: 1..FIRAS_MAX_WAYPOINTS, else 0 */
  double waypoint_t[FIRAS_MAX_WAYPOINTS];    /**< s, strictly increasing, >= 0 */
  double waypoint_d[FIRAS_MAX_WAYPOINTS][3]; /**< displacement there, m */
} firas_motion_spec_t;

/** An object: theta = union of primitives minus union of voids (paper II.1). */
typedef struct {
  char name[FIRAS_NAME_LEN];
  int num_primitives; /**< >= 1 */
  firas_prim_spec_t primitives[FIRAS_MAX_OBJECT_PRIMS];
  int num_voids;      /**< >= 0; each void lies inside the union of primitives */
  firas_prim_spec_t voids[FIRAS_MAX_OBJECT_PRIMS];
  double eta;         /**< repulsion gain (object's own, else control.eta), > 0 */
  double influence;   /**< m from the surface (own, else control.influence), > 0 */
  firas_contact_mode_t contact;
  firas_motion_spec_t motion; /**< kind NONE: at rest (the field's objects
                                   ignore it: their geometry is current) */
  double appears_at;    /**< s of sim time it is present from (default 0) */
  double disappears_at; /**< s it is gone from, > appears_at; 0: never (the
                             default, so a zeroed spec is a static object) */
} firas_object_spec_t;

typedef enum {
  FIRAS_POTENTIAL_PAPER = 0,   /**< V = eta (1/f - 1/f0)^2 on the envelope f */
  FIRAS_POTENTIAL_DISTANCE = 1 /**< V = 1/2 eta (1/rho - 1/rho0)^2 on the true distance */
} firas_potential_form_t;

/** A potential-submitted point: fixed on a link, with the link's radius around it. */
typedef struct {
  int link;         /**< 0..num_joints-1 */
  double point[3];  /**< in the link frame, m */
  double radius;    /**< m, >= 0: clearance is measured from this sphere's surface */
} firas_psp_spec_t;

/** Operations of a plan (docs/scenarios.md, "plan[k]"). */
typedef enum {
  FIRAS_OP_MOVE = 0, /**< the tool to goal */
  FIRAS_OP_PATH,     /**< the tool through path[] in order, ending at goal */
  FIRAS_OP_HOLD      /**< the tool held at goal for hold_s */
} firas_op_type_t;

#define FIRAS_MAX_PATH 32 /**< points of a path op */
#define FIRAS_MAX_VIA 16  /**< via-points of an op */

/** An attitude constraint on the tool frame (the last link's). */
typedef enum {
  FIRAS_ATTITUDE_NONE = 0,
  FIRAS_ATTITUDE_AXIS,  /**< tool_axis (tool frame) toward direction (world) */
  FIRAS_ATTITUDE_FRAME  /**< the tool frame's orientation at rpy (world) */
} firas_attitude_kind_t;

typedef struct {
  firas_attitude_kind_t kind;
  double tool_axis[3]; /**< AXIS: unit, tool frame */
  double direction[3]; /**< AXIS: unit, world frame */
  double rpy[3];       /**< FRAME: URDF roll-pitch-yaw in the world, rad */
  double angle;        /**< largest deviation allowed, rad, in (0, pi] */
  double gain;         /**< k_o of the orientation potential, N.m/rad, > 0 */
} firas_attitude_spec_t;

/** A via-point: a tool point passed before the goal, optionally with a
 *  joint posture to take there. */
typedef struct {
  double point[3];             /**< tool point, world frame, m */
  int has_q;                   /**< 1: q is the posture to take there */
  double q[FIRAS_MAX_JOINTS];  /**< rad or m, strictly inside the limits */
} firas_via_spec_t;

/** One operation of the plan. */
typedef struct {
  firas_op_type_t op;
  double goal[3];      /**< tool goal, world frame, m (PATH: its last point) */
  double tolerance;    /**< m, > 0 */
  double rest_speed;   /**< m/s, > 0; "at rest" below it */
  double timeout_s;    /**< s of sim time, > 0 */
  int num_path;        /**< PATH: 1..FIRAS_MAX_PATH, else 0 */
  double path[FIRAS_MAX_PATH][3];       /**< world frame, m */
  double path_tolerance[FIRAS_MAX_PATH];/**< a point is passed within it, m, > 0
                                            (the last: tolerance) */
  double hold_s;       /**< HOLD: s of sim time, > 0 (< timeout_s); else 0 */
  firas_attitude_spec_t attitude; /**< kind NONE: no constraint */
  int num_via;         /**< 0..FIRAS_MAX_VIA */
  firas_via_spec_t via[FIRAS_MAX_VIA];
  double posture_gain; /**< K_q per joint toward a via's q, N.m/rad or N/m
                            (> 0 when a via has q, else 0) */
  int unlock_attempts; /**< unlocking budget: attempts, 0..1000 (file default 6) */
  double unlock_time_s;/**< ... and sim time over all of them, s, >= 0 (default 30) */
  int retries;         /**< decision's retry budget: ACTIONs it may send for
                            this op after the first, 0..100 (file default 2;
                            docs/scenarios.md says what a retry is per reason) */
} firas_plan_op_t;

/** What the mission does when an op fails for good (docs/scenarios.md). */
typedef enum {
  FIRAS_ON_FAILURE_STOP = 0, /**< the mission ends there (the default) */
  FIRAS_ON_FAILURE_SKIP,     /**< the next op goes on; the mission fails at the end */
  FIRAS_ON_FAILURE_HOLD      /**< a HOLD where the arm is, then the mission ends */
} firas_on_failure_t;

/** The mission as a whole ("mission" key, optional). */
typedef struct {
  firas_on_failure_t on_failure; /**< default STOP */
  double hold_s;       /**< HOLD policy: how long the arm is held, s of sim
                            time, > 0 (default 2) */
  double plan_time_s;  /**< the global planner's budget per replan, s of
                            wall time, > 0 (default 2) */
  double plan_margin_m;/**< clearance the plan keeps from every object, m,
                            >= 0 (default 0.05; no path at it: a second
                            search at min(it, 0.01)) */
  double posture_gain; /**< K_q toward each replanned via-point's posture,
                            N.m/rad or N/m, > 0 (default 5) */
  unsigned plan_seed;  /**< the planner's first seed, 1..2^31-1 (default 1;
                            the k-th replan of a run uses plan_seed + k - 1) */
} firas_mission_spec_t;

typedef struct {
  double kp[3];       /**< N/m per world axis, >= 0 */
  double xi1;         /**< joint damping, >= 0 */
  double xi2;         /**< Cartesian damping, N.s/m, >= 0 */
  double stall_time_s;/**< s, > 0 */
  /* obstacles and joint limits */
  firas_potential_form_t potential; /**< default paper */
  double eta;            /**< default object repulsion gain, > 0 */
  double influence;      /**< default object influence distance, m, > 0 */
  double eta_q;          /**< joint-limit barrier gain, >= 0 (0: no barrier) */
  double rho_q[FIRAS_MAX_JOINTS]; /**< barrier reach per joint, rad or m, > 0
                                       (control.rho_q, or the joint's limits.rho_q) */
  double approach_speed; /**< m/s, > 0: bound on a PSP's speed toward an
                              object inside its influence */
  double goal_radius;    /**< m, >= 0: goal-aware repulsion within this
                              distance of the goal (control.h); 0: off */
} firas_control_spec_t;

/** How the renderer looks at the scene (optional "camera" key). */
typedef struct {
  int given;         /**< 0: the renderer chooses (planar arm in its plane, else 3/4 view) */
  double eye[3];     /**< camera position, world, m */
  double target[3];  /**< point looked at, world, m (!= eye); up is world z */
  double fov_deg;    /**< vertical field of view, degrees, in (1, 170); default 40 */
} firas_camera_spec_t;

typedef struct {
  double dt_s;       /**< plant step, s, > 0 */
  double watchdog_s; /**< wall time without a valid command before braking, s */
} firas_sim_spec_t;

typedef struct {
  char name[FIRAS_NAME_LEN];
  double gravity[3]; /**< m/s^2, world frame */
  firas_pose_t base; /**< base of the chain in the world */
  int num_joints;    /**< 1..FIRAS_MAX_JOINTS */
  firas_joint_spec_t joints[FIRAS_MAX_JOINTS];
  double tool[3];    /**< tool point in the last link frame, m */
  double q0[FIRAS_MAX_JOINTS]; /**< initial configuration, strictly inside the limits */
  firas_control_spec_t control;
  int num_objects;
  firas_object_spec_t objects[FIRAS_MAX_OBJECTS];
  int psps_given;    /**< 1: "psps" key given, else placed by firas_psps_auto() */
  int num_psps;
  firas_psp_spec_t psps[FIRAS_MAX_PSPS];
  int num_ops;
  firas_plan_op_t plan[FIRAS_MAX_PLAN];
  firas_mission_spec_t mission;
  firas_sim_spec_t sim;
  firas_camera_spec_t camera;
} firas_scenario_t;

/** Largest scenario file firas_scenario_load reads, bytes (4 MiB: the
 *  largest shipped scenario is a few kB). */
#define FIRAS_SCENARIO_MAX_BYTES (4L * 1024 * 1024)

/**
 * Loads and validates a scenario file (units and defaults: docs/scenarios.md;
 * PSPs are placed by firas_psps_auto when the file gives none). Allocates
 * only while loading (the file's text and its JSON tree, freed before it
 * returns); *out is plain data owned by the caller.
 * @param path     file to read
 * @param out      filled on success; zeroed on failure
 * @param err      receives one line on failure, "FILE: JSON.PATH: expected
 *                 ..., got ..." (or "FILE:LINE:COL: ..." for a syntax
 *                 error); may be NULL
 * @param err_len  size of err in bytes (FIRAS_ERR_LEN is enough)
 * @return FIRAS_OK; FIRAS_ERR_IO (cannot open or read, not a regular
 *         file -- a FIFO or a device is refused without waiting on it --,
 *         or over FIRAS_SCENARIO_MAX_BYTES); FIRAS_ERR_NOMEM;
 *         FIRAS_ERR_SCENARIO (invalid); FIRAS_ERR_INVALID_ARG (NULL path
 *         or out).
 */
firas_status_t firas_scenario_load(const char *path, firas_scenario_t *out,
                                   char *err, size_t err_len);

/**
 * Same as firas_scenario_load, from '\0'-terminated JSON text; `source`
 * names it in errors ("<string>" if NULL).
 * @return FIRAS_OK; FIRAS_ERR_SCENARIO; FIRAS_ERR_INVALID_ARG (NULL json
 *         or out).
 */
firas_status_t firas_scenario_parse(const char *json, const char *source,
                                    firas_scenario_t *out, char *err,
                                    size_t err_len);

/**
 * Overrides values of a scenario's JSON text, as `--set KEY=VALUE` does on
 * the command line (`./firas run`, firas-scenario-check), in order.
 * KEY is a JSON path in the loader's own syntax, the one its errors print:
 * key names joined by '.', array elements as [N] (`control.kp`,
 * `plan[0].goal`, `objects[1].primitives[0].pose.xyz`). VALUE is JSON
 * text (`80`, `[0.6,0,0.4]`, `"paper"`, `{"op":"hold"}`). The key named
 * last is replaced, or added to its object when absent; missing objects on
 * the way are created; an array index must exist. The result is not
 * validated: firas_scenario_parse it (firas_scenario_load_set does both).
 * Allocates the result (and the JSON tree while it works).
 * @param json      the scenario's text, '\0'-terminated
 * @param sets      num_sets strings "KEY=VALUE" (num_sets may be 0)
 * @param out       on success the new text (cJSON_Print, indented),
 *                  malloc'd: the caller frees it with free(); else NULL
 * @param err       one line on failure, "--set KEY=VALUE: why", e.g.
 *                  "--set plan[3].goal=[0,0,1]: plan has 1 element: no [3]
 *                  ..."; may be NULL
 * @param err_len   size of err (FIRAS_ERR_LEN is enough)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a bad KEY=VALUE: no '=', a
 *         malformed key, a path through a number or a missing element, a
 *         VALUE that is not JSON; or NULL arguments); FIRAS_ERR_SCENARIO
 *         (json is not JSON); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_scenario_override(const char *json,
                                       const char *const *sets, int num_sets,
                                       char **out, char *err, size_t err_len);

/**
 * firas_scenario_load with overrides: reads the file at path, applies
 * sets (firas_scenario_override), validates the result exactly like a
 * file. The loader's errors then name the file and the overrides as their
 * source: "FILE with --set control.kp=-1: control.kp: expected ...". A
 * file that is not JSON gets firas_scenario_load's own line.
 * @param effective if non-NULL, on success the text that was validated
 *                  (malloc'd, the caller frees it), else NULL
 * @return as firas_scenario_load, plus firas_scenario_override's
 *         FIRAS_ERR_INVALID_ARG for a bad KEY=VALUE.
 */
firas_status_t firas_scenario_load_set(const char *path,
                                       const char *const *sets, int num_sets,
                                       firas_scenario_t *out, char **effective,
                                       char *err, size_t err_len);

#ifdef __cplusplus
}
#endif
#endif
