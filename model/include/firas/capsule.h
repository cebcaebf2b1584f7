/**
 * @file capsule.h
 * @brief The capsule around a link's collision geometry (URDF import).
 *
 * The field of forces, the planner and the plant see every link as one
 * capsule: the points within `radius` of the segment [a, b]. A URDF link
 * has collision elements (boxes, cylinders, spheres, meshes), each at a
 * pose in the link frame; these functions bound them by a capsule in that
 * frame. Units: m; poses as in scenario.h (xyz + URDF rpy).
 */
#ifndef FIRAS_CAPSULE_H
#define FIRAS_CAPSULE_H

#include <stddef.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A capsule: the points within radius (m, >= 0) of the segment [a, b]
 *  (a == b: a sphere). */
typedef struct {
  double a[3], b[3];
  double radius;
} firas_capsule_t;

/** A link's collision geometry, element by element, in the link frame. */
typedef enum {
  FIRAS_GEOM_BOX = 0,  /**< size: half-extents (x, y, z) */
  FIRAS_GEOM_CYLINDER, /**< size: radius, half-length (axis z) */
  FIRAS_GEOM_SPHERE,   /**< size[0]: radius */
  FIRAS_GEOM_MESH      /**< vertices (already scaled), in the element frame */
} firas_geom_kind_t;

typedef struct {
  firas_geom_kind_t kind;
  firas_pose_t pose;      /**< element frame in the link frame */
  double size[3];         /**< BOX, CYLINDER, SPHERE: m, > 0 */
  const double *vertices; /**< MESH: 3 * num_vertices, m (caller-owned) */
  size_t num_vertices;    /**< MESH: >= 1 */
} firas_geom_t;

/**
 * A capsule containing every element of geom[0..n-1] (every point of each
 * box, cylinder, sphere and mesh vertex; a mesh's faces are the convex
 * combinations of its vertices, which a capsule, being convex, then holds
 * too). One box, cylinder or sphere gives the smallest such capsule; a
 * union gives a fitted one (axis along the principal direction of the
 * geometry, the shortest segment and smallest radius for that axis).
 * Pure; does not allocate beyond a bounded workspace on the stack.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG for NULL pointers, n == 0, a
 *   non-positive or non-finite size, or a mesh with no vertex.
 */
firas_status_t firas_capsule_around(const firas_geom_t *geom, size_t n,
                                    firas_capsule_t *out);

/**
 * Reads a mesh file (STL, DAE and whatever else assimp reads) and returns
 * its vertices, scaled by scale[3], in the mesh's own frame: *vertices is
 * malloc'ed (3 * *num doubles), the caller frees it.
 * @return FIRAS_OK; FIRAS_ERR_IO (the file cannot be read or holds no
 *   vertex: one line "FILE: why" in err); FIRAS_ERR_INVALID_ARG for NULL
 *   pointers or a non-positive scale; FIRAS_ERR_NOMEM.
 */
firas_status_t firas_mesh_vertices(const char *file, const double scale[3],
                                   double **vertices, size_t *num, char *err,
                                   size_t err_len);

#ifdef __cplusplus
}
#endif

#endif
