/**
 * @file control.h
 * @brief The execution level's control law (paper §I–III), one tick at a time.
 *
 *     tau = F_a + F_g + F_d + F_att + F_q + F_o + F_lim + F_v,  then
 *           checked: finite, and within each effort: if a joint would
 *           exceed it, F_g is kept and all the rest scaled by one factor
 *           (the command keeps its direction), whatever still exceeds an
 *           effort is clamped
 *     F_a = -J' Kp (x - x_F)              attraction of the tool point x
 *     F_g = firas_gravity_torque()        gravity compensation
 *     F_d = -D' qd,  D = xi1 I + xi2 J'J (+ xi_o Jw'Jw)  joint + Cartesian
 *                                         (+ attitude) damping
 *     F_att = Jw' (s m)                   attitude of the tool frame (optional;
 *                                         its damping is in D)
 *     F_q = -s K_q (q - q_d)              joint posture attraction (optional)
 *     F_o = sum_k sum_j J_k' (-grad V_j(p_k))   obstacles at the PSPs
 *     F_lim = -dV_lim/dq                  joint-limit barriers (saturation)
 *     F_v                                 approach-speed bound (passive)
 *
 * J is the tool point's Jacobian (3 x n), J_k that of PSP k. D' is D
 * bounded so that the explicit damping stays stable at the plant's step dt
 * whatever gains the user gives (see firas_control_step()). F_o, F_lim and
 * F_v come from the field set by firas_control_set_field() (none at
 * create: the law of §I alone).
 *
 * Attitude and posture (paper III: "each additional constraint simply
 * introduced by adding a corresponding potential function"), from the task
 * (firas_control_task_t; off by default, and then bit for bit the law
 * without them). The tool frame is the last link's: R its rotation, Jw its
 * angular Jacobian (3 x n, firas_link_angular_jacobian), omega = Jw qd.
 *  - AXIS: a = R t (t = tool_axis, tool frame), d = attitude_direction
 *    (world), both normalised. V_att = k_o (1 - a.d) (J), the torque on
 *    the tool frame m = -dV_att/dtheta = k_o (a x d) (N.m, world).
 *  - FRAME: R_d = firas_rpy_to_matrix(attitude_rpy). V_att = k_o/2 sum_i
 *    (1 - r_i . r_di) = k_o/2 (3 - tr(R_d' R)) (r_i, r_di the columns),
 *    m = k_o/2 sum_i r_i x r_di.
 *    In both, F_att = Jw' (s m) - xi_o Jw' omega (the damping part inside D,
 *    so the damping bound covers it); k_o in N.m/rad, xi_o in N.m.s/rad.
 *    info.attitude_error (rad): AXIS the angle between a and d (acos(a.d),
 *    taken as atan2(|a x d|, a.d)), FRAME the rotation angle of R_d' R.
 *  - posture: V_q = 1/2 (q - q_d)' K_q (q - q_d), K_q = diag(posture_kq)
 *    (N.m/rad or N/m), F_q = -s K_q (q - q_d).
 * Both torques are exact gradients of their potentials (with xi's >= 0 the
 * energy T + V_a + V_att + V_q + V_o + V_lim never increases), and the
 * obstacles' repulsion and the barriers stay on as they are. s is the
 * stiffness guard's factor (firas_control_info_t.stiffness_scale), common
 * to F_a, F_att's stiffness and F_q: with an attitude or a posture,
 * dt^2 lambda_max(M^-1 s (J'KpJ + k_o Jw'Jw + K_q)) <= beta
 * (firas_control_options_t.stiffness_margin), k_o I bounding the Hessian
 * of V_att in the tool frame's rotation for both kinds (exact at the
 * FRAME minimum). The energies reported (attraction_, attitude_,
 * posture_energy) are those of the springs applied, scale s included.
 * A light hand makes this bound bite early: on RAM (wrist roll 6e-5
 * kg.m^2) it scales k_o above about dt^-2 I_roll = 60 N.m/rad, and the
 * damping bound xi_o above about alpha I_roll / dt = 0.03 N.m.s/rad.
 * Whether the arm can hold an attitude at all is the model's question
 * (firas_attitude_check(), model.h); the law applies what it is given.
 *
 * Goal-aware repulsion (optional, task.goal_radius R > 0; Ge & Cui 2000,
 * "New potential functions for mobile robot path planning", IEEE T-RA
 * 16(5), adapted to the PSPs; docs/goal_near_objects.md says why). The
 * obstacle potential V_o (every PSP, object and void, below) is multiplied
 * by a function of the tool point alone, e = x - x_F, u = |e| / R,
 *     phi(x) = phi_min + (1 - phi_min) (1 - (1 - u^2)^2)  for u < 1,
 *              1 beyond,   phi_min = FIRAS_GOAL_FACTOR_MIN,
 * and F_o becomes the exact gradient of the product, -d(phi V_o)/dq =
 *     phi F_o - V_o J' grad phi,
 *     grad phi = (1 - phi_min) 4 (1 - u^2) e / R^2.
 * phi is C1 (phi = 1, grad phi = 0 at u = 1) and smallest at the goal,
 * with a zero gradient there: the repulsion that holds a link off the goal
 * is divided by up to 1/phi_min near it, so the field's equilibrium comes
 * much nearer the goal, while -V_o J' grad phi pulls the tool toward it
 * (the example, Theta 4 held 31 mm short, reaches it). phi_min
 * > 0 keeps a barrier round every object at the goal too: with phi = 0
 * there (Ge & Cui's own rho_g^n), a redundant arm's self-motion is
 * unprotected once the tool is at the goal (seen: the elbow of arm7
 * drifting into a box). The energy T + V_a + phi V_o + V_lim (+ V_att +
 * V_q) still never increases. Beyond R from x_F the law is unchanged, bit
 * for bit (so is it with R = 0: off); the joint-limit barriers and the
 * approach-speed bound (F_v) are never scaled. info.obstacle_energy is
 * phi V_o, info.goal_factor phi.
 *
 * Obstacle potentials, per primitive j of each object and each PSP k
 * (point p on a link, radius r of the link around it):
 *  - paper form (FIRAS_POTENTIAL_PAPER): V = eta (1/f - 1/f0)^2 for
 *    0 < f <= f0, 0 beyond, with f the primitive's envelope
 *    (firas_primitive_f) evaluated at s(p) = p - r n(p), n = grad f(p) /
 *    |grad f(p)|: the point of the PSP sphere deepest along the envelope's
 *    normal, so the clearance is taken from the link's surface. V is a
 *    function of p alone and the force is its exact gradient,
 *    grad_p f(s(p)) = grad f(s) - (r / |grad f(p)|) H(p) (I - n n') grad f(s)
 *    (the Hessian-vector product H w by a central difference of grad f; the
 *    term vanishes when grad f(s) is parallel to n, e.g. for a sphere).
 *    f0 = the object's firas_object_t.f0[j] (its influence distance turned
 *    into a level by firas_object_init).
 *  - distance form (FIRAS_POTENTIAL_DISTANCE): V = 1/2 eta (1/rho - 1/rho0)^2
 *    for 0 < rho <= rho0, rho = firas_primitive_distance(p) - r (the true
 *    clearance of the PSP sphere), rho0 = the object's influence.
 *  - voids use the same with -f (or -distance): their PSPs are kept inside.
 *    theta = theta_p - sum theta_v, at a PSP's centre p: outside every void
 *    of an object, its primitives act (as for a solid) and no void does.
 *    Inside a void (f_void(p) < 0, or distance < 0 in the distance form),
 *    none of the object's primitives acts: the void is free space carved
 *    out of them. There, if p is also inside one of the primitives
 *    (envelope f(p) < 0, or true distance < 0), it is in the cavity, and
 *    the voids holding p act (they keep it off the cavity's walls);
 *    otherwise p is in the void's part outside the material, the opening
 *    of an open void (e.g. an open box's void poking out through its top
 *    face), and nothing of the object acts: the void's surface there is
 *    no wall, so an arm enters and leaves through the opening freely (a
 *    barrier on that surface would kick a PSP crossing it in, and never
 *    let it out). Entering and leaving stay continuous where the void
 *    pokes out of the primitives by more than the influence plus the PSP's
 *    radius (paper form: beyond the primitive's envelope, which stands up
 *    to 14.7 % of a box's half-extent off its face); a void inside its
 *    primitives is always in the cavity.
 *  - joint limits: V = eta_q (1/rho - 1/rho_q)^2 for 0 < rho <= rho_q with
 *    rho = q - q_min and q_max - q, on that joint alone.
 * Every barrier u -> k (1/u - 1/u0)^2 is continued below u_min = floor *
 * u0 (firas_control_options_t.barrier_floor; for the envelope level f,
 * min(floor * f0, floor), since f0 can be far above 1) by its tangent line, so V
 * stays C1 and the force stays finite (its value at u_min, still pushing
 * outward) at and through the surface: no NaN or Inf, and the force is
 * still the exact gradient of a potential. A PSP sphere that reaches an
 * envelope (f(s) <= 0) or a true surface (rho <= 0) sets info.penetration.
 * Deep penetration in the paper form: once the PSP's centre itself is
 * inside the envelope (f(p) <= 0), or the shift s overshoots through the
 * primitive's core (f(s) <= 0 with grad f(s) . n <= 0, e.g. a link thicker
 * than the obstacle), the level is taken at p: the force keeps pushing
 * outward along grad f(p) (zero only at the primitive's centre); V stays
 * finite there but is no longer continuous across that switch.
 *
 * Exact true distances (firas_object_distance, and firas_primitive_distance
 * in the distance form) are only computed where they can matter: a PSP is
 * skipped for an object when the lower bound |p - c| - R (c, R: a ball
 * around each primitive's true shape) shows it can be neither the object's
 * closest PSP nor inside its influence. The results are exact. For the
 * ellipsoid and the superquadric the exact distance is warm started from
 * the closest point of the last tick (firas_object_distance_warm, one hint
 * per PSP and primitive in the workspace), the cold algorithm its fallback.
 *
 * Broad phase: at set-up each primitive and void gets a region outside of
 * which it cannot act (paper form: a ball, then a box in its own frame,
 * holding the level set {f <= f0}, or {f <= 0} for a void; distance form:
 * its bounding ball grown by the influence). A PSP whose sphere lies
 * outside it skips the pair: such a pair gives V = 0 and a zero force, so
 * the torques are bit for bit those of the full evaluation. The PSP's
 * Jacobian is only formed when a force or speed term needs it.
 *
 * Approach-speed bound (Khatib limits the velocity: with effort limits the
 * barrier alone cannot stop an arm that arrives fast). For each PSP k and
 * object i with the PSP sphere inside i's influence (true clearance <
 * influence), u = the unit gradient of firas_object_distance at p_k (away
 * from the object) and v = -u' pdot_k its approach speed. When v >
 * approach_speed, a damping force c (v - approach_speed) u acts on the PSP:
 * it is zero at the bound and its power, -c (v - approach_speed) v, is
 * negative, so it only dissipates (the energy T + V_a + V_o + V_lim still
 * never increases). c = alpha m_u / dt with m_u = 1 / (u' J_k M^-1 J_k' u)
 * the PSP's inertia along u: the excess speed falls by the factor 1 -
 * alpha per tick, the strongest damping explicit integration takes calmly;
 * all such terms together are scaled so that dt lambda_max(M^-1 D_v) <=
 * alpha (alpha = damping_margin).
 *
 * Model/data split: a firas_control_t borrows a constant firas_model_t
 * (which must outlive it) and owns every workspace it needs, allocated by
 * firas_control_create(). firas_control_step() and firas_control_set_field()
 * never allocate, except for the one log line step may write (see
 * firas_control_options_t.log); nor do firas_control_prepare_field() and
 * firas_control_swap_field().
 * Threads: one firas_control_t is driven by one thread (the tick's: step,
 * swap, set_field), except that firas_control_prepare_field() may run on
 * one other thread at the same time (a task's field set up off the tick).
 */
