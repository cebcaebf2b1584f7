/**
 * @file field.h
 * @brief The field of forces (paper II) as plain data, and its one check.
 *
 * A field is what the execution level needs to know of the world: the
 * objects that matter now (as specs), the PSPs where the arm feels them,
 * the potential form, the joint-limit barriers and the approach-speed
 * bound. The scenario gives one (firas_field_from_scenario), an EXEC_TASK
 * carries one (lcmtypes/include/firas/task.h converts it), the control law
 * acts on one (firas_control_set_field). firas_field_check() is the one
 * statement of what a valid field is; every receiver calls it.
 *
 * Everything here is pure, allocation-free and thread-safe.
 */
#ifndef FIRAS_FIELD_H
#define FIRAS_FIELD_H

#include <stddef.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The field of forces. Plain data of fixed size (~40 kB: keep it static or
 * on the heap). Objects are given as specs; firas_control_set_field()
 * builds them with firas_object_init() (world.h), which turns each
 * influence into f0 per primitive.
 */
typedef struct {
  firas_potential_form_t potential; /**< paper or distance form */
  int num_objects;                  /**< 0..FIRAS_MAX_OBJECTS */
  /** Shapes, eta and influence (> 0) of each object; contact is ignored. */
  firas_object_spec_t objects[FIRAS_MAX_OBJECTS];
  /** The scenario index of each object (the one WORLD moves it by,
   *  motion.h), -1..FIRAS_MAX_OBJECTS-1; -1: an object of no index, used
   *  as given. */
  int object_id[FIRAS_MAX_OBJECTS];
  int num_psps;                     /**< 0..FIRAS_MAX_PSPS */
  firas_psp_spec_t psps[FIRAS_MAX_PSPS]; /**< link < n, radius >= 0 */
  double approach_speed;            /**< m/s, > 0 (INFINITY: no bound) */
  double eta_q;                     /**< joint barrier gain, J.rad^2 or J.m^2, >= 0 (0: none) */
  double rho_q[FIRAS_MAX_JOINTS];   /**< barrier reach per joint, rad or m, > 0 when eta_q > 0 */
} firas_field_t;

/**
 * Builds a field from a scenario: all its objects (with their names, eta,
 * influence), its PSPs (given or placed by the loader), the potential form,
 * approach_speed, eta_q and rho_q. Copies; `out` is the caller's. Does not
 * judge the values (the loader did; see firas_field_check()).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL, counts out of range).
 */
firas_status_t firas_field_from_scenario(const firas_scenario_t *sc,
                                         firas_field_t *out);

/**
 * Checks a field for an arm of `num_joints` joints:
 *  - potential 0 (paper) or 1 (distance); 0 <= num_objects <=
 *    FIRAS_MAX_OBJECTS, 0 <= num_psps <= FIRAS_MAX_PSPS;
 *  - approach_speed > 0 (INFINITY allowed: no bound); eta_q finite >= 0;
 *    when eta_q > 0, rho_q[j] finite > 0 for j < num_joints;
 *  - each PSP (firas_field_check_psps());
 *  - each object_id in -1..FIRAS_MAX_OBJECTS-1;
 *  - each object: 1..FIRAS_MAX_OBJECT_PRIMS primitives, 0..
 *    FIRAS_MAX_OBJECT_PRIMS voids, eta and influence finite > 0; each
 *    primitive and void of a known type with a finite pose, all three sizes
 *    finite > 0 and finite exponents (>= 2 for a superquadric).
 * The checks run in that order; the first fault found is reported.
 * Whether firas_object_init() accepts the shapes (and yields f0 > 0) is the
 * builder's business (firas_control_set_field()).
 * @param f           the field (borrowed)
 * @param num_joints  the model's joint count, 1..FIRAS_MAX_JOINTS
 * @param why         receives one line naming the field path and what was
 *                    expected, e.g. "objects[1].primitives[0].size[2] = -1,
 *                    expected finite > 0 (box)"; may be NULL (why_len 0)
 * @return FIRAS_OK; FIRAS_ERR_NONFINITE (a NaN eta, influence,
 *         approach_speed or rho_q; a non-finite PSP point or radius, or
 *         eta_q); FIRAS_ERR_INVALID_ARG (NULL f, num_joints out of range,
 *         any other fault, a primitive's NaN included).
 */
firas_status_t firas_field_check(const firas_field_t *f, int num_joints,
                                 char *why, size_t why_len);

/**
 * Checks PSPs: each on a link 0..num_joints-1 with a finite point and a
 * finite radius >= 0. `psps` may be NULL when num_psps is 0.
 * @param why  as in firas_field_check(), e.g. "psps[2].link 4, expected 0..3"
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (num_psps outside
 *         0..FIRAS_MAX_PSPS, NULL psps, a link out of range, a negative
 *         radius); FIRAS_ERR_NONFINITE (a non-finite point or radius).
 */
firas_status_t firas_field_check_psps(const firas_psp_spec_t *psps, int num_psps,
                                      int num_joints, char *why, size_t why_len);

/**
 * Checks joint-barrier reaches: rho_q[j] finite > 0 (rad or m) for j < n
 * (firas_field_check() asks it when eta_q > 0; a task message always).
 * @param why  as in firas_field_check(), e.g. "rho_q[1] = 0, expected finite > 0"
 * @return FIRAS_OK; FIRAS_ERR_NONFINITE (a NaN); FIRAS_ERR_INVALID_ARG
 *         (NULL rho_q, any other fault, infinity included).
 */
firas_status_t firas_field_check_rho_q(const double *rho_q, int n, char *why,
                                       size_t why_len);

#ifdef __cplusplus
}
#endif
#endif
