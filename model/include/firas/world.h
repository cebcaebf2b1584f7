/**
 * @file world.h
 * @brief The environment: primitives, their implicit envelopes, true
 *        distances and meshes; objects with voids; PSP placement.
 *
 * Every primitive has a true shape (box, cylinder, cone, sphere, ellipsoid,
 * superquadric) and an implicit envelope f (paper II.1): f = 0 on the
 * envelope, f > 0 outside, f < 0 inside. The envelopes are superquadrics
 * in the primitive frame, f = sum_i |x_i / s_i|^e_i - 1 (per type, see
 * docs/world.md for the exact s_i, e_i and how close each envelope is to
 * the true shape). Distances are to the TRUE shape, signed (< 0 inside).
 *
 * All functions are pure and allocation-free except the mesh builders.
 * Lengths are m, angles rad, points and gradients in the world frame. A
 * function returning a value (f, a distance) answers NULL pointers with 0
 * and a non-finite point with a large finite value (documented per
 * function), its gradient then zero: never NaN.
 */
#ifndef FIRAS_WORLD_H
#define FIRAS_WORLD_H

#include <stdint.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A primitive ready for evaluation (built once from its spec). */
typedef struct {
  firas_prim_type_t type;
  double R[9];         /**< primitive frame rotation in the world, row-major */
  double p[3];         /**< primitive frame origin in the world, m */
  double size[3];      /**< as in firas_prim_spec_t, m */
  double axes[3];      /**< envelope semi-axes s_i, m */
  double exponents[3]; /**< envelope exponents e_i (>= 2) */
  double offset[3];    /**< envelope centre in the primitive frame, m (cone: not at the origin) */
} firas_primitive_t;

/**
 * Builds a primitive from its spec (frame from pose.xyz/rpy, envelope
 * parameters per type). Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, unknown type, a
 *         non-finite pose, a size not in (0, FIRAS_MAX_PRIM_SIZE], a
 *         superquadric exponent not >= 2);
 *         *out is zeroed first.
 */
firas_status_t firas_primitive_init(const firas_prim_spec_t *spec,
                                    firas_primitive_t *out);

/**
 * Envelope value f (dimensionless) at world point x (m), and its world
 * gradient (1/m; grad may be NULL). Finite for every finite x; 1e200 and a
 * zero gradient for a non-finite x; 0 for a NULL pointer.
 */
double firas_primitive_f(const firas_primitive_t *prim, const double x[3],
                         double grad[3]);

/**
 * Signed distance (m) from world point x (m) to the true shape's surface,
 * negative inside; grad (may be NULL) receives its gradient (unit where
 * defined). 1e100 and a zero gradient for a non-finite x; 0 for NULL.
 * Closed form for box, cylinder, cone and sphere; a descent over the
 * surface for ellipsoid and superquadric (never below the true distance,
 * converged onto it: docs/world.md).
 */
double firas_primitive_distance(const firas_primitive_t *prim,
                                const double x[3], double grad[3]);

/**
 * Where the last exact distance of a point to one primitive found its
 * closest point: the warm start of firas_primitive_distance_warm. Owned by
 * the caller (one per point and primitive); set `valid` to 0 before the first
 * call (or after the primitive changed); the functions below keep it up to
 * date. `y` is in the primitive's own frame (m).
 */
typedef struct {
  double y[3];
  int valid; /**< 0: none (start cold); set by the calls: 1 after the cold
                  algorithm, 2 after a certified warm start */
} firas_distance_hint_t;

/**
 * firas_primitive_distance from a warm start: for an ellipsoid or a
 * superquadric and x outside it, Newton on the closest-point conditions
 * from hint->y (the closest point of the last call), accepted only when
 * certified (its foot lies on the surface and the supporting plane there
 * bounds the distance from below, to 1e-10 m); otherwise, and for every
 * other case (x inside, the other types, an invalid hint), exactly
 * firas_primitive_distance. Same units, gradient and answers to NULL or
 * non-finite input. hint (may be NULL: then exactly the cold call) is
 * updated to this call's closest point. Allocation-free; a converged warm
 * start costs a few Newton steps (no descent).
 */
double firas_primitive_distance_warm(const firas_primitive_t *prim,
                                     const double x[3], double grad[3],
                                     firas_distance_hint_t *hint);

/**
 * The envelope level f0 > 0 that the potential's influence reaches when
 * its distance from the surface is `influence_m`: chosen so that every
 * point within influence_m of the true surface has f <= f0 (documented in
 * docs/world.md). A maximisation over the unit sphere: costly (~10^4
 * envelope evaluations), meant for initialisation. 0 for NULL, an
 * influence_m that is not finite and > 0, or a shape so elongated that
 * the search does not converge within 10^6 evaluations (about 0.1 s: a
 * 100 m by 0.1 mm superquadric).
 */
double firas_primitive_f0(const firas_primitive_t *prim, double influence_m);

/** An object: union of primitives minus union of voids. */
typedef struct {
  int num_primitives;
  firas_primitive_t primitives[FIRAS_MAX_OBJECT_PRIMS];
  double f0[FIRAS_MAX_OBJECT_PRIMS];       /**< per primitive */
  int num_voids;
  firas_primitive_t voids[FIRAS_MAX_OBJECT_PRIMS];
  double f0_void[FIRAS_MAX_OBJECT_PRIMS];  /**< per void, for -f */
  double eta, influence;
  firas_contact_mode_t contact;
} firas_object_t;

/**
 * Builds an object from its spec: its primitives, its voids (inner
 * envelopes), and their f0 for spec's influence (one firas_primitive_f0's
 * cost per primitive and void). Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, counts out of
 *         range, eta or influence not finite and > 0, an unknown contact
 *         mode, a primitive firas_primitive_init refuses, or one whose
 *         f0 search does not converge, see firas_primitive_f0).
 */