#ifndef FIRAS_CONTROL_H
#define FIRAS_CONTROL_H

#include <stdio.h>

#include "firas/field.h" /* firas_field_t, firas_field_from_scenario */
#include "firas/motion.h" /* firas_object_poses_t */
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct firas_control firas_control_t;

/** Construction options; start from firas_control_options_default(). */
typedef struct {
  /** Control period = plant step, s (> 0). Default 0.001. */
  double dt_s;
  /**
   * Damping margin alpha in (0, 2): every tick, dt * D'_jj / m_j <= alpha for
   * each joint (m_j its effective inertia) and dt * lambda_max(M^-1 D') <=
   * alpha overall. Default 0.5.
   */
  double damping_margin;
  /**
   * Stiffness margin beta in (0, 3): dt^2 * lambda_max(M^-1 J' Kp J) <=
   * beta, else F_a is scaled down uniformly. Default 1.0 (it only acts for
   * closed-loop frequencies above 1/dt rad/s).
   */
  double stiffness_margin;
  /**
   * Torque/force limit per joint, N.m or N (> 0; INFINITY: no clamp). Default
   * INFINITY for every joint; firas_control_options_from_scenario() fills the
   * scenario's efforts.
   */
  double effort[FIRAS_MAX_JOINTS];
  /**
   * Joint position limits, rad or m (lower < upper; +-INFINITY: none).
   * Default +-INFINITY; firas_control_options_from_scenario() fills the
   * scenario's. Used by the joint-limit barriers and min_limit_margin.
   */
  double lower[FIRAS_MAX_JOINTS], upper[FIRAS_MAX_JOINTS];
  /**
   * Barrier floor in (0, 1): every barrier k (1/u - 1/u0)^2 is continued
   * linearly below u = barrier_floor * u0, which bounds its force. Default
   * 0.01 (for the distance form with 0.1 m influence: 1 mm).
   */
  double barrier_floor;
  /**
   * Where to say, once per firas_control_t, that the damping or the
   * stiffness had to be bounded (which joint, which factor). Default stderr;
   * NULL: silent (the info struct still reports it).
   */
  FILE *log;
} firas_control_options_t;

