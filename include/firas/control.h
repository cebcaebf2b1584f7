/**
 * @file control.h
 * @brief The execution level's control law (paper §I), one tick at a time.
 *
 *     tau = F_a + F_g + F_d,   then checked: finite, clamped to each effort
 *     F_a = -J' Kp (x - x_F)              attraction of the tool point x
 *     F_g = firas_gravity_torque()        gravity compensation
 *     F_d = -D' qd,  D = xi1 I + xi2 J'J  joint + Cartesian damping
 *
 * J is the tool point's Jacobian (3 x n). D' is D bounded so that the
 * explicit damping stays stable at the plant's step dt whatever gains the
 * user gives (see firas_control_step()).
 *
 * Model/data split: a firas_control_t borrows a constant firas_model_t
 * (which must outlive it) and owns every workspace it needs, allocated by
 * firas_control_create(). firas_control_step() never allocates, except for
 * the one log line it may write (see firas_control_options_t.log).
 * One firas_control_t per thread.
 */
#ifndef FIRAS_CONTROL_H
#define FIRAS_CONTROL_H

#include <stdio.h>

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

/** What the control law is asked to do (see firas_exec_task_t). */
typedef struct {
  double goal[3]; /**< tool goal x_F, world frame, m (finite) */
  double kp[3];   /**< attraction stiffness per world axis, N/m (>= 0) */
  double xi1;     /**< joint damping, N.m.s/rad or N.s/m (>= 0) */
  double xi2;     /**< Cartesian damping of the tool, N.s/m (>= 0) */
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
  double stiffness_scale;   /**< factor applied to F_a this tick (1: none) */
  int damping_bounded;      /**< sticky: 1 once the damping was bounded */
  int stiffness_bounded;    /**< sticky: 1 once the stiffness was bounded */
  int num_saturated;        /**< joints whose torque was clamped this tick */
} firas_control_info_t;

/**
 * Creates a controller for `model`.
 * @param model  borrowed; must outlive the controller
 * @param opt    NULL for firas_control_options_default()
 * @param out    receives the handle (owned by the caller), NULL on error
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL model/out, dt_s <= 0,
 *         margins out of range, an effort <= 0 or NaN); FIRAS_ERR_SIZE (more
 *         than FIRAS_MAX_JOINTS joints); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_control_create(const firas_model_t *model,
                                    const firas_control_options_t *opt,
                                    firas_control_t **out);

/** NULL is a no-op. */
void firas_control_destroy(firas_control_t *ctl);

/**
 * One control tick at state (q, qd): tau = F_a + F_g + F_d.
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
 * @param task  goal and gains (finite; kp, xi >= 0)
 * @param q     n joint positions, rad or m (finite)
 * @param qd    n joint velocities, rad/s or m/s (finite)
 * @param tau   receives n torques/forces, N.m or N, finite and clamped
 * @param info  receives the tick's figures; may be NULL
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, a negative gain);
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
