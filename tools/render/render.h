/**
 * @file render.h
 * @brief firas-render's core (internal to tools/render and its tests):
 *        camera, frame schedule, OSMesa scene, bitmap text, PNG output.
 *
 * Conventions: world frame and metres as everywhere in firas; image pixels
 * are counted from the top-left corner (x right, y down), pixel (i, j) has
 * its centre at (i + 0.5, j + 0.5). Frame k of a run is the picture at the
 * sim-time instant t_k = floor(k * 1e6 / fps) us, showing the latest
 * ARM_STATE with utime <= t_k.
 *
 * Return convention: firas_status_t (FIRAS_OK = 0) for every function that
 * can fail; the few that return an int return a value (a predicate, a
 * width), said per function. Nothing here keeps global state; nothing but
 * the scene (rnd_scene_t, one per thread) owns memory.
 */
#ifndef FIRAS_RENDER_H
#define FIRAS_RENDER_H

#include <stdint.h>
#include <stdio.h>

#include "firas/model.h"
#include "firas/motion.h"
#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Colours (RGB, 0..255) the tests look for ---------------------------- */
#define RND_TOOL_RGB 255, 0, 255   /**< tool point marker (unlit, drawn on top) */
#define RND_GOAL_RGB 0, 200, 255   /**< goal marker (unlit, drawn on top) */
#define RND_TOOL_MARKER_PX 6       /**< tool marker radius, pixels */
#define RND_GOAL_MARKER_PX 7       /**< goal marker half-size, pixels */
#define RND_VIA_RGB 120, 70, 255   /**< decision's via-points (ACTION), on top */
#define RND_ACTIVE_RGB 40, 255, 120 /**< outline of the active set's objects (ACTION_STATUS) */
#define RND_VIA_MARKER_PX 4        /**< via-point marker half-size, pixels */

/* ---- Camera ------------------------------------------------------------- */

typedef struct {
  double eye[3];    /**< m, world */
  double target[3]; /**< m, world */
  double up[3];     /**< unit, world */
  double fovy_deg;  /**< vertical field of view, degrees, in (1, 170) */
} rnd_camera_t;

/**
 * Whether the arm is planar at sc->q0: every revolute axis parallel to one
 * axis a and every prismatic axis perpendicular to it (a chain without a
 * revolute joint is not planar).
 * @param model      built from sc (borrowed)
 * @param is_planar  receives 1 (planar) or 0
 * @param axis       receives a (unit, world) when planar; may be NULL
 * Allocates (a firas_data_t, freed before it returns).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (sc, model or is_planar NULL);
 *         FIRAS_ERR_NOMEM; a status of firas_fk (q0 not valid)
 */
firas_status_t rnd_is_planar(const firas_scenario_t *sc,
                             const firas_model_t *model, int *is_planar,
                             double axis[3]);

/**
 * The default camera for sc at width x height pixels: a planar arm seen
 * perpendicular to its plane (x right, z up when the plane is vertical;
 * from above when it is horizontal), a spatial arm in three-quarter view
 * (azimuth -45 deg, elevation 30 deg); framing the arm at q0 and the
 * plan's goals and path points, each also moved by half the arm's reach
 * along every world axis (in its plane for a planar arm; never beyond the
 * reach around the base, at most a tenth of it under the floor), and the
 * objects, with a 5 % margin, 40 deg vertical field of view. Allocates
 * (and frees) its working points.
 * @param model  built from sc (borrowed)
 * @param cam    receives the camera (untouched on error)
 * Allocates (a firas_data_t, freed before it returns).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL pointer, a size <= 0);
 *         FIRAS_ERR_NOMEM; a status of firas_fk (q0 not valid)
 */
firas_status_t rnd_camera_default(const firas_scenario_t *sc,
                                  const firas_model_t *model, int width,
                                  int height, rnd_camera_t *cam);

/**
 * The scenario's own camera (spec validated by the loader: eye != target,
 * fov in (1, 170) deg): up is world z, or world y when looking straight up
 * or down. No allocation; cannot fail.
 */