/** Default options (values documented in firas_control_options_t). */
firas_control_options_t firas_control_options_default(void);

/** Defaults with dt_s and effort[] taken from a scenario. */
firas_control_options_t firas_control_options_from_scenario(
    const firas_scenario_t *sc);

/** phi_min of the goal-aware repulsion: the factor on V_o at the goal. */
#define FIRAS_GOAL_FACTOR_MIN 0.01

/** Clearance / margin reported when there is nothing to measure (m). */
#define FIRAS_CONTROL_FAR 1e9

/**
 * What the control law is asked to do (see firas_exec_task_t). Zero the
 * struct first: attitude FIRAS_ATTITUDE_NONE (0) and num_posture 0 are the
 * law of §II alone, bit for bit what it was without these terms.
 */
typedef struct {
  double goal[3]; /**< tool goal x_F, world frame, m (finite) */
  double kp[3];   /**< attraction stiffness per world axis, N/m (>= 0) */
  double xi1;     /**< joint damping, N.m.s/rad or N.s/m (>= 0) */
  double xi2;     /**< Cartesian damping of the tool, N.s/m (>= 0) */
  /* Attitude of the tool frame (the last link's), see F_att above. */
  firas_attitude_kind_t attitude; /**< NONE, AXIS or FRAME */
  double tool_axis[3];     /**< AXIS: t, tool frame (non-zero; normalised) */
  double attitude_direction[3]; /**< AXIS: d, world frame (non-zero; normalised) */
  double attitude_rpy[3];  /**< FRAME: R_d as URDF roll-pitch-yaw, world, rad */
  double attitude_gain;    /**< k_o, N.m/rad (finite >= 0) */
  double attitude_damping; /**< xi_o on the tool frame's omega, N.m.s/rad (>= 0) */
  /* Joint posture attraction, see F_q above. */
  int num_posture;                     /**< 0: none; else n */
  double posture_q[FIRAS_MAX_JOINTS];  /**< q_d, rad or m (finite) */
  double posture_kq[FIRAS_MAX_JOINTS]; /**< K_q diagonal, N.m/rad or N/m (>= 0) */
  /** Goal-aware repulsion radius R, m (finite >= 0; 0: off), see above. */
  double goal_radius;
} firas_control_task_t;