firas_status_t firas_object_init(const firas_object_spec_t *spec,
                                 firas_object_t *out);

/**
 * Signed distance (m) from world point x to the object's solid
 * (primitives minus voids): > 0 in free space (outside every primitive, or
 * inside a void), < 0 inside the material. grad may be NULL (else zeroed
 * first). 1e100 for a NULL pointer. Costs one firas_primitive_distance per
 * primitive and void.
 */
double firas_object_distance(const firas_object_t *obj, const double x[3],
                             double grad[3]);

/**
 * firas_object_distance with one warm-start hint per primitive then per
 * void (hints[0..num_primitives-1], then hints[num_primitives..]; NULL:
 * exactly firas_object_distance). Each primitive's distance is
 * firas_primitive_distance_warm's; combined as firas_object_distance does.
 */
double firas_object_distance_warm(const firas_object_t *obj, const double x[3],
                                  double grad[3],
                                  firas_distance_hint_t hints[2 * FIRAS_MAX_OBJECT_PRIMS]);

/** At most this many capsules in one firas_capsules_clearance() call. */
#define FIRAS_MAX_CLEARANCE_CAPSULES FIRAS_MAX_JOINTS

/** A capsule in the world: the segment from a to b (m) swept by a ball of
 *  radius `radius` (m, >= 0); a == b makes it a sphere. */
typedef struct {
  double a[3], b[3];
  double radius;
} firas_capsule_t;

/** What firas_capsules_clearance() found. */
typedef struct {
  double distance; /**< smallest clearance, m: the capsule surface's signed
                        distance from the object's material (< 0:
                        penetrating); INFINITY when there is no pair */
  int capsule;     /**< index of that capsule, -1 when there is no pair */
  int object;      /**< index of that object, -1 when there is no pair */
  double point[3]; /**< world point of the capsule's axis where it was found, m */
  int64_t evals;   /**< firas_object_distance() calls made: the cost */
} firas_clearance_t;

/**
 * The one capsule-object clearance: the smallest, over every capsule and
 * every object, of firas_object_distance() along the capsule's axis minus
 * its radius, found by branch and bound on the distance's Lipschitz bound
 * (model/clearance.c explains it). The result is at most spacing_m / 2
 * above the true minimum (as if the axes were sampled every spacing_m),
 * then refined by a golden-section search around the best point; ties go
 * to the lowest capsule, then object, index.
 *
 * Cost: a handful of firas_object_distance() calls per pair far from the
 * best, more (about axis length / spacing_m at worst) for the pairs close
 * to it; out->evals says how many. Pure; does not allocate (its work space,
 * about 10 kB, is on the stack).
 *
 * @param caps       num_caps capsules (0..FIRAS_MAX_CLEARANCE_CAPSULES)
 * @param objs       num_objs objects from firas_object_init (0..FIRAS_MAX_OBJECTS)
 * @param spacing_m  resolution along the axes, m (> 0)
 * @param out        the result (always written when not NULL)
 * @return FIRAS_OK (also for zero capsules or objects: distance INFINITY);
 *         FIRAS_ERR_INVALID_ARG (NULL pointer where entries are needed,
 *         negative count, spacing_m not > 0); FIRAS_ERR_SIZE (too many
 *         capsules or objects).
 */
firas_status_t firas_capsules_clearance(const firas_capsule_t *caps,
                                        int num_caps,
                                        const firas_object_t *objs,
                                        int num_objs, double spacing_m,
                                        firas_clearance_t *out);

/** A triangle mesh in the world frame, counter-clockwise seen from outside. */
typedef struct {
  int num_vertices;
  double *vertices; /**< 3 * num_vertices */
  int num_triangles;
  int *triangles;   /**< 3 * num_triangles vertex indices */
} firas_mesh_t;

/**
 * Mesh of the primitive's true surface (resolution: segments around a
 * circle, 8..512). Allocates out's arrays, owned by the caller: free with
 * firas_mesh_free.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer, resolution out of
 *         range); FIRAS_ERR_NOMEM. *out is zeroed (nothing to free) on
 *         failure.
 */
firas_status_t firas_primitive_mesh(const firas_primitive_t *prim,
                                    int resolution, firas_mesh_t *out);

/** Mesh of the envelope's level set f = level (level finite and > -1);
 *  allocation and return codes as firas_primitive_mesh. */
firas_status_t firas_envelope_mesh(const firas_primitive_t *prim, double level,
                                   int resolution, firas_mesh_t *out);

/**
 * Mesh of an object's material surface: the primitives' surfaces outside
 * every void and the voids' surfaces inside the primitives, turned inward,
 * so that a void is a cavity one can collide with from inside.
 * Allocation and return codes as firas_primitive_mesh.
 */
firas_status_t firas_object_mesh(const firas_object_t *obj, int resolution,
                                 firas_mesh_t *out);

/** Frees a mesh's arrays and zeroes it; NULL or empty is a no-op. */
void firas_mesh_free(firas_mesh_t *mesh);

/**
 * Places PSPs along every link capsule of sc (from its shape start to its
 * tip, with its radius) so that no gap between neighbouring PSP spheres is
 * wider than the link radius, plus one at the tool point (model/psps.c
 * gives the rules). Writes at most max entries of out; *num receives the
 * number needed, also when it is more than max. Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_SIZE (more than max needed);
 *         FIRAS_ERR_INVALID_ARG (NULL pointer, max < 0, a joint count out
 *         of range, a link radius not > 0 or a non-finite link).
 */
firas_status_t firas_psps_auto(const firas_scenario_t *sc,
                               firas_psp_spec_t *out, int max, int *num);

#ifdef __cplusplus
}
#endif
#endif