void rnd_camera_from_spec(const firas_camera_spec_t *spec, rnd_camera_t *cam);

/**
 * Column-major 4x4 view and projection matrices (OpenGL's convention) of
 * cam for a width x height image (> 0); near and far planes at 0.02 and 20
 * times the eye-target distance. No allocation; cannot fail.
 */
void rnd_camera_matrices(const rnd_camera_t *cam, int width, int height,
                         double view[16], double proj[16]);

/**
 * Pixel coordinates *px, *py (from the top-left, see above; may lie
 * outside the image) of world point X (m) seen by cam. A predicate, not a
 * status: returns 1 if the point is in front of the camera (then *px, *py
 * are set), 0 if it is behind (they are not). No allocation.
 */
int rnd_project(const rnd_camera_t *cam, int width, int height,
                const double X[3], double *px, double *py);

/* ---- Frame schedule ----------------------------------------------------- */

/** Sim-time instant of frame k (>= 0) at fps (> 0) frames per second, us. */
int64_t rnd_frame_utime(int64_t k, int fps);

/** Index of the first frame at or after utime u (us; >= 0 returned). */
int64_t rnd_first_frame(int64_t u, int fps);

/* ---- Scene -------------------------------------------------------------- */

/** What one frame shows, besides the scene built from the scenario. */
typedef struct {
  int64_t k;                     /**< frame index */
  int64_t utime;                 /**< the frame's instant t_k, us */
  int num_joints;
  const double *q;               /**< the state's joint positions, rad or m */
  int have_goal;                 /**< 1 if a task (EXEC_TASK) gives the goal */
  double goal[3];                /**< the latest task's goal, m, world */
  int num_psps;                  /**< PSPs to draw (the latest task's) ... */
  const firas_psp_spec_t *psps;  /**< ... or NULL: the scenario's */
  int have_status;               /**< 1 if an EXEC_STATUS at or before t_k */
  int8_t state;                  /**< its state (exec_status_t constants) */
  double distance;               /**< its distance to the goal, m */
  int have_clearance;            /**< 1 if it reported objects */
  double min_clearance;          /**< smallest of its clearances, m */
  /** The scenario objects' poses at the frame's state (OBJECTS): each drawn
   *  displaced, an absent one not at all; NULL: as the scenario puts them. */
  const firas_object_poses_t *objects;
  int num_via;                   /**< the action in force's via-points (ACTION) */
  const double (*via)[3];        /**< ... world, m (NULL when none) */
  int num_active;                /**< the active set (ACTION_STATUS): scenario */
  const int32_t *active;         /**< ... object indices (NULL when none) */
} rnd_frame_t;

typedef struct rnd_scene rnd_scene_t;

/**
 * Builds the OSMesa context and the static geometry (floor, capsules,
 * objects, envelopes when `envelopes` != 0) for sc seen by cam at width x
 * height pixels. sc and cam are copied. Allocates the scene, its model
 * and its buffers; *out (NULL on error) is owned by the caller and freed
 * with rnd_scene_destroy(). One scene per thread: the context is made
 * current on the calling thread.
 * @param err  receives one line saying why on error (may be NULL)
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL pointer, a size <= 0, an
 *         object without a mesh); FIRAS_ERR_NOMEM; a status of the model or
 *         of firas_object_init; FIRAS_ERR_IO (OSMesa or OpenGL failed)
 */
firas_status_t rnd_scene_create(const firas_scenario_t *sc,
                                const rnd_camera_t *cam, int width, int height,
                                int envelopes, rnd_scene_t **out, char *err,
                                size_t err_len);

/** Frees a scene and its context; NULL is a no-op. */
void rnd_scene_destroy(rnd_scene_t *s);