/** What one tick computed, besides the torques. */
typedef struct {
  double tool[3];           /**< tool position x, m */
  double tool_velocity[3];  /**< xd = J qd, m/s */
  double distance;          /**< |x - x_F|, m */
  double speed;             /**< |xd|, m/s */
  double kinetic_energy;    /**< 1/2 qd' M qd, J */
  double attraction_energy; /**< V_a = 1/2 (x-x_F)' Kp_eff (x-x_F), J (Kp_eff
                                 = stiffness_scale * Kp, the one applied) */
  double damping_scale_min; /**< min_j s_j this tick (1: not bounded) */
  int damping_joint;        /**< joint of damping_scale_min, -1 if 1.0 */
  double stiffness_scale;   /**< factor applied to F_a, and to F_att's and
                                 F_q's stiffness, this tick (1: none) */
  int damping_bounded;      /**< sticky: 1 once the damping was bounded */
  int stiffness_bounded;    /**< sticky: 1 once the stiffness was bounded */
  int num_saturated;        /**< joints whose torque exceeded its effort this tick */
  unsigned saturated_mask;  /**< bit j: joint j's torque exceeded its effort this tick */

  /* The field of forces, this tick. */
  int num_objects;          /**< objects of the field */
  /** Per object: min over PSPs of firas_object_distance(p_k) - r_k, m (< 0:
   *  a PSP sphere penetrates the object's true solid; FIRAS_CONTROL_FAR
   *  without PSPs) and the index of that PSP (-1 without PSPs). */
  double clearance[FIRAS_MAX_OBJECTS];
  int closest_psp[FIRAS_MAX_OBJECTS];
  int penetration;          /**< a PSP sphere reached an envelope (paper: f(s)
                                 <= 0) or a true surface (distance: rho <= 0) */
  int num_clamped;          /**< barrier terms on their linear continuation
                                 (u < floor u0), joints included */
  int speed_bounded;        /**< the approach-speed bound acted on some PSP */
  double approach_speed_max;/**< fastest approach of a PSP toward an object
                                 inside its influence, m/s (0: none) */
  double obstacle_energy;   /**< V_o = sum of the obstacle potentials, J
                                 (times goal_factor) */
  double goal_factor;       /**< phi applied to V_o this tick (1: none) */
  double limit_energy;      /**< V_lim = sum of the joint barriers, J */
  double min_limit_margin;  /**< min_j min(q_j - lower_j, upper_j - q_j), rad
                                 or m (FIRAS_CONTROL_FAR without limits) */
  int limit_joint;          /**< joint of min_limit_margin (-1: none) */

  /* Attitude and posture (0 without them). */
  double attitude_error;    /**< AXIS: angle between a and d; FRAME: the
                                 rotation angle of R_d' R; rad, in [0, pi] */
  double attitude_energy;   /**< V_att with the applied gain, J */
  double posture_energy;    /**< V_q with the applied gains, J */
} firas_control_info_t;

