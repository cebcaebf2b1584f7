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
#include "firas/world.h" /* firas_capsule_t */

#ifdef __cplusplus
extern "C" {
#endif

/* A capsule: world.h's firas_capsule_t, the points within radius (m,
 * >= 0) of the segment [a, b] (a == b: a sphere); here in the link frame. */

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
 * box, cylinder and sphere, and every mesh vertex; a mesh's faces are the
 * convex combinations of its vertices, which a capsule, being convex, then
 * holds too). The radius is inflated by 1e-10 of the geometry's size and
 * distance from the link origin, to cover rounding.
 *
 * One box, cylinder or sphere (n == 1) gives the smallest capsule in this
 * sense: the least radius, and for it the shortest segment (both unique).
 * A sphere r: itself. A cylinder r, h: radius r, the segment +-h on its
 * axis. A box: its cross-section's half-diagonal about its longest edge,
 * the segment +-that edge's half-length. (The least volume can differ: a
 * cube of half-side 1 fits in a ball of radius sqrt(3), 6.9 pi against
 * 7.8 pi for radius sqrt(2) and segment +-1; a flat cylinder likewise. The
 * radius is what the field of forces pays along the whole link.)
 *
 * A union (n > 1, or one mesh) gives a fitted capsule: its axis line is
 * the principal direction of the geometry's points through their centroid;
 * for that line, the least radius and the shortest segment, computed
 * exactly (box corners, sphere centres and radii, each cylinder's rims by
 * the roots of trigonometric polynomials; no sampling). One point gives a
 * radius 0 capsule at it; collinear points, their segment.
 * Pure; does not allocate (fixed-size workspace on the stack).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG for NULL pointers, n == 0, a
 *   non-positive or non-finite size, a non-finite pose or vertex, or a
 *   mesh with no vertex.
 */
firas_status_t firas_capsule_around(const firas_geom_t *geom, size_t n,
                                    firas_capsule_t *out);

/**
 * Reads a mesh file (STL, DAE and whatever else assimp reads) and returns
 * its vertices, scaled by scale[3], in the mesh's own frame: every vertex
 * of every mesh in the file, placed by the file's node transforms, kept as
 * read (an STL gives 3 per triangle); a COLLADA file's unit is applied,
 * its up axis is not (URDF reads a mesh's coordinates in the link frame).
 * *vertices is malloc'ed (3 * *num doubles), the caller frees it; NULL
 * and 0 on failure.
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