/**
 * Renders frame f; *rgb receives the scene's top-down RGB buffer (width *
 * height * 3 bytes, owned by the scene, valid until the next call). Frames
 * must come in increasing k (the trail keeps the tool point of every frame
 * drawn so far; a k drawn again adds no point). Same inputs, same bytes.
 * Allocates only to grow the trail (amortised doubling).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL pointer, num_joints not
 *         the scenario's); FIRAS_ERR_NONFINITE (q); FIRAS_ERR_NOMEM (the
 *         trail); FIRAS_ERR_IO (OSMesa or OpenGL failed); a status of
 *         firas_fk
 */
firas_status_t rnd_scene_render(rnd_scene_t *s, const rnd_frame_t *f,
                                const unsigned char **rgb);

/**
 * Colour (rgb in 0..1) of a PSP from its clearance c (m, from its sphere
 * to the nearest object's true surface) relative to that object's
 * influence distance d: ratio = c / d; >= 1 green (outside every
 * influence: no repulsion), in (0, 1) from green through yellow (0.5) to
 * red (-> 0), <= 0 (penetration) dark red. have_object 0: grey. No
 * allocation; cannot fail.
 */
void rnd_psp_colour(int have_object, double ratio, float rgb[3]);

/* ---- Text and PNG ------------------------------------------------------- */

/**
 * Draws text into a top-down RGB image (width x height, 3 bytes a pixel)
 * with the embedded 5x7 font scaled by `scale` (>= 1), top-left corner at
 * pixel (x, y), clipped to the image. Lower-case letters are drawn as
 * capitals; unknown characters as '?'. No allocation.
 * @return the width drawn, px (a value, not a status)
 */
int rnd_text(unsigned char *rgb, int width, int height, int x, int y,
             int scale, const unsigned char colour[3], const char *text);

/** Width in pixels of text drawn at `scale` (a value, not a status). */
int rnd_text_width(const char *text, int scale);

/** The overlay's font scale for a width x height frame: 1 up to 540 px
 *  high, then the height / 360 rounded (2 at 720, 3 at 1080, 4 at 1440),
 *  so that the text keeps its size on the page (a value, not a status). */
int rnd_text_scale(int width, int height);

/** What a frame draws, for its legend (1: drawn). The arm, the tool point
 *  and the tool path always are. */
typedef struct {
  int goal, psps, objects, active, via;
} rnd_legend_t;

/** Frames less high than this get no legend (it would hide the scene). */
#define RND_LEGEND_MIN_HEIGHT 360

/**
 * Draws the legend into a finished top-down RGB frame (bottom left: one
 * swatch and name per kind of thing `what` says is drawn) and, when there
 * are PSPs and objects, the PSPs' colour scale (bottom right:
 * rnd_psp_colour from clearance / influence 0 to 1). Text at
 * rnd_text_scale; nothing when height < RND_LEGEND_MIN_HEIGHT or a
 * pointer is NULL. No allocation; cannot fail.
 */
void rnd_legend(unsigned char *rgb, int width, int height, const rnd_legend_t *what);

/**
 * Writes a top-down RGB image (width x height, 3 bytes a pixel) as an
 * 8-bit RGB PNG file at path (zlib level 3, sub filter: the same bytes for
 * the same pixels), replacing it. Allocates only inside libpng.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL, a size <= 0);
 *         FIRAS_ERR_NOMEM; FIRAS_ERR_IO (cannot open, write or close)
 */
firas_status_t rnd_png_write(const char *path, int width, int height,
                             const unsigned char *rgb);

/** Same, to an open stream f (not closed). Same return codes. */
firas_status_t rnd_png_write_stream(FILE *f, int width, int height,
                                    const unsigned char *rgb);

/**
 * Reads an 8-bit RGB or RGBA PNG (alpha dropped) into a top-down RGB
 * buffer *rgb, malloc'd: the caller frees it (used by the tests).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL); FIRAS_ERR_NOMEM;
 *         FIRAS_ERR_IO (cannot read, or not a PNG)
 */
firas_status_t rnd_png_read(const char *path, int *width, int *height,
                            unsigned char **rgb);

#ifdef __cplusplus
}
#endif
#endif