/**
 * Creates a controller for `model`.
 * @param model  borrowed; must outlive the controller
 * @param opt    NULL for firas_control_options_default()
 * @param out    receives the handle (owned by the caller), NULL on error
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL model/out, dt_s <= 0,
 *         margins out of range, an effort <= 0 or NaN, lower >= upper or
 *         NaN, barrier_floor outside (0, 1)); FIRAS_ERR_SIZE (more
 *         than FIRAS_MAX_JOINTS joints); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_control_create(const firas_model_t *model,
                                    const firas_control_options_t *opt,
                                    firas_control_t **out);

/** NULL is a no-op. */
void firas_control_destroy(firas_control_t *ctl);

/**
 * Sets the field of forces used by every following tick (copied: `field`
 * may go away): checks it with firas_field_check() (field.h) and builds its
 * objects (firas_object_init) into storage allocated at create. Never
 * allocates. NULL: no field (the law of §I alone). The same as
 * firas_control_prepare_field() then firas_control_swap_field(), on the
 * tick's thread (slow: not between two ticks of a real-time loop).
 * @return FIRAS_OK; firas_field_check()'s FIRAS_ERR_INVALID_ARG or
 *         FIRAS_ERR_NONFINITE; FIRAS_ERR_INVALID_ARG (NULL ctl, an object
 *         firas_object_init rejects or whose f0 is not > 0). On error the
 *         previous field stays.
 */
firas_status_t firas_control_set_field(firas_control_t *ctl,
                                       const firas_field_t *field);

/**
 * Task set-up off the tick, step 1: builds `field` (checked with
 * firas_field_check(), its objects by firas_object_init: f0 per primitive,
 * 0.4-4 ms each) into a second buffer allocated at create, where it waits
 * for firas_control_swap_field(). Copied: `field` may go away. NULL
 * prepares "no field". Slow; never allocates.
 * Threads: may run on another thread than the tick's while
 * firas_control_step() runs (it writes only the second buffer, which no
 * tick reads); one preparer at a time. A prepared field not yet swapped in
 * is replaced; a swap in progress (O(1), microseconds) is waited out by
 * spinning, so the tick's thread never waits for the preparer.
 * @return FIRAS_OK (the field waits for the swap); firas_field_check()'s
 *         FIRAS_ERR_INVALID_ARG or FIRAS_ERR_NONFINITE; FIRAS_ERR_INVALID_ARG
 *         (NULL ctl, an object firas_object_init rejects or whose f0 is not
 *         > 0). On error nothing waits (a field prepared before and not yet
 *         swapped is gone too) and the current field is untouched.
 */
firas_status_t firas_control_prepare_field(firas_control_t *ctl,
                                           const firas_field_t *field);

/**
 * Task set-up off the tick, step 2, on the tick's thread between two
 * firas_control_step() calls: makes the prepared field current, whole (a
 * tick sees the old field or the new one, never a mix). Never blocks (one
 * compare-and-swap; while the preparer is still building, nothing is
 * swapped), never allocates; costs one copy of the field's specs in use
 * (its objects and PSPs, not its capacity: ~20 kB for 10 objects).
 * @return 1 when a prepared field became current; 0 when none was ready
 *         (or ctl is NULL): the current field stays.
 */
int firas_control_swap_field(firas_control_t *ctl);

/** 1 when a field prepared by firas_control_prepare_field() waits for
 *  firas_control_swap_field(), else 0 (also for NULL). Any thread. */
int firas_control_field_waiting(const firas_control_t *ctl);

/**
 * The evolving world: each object i of the current field whose object_id
 * (field.h) is an entry of `world` (0..world->num_objects-1) is placed at
 * its geometry as the field gave it plus that entry's displacement +
 * ahead_s * velocity (m, world frame; ahead_s: how far to extrapolate the
 * observation, s), a rigid translation of the built object
 * (firas_object_translate, motion.h: no f0 recomputed, nor anything of the
 * broad phase but its centres); absent there (present 0) it is out of the
 * field: no force, no speed bound, clearance FIRAS_CONTROL_FAR. Objects of
 * no entry (object_id -1 or beyond world) stay as given. A field swapped
 * in starts at its geometry with every object present. Rotations
 * (quaternion, angular velocity) are not applied: motions translate. On the
 * thread of firas_control_step (between ticks); never allocates; costs
 * O(primitives).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL ctl or world, num_objects
 *         out of range); FIRAS_ERR_NONFINITE (ahead_s or a displacement
 *         or velocity used not finite: nothing moved).
 */
firas_status_t firas_control_follow_world(firas_control_t *ctl,
                                          const firas_object_poses_t *world,
                                          double ahead_s);

/**
 * One control tick at state (q, qd): tau = F_a + F_g + F_d + F_att + F_q +
 * F_o + F_lim + F_v (see the file comment for the attitude, posture and
 * field terms).
 *
 * Damping bound. Explicit damping integrated at step dt (the plant applies
 * tau from the state at the start of its step) is stable on a joint of
 * inertia m only for d dt / m < 2. With m_j = 1 / (M^-1)_jj, the inertia
 * joint j shows when every other joint is free (<= M_jj, so conservative),
 * D is scaled symmetrically, D' = S D S with
 *     s_j = min(1, sqrt(alpha m_j / (dt D_jj))),
 * which keeps D' positive semi-definite (the damping never injects energy)
 * and bounds only the joints that need it; then, since the coupling terms
 * can still exceed the bound, dt lambda_max(M^-1 D') <= alpha is enforced by
 * a common factor. info reports min s_j (factor on the damping torque of
 * that joint) and a sticky flag; the first time, one line goes to opt->log.
 *
 * @param ctl   controller
 * @param task  goal and gains (finite; kp, xi, goal_radius >= 0); with an attitude its
 *              kind AXIS or FRAME, finite vectors (AXIS: non-zero), k_o and
 *              xi_o >= 0; with a posture num_posture == n, finite q_d and
 *              K_q >= 0
 * @param q     n joint positions, rad or m (finite)
 * @param qd    n joint velocities, rad/s or m/s (finite)
 * @param tau   receives n torques/forces, N.m or N, finite and clamped
 * @param info  receives the tick's figures; may be NULL
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, a negative gain,
 *         an unknown attitude kind, a zero AXIS vector, num_posture neither
 *         0 nor n);
 *         FIRAS_ERR_NONFINITE (non-finite input, or the law produced a
 *         non-finite value); FIRAS_ERR_UNSTABLE (mass matrix not positive
 *         definite). On error tau and info are left unchanged: send nothing.
 */
firas_status_t firas_control_step(firas_control_t *ctl,
                                  const firas_control_task_t *task,
                                  const double *q, const double *qd,
                                  double *tau, firas_control_info_t *info);

#ifdef __cplusplus
}
#endif
#endif
