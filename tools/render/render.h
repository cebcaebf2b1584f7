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
 */
#ifndef FIRAS_RENDER_H
#define FIRAS_RENDER_H

#include <stdint.h>
#include <stdio.h>

#include "firas/model.h"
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

/* ---- Camera ------------------------------------------------------------- */

typedef struct {
  double eye[3];    /**< m, world */
  double target[3]; /**< m, world */
  double up[3];     /**< unit, world */
  double fovy_deg;  /**< vertical field of view, degrees, in (1, 170) */
} rnd_camera_t;

/**
 * 1 if every revolute axis of the model at q0 is parallel to one axis a
 * and every prismatic axis is perpendicular to it (a planar arm; *axis
 * receives a), else 0. A chain without a revolute joint is not planar.
 */
int rnd_is_planar(const firas_scenario_t *sc, const firas_model_t *model,
                  double axis[3]);

/**
 * The default camera for sc: a planar arm seen perpendicular to its plane
 * (x right, z up when the plane is vertical; from above when it is
 * horizontal), a spatial arm in three-quarter view (azimuth -45 deg,
 * elevation 30 deg); framing the arm's reach, the objects and the goals.
 */
firas_status_t rnd_camera_default(const firas_scenario_t *sc,
                                  const firas_model_t *model, int width,
                                  int height, rnd_camera_t *cam);

/** The scenario's own camera (spec validated by the loader), up from world z. */
void rnd_camera_from_spec(const firas_camera_spec_t *spec, rnd_camera_t *cam);

/** Column-major 4x4 view and projection matrices (OpenGL's convention). */
void rnd_camera_matrices(const rnd_camera_t *cam, int width, int height,
                         double view[16], double proj[16]);

/**
 * Pixel coordinates (from the top-left, see above) of world point X seen
 * by cam; returns 0 if the point is behind the camera, else 1.
 */
int rnd_project(const rnd_camera_t *cam, int width, int height,
                const double X[3], double *px, double *py);

/* ---- Frame schedule ----------------------------------------------------- */

/** Sim-time instant of frame k at fps frames per second, us. */
int64_t rnd_frame_utime(int64_t k, int fps);

/** Index of the first frame at or after utime u (>= 0). */
int64_t rnd_first_frame(int64_t u, int fps);

/* ---- Scene -------------------------------------------------------------- */

/** What one frame shows, besides the scene built from the scenario. */
typedef struct {
  int64_t k;                     /**< frame index */
  int64_t utime;                 /**< the frame's instant t_k, us */
  int num_joints;
  const double *q;               /**< the state's joint positions */
  int have_goal;                 /**< 1 if a task (EXEC_TASK) gives the goal */
  double goal[3];                /**< the latest task's goal, m */
  int num_psps;                  /**< PSPs to draw (the latest task's) ... */
  const firas_psp_spec_t *psps;  /**< ... or NULL: the scenario's */
  int have_status;               /**< 1 if an EXEC_STATUS at or before t_k */
  int8_t state;                  /**< its state (exec_status_t constants) */
  double distance;               /**< its distance to the goal, m */
  int have_clearance;            /**< 1 if it reported objects */
  double min_clearance;          /**< smallest of its clearances, m */
} rnd_frame_t;

typedef struct rnd_scene rnd_scene_t;

/**
 * Builds the OSMesa context and the static geometry (floor, capsules,
 * objects, envelopes when `envelopes`) for sc at width x height pixels.
 * *out is owned by the caller (rnd_scene_destroy). One scene per thread.
 * @return FIRAS_OK, FIRAS_ERR_INVALID_ARG, FIRAS_ERR_NOMEM, FIRAS_ERR_IO
 *         (OSMesa failed; err says why)
 */
firas_status_t rnd_scene_create(const firas_scenario_t *sc,
                                const rnd_camera_t *cam, int width, int height,
                                int envelopes, rnd_scene_t **out, char *err,
                                size_t err_len);
void rnd_scene_destroy(rnd_scene_t *s); /**< NULL is a no-op */

/**
 * Renders one frame; *rgb receives the scene's top-down RGB buffer
 * (width * height * 3 bytes, owned by the scene, valid until the next
 * call). Frames must come in increasing k (the trail keeps the tool point
 * of every frame drawn so far).
 */
firas_status_t rnd_scene_render(rnd_scene_t *s, const rnd_frame_t *f,
                                const unsigned char **rgb);

/**
 * Colour of a PSP from its clearance c (m, from its sphere to the nearest
 * object's true surface) relative to that object's influence distance d:
 * r = c / d; r >= 1 green (outside every influence: no repulsion), r in
 * (0, 1) from green through yellow (r = 0.5) to red (r -> 0), r <= 0
 * (penetration) dark red. No object: grey.
 */
void rnd_psp_colour(int have_object, double ratio, float rgb[3]);

/* ---- Text and PNG ------------------------------------------------------- */

/**
 * Draws text into a top-down RGB image with the embedded 5x7 font scaled
 * by `scale`, top-left corner at (x, y). Lower-case letters are drawn as
 * capitals; unknown characters as '?'. Returns the width drawn, px.
 */
int rnd_text(unsigned char *rgb, int width, int height, int x, int y,
             int scale, const unsigned char colour[3], const char *text);

/** Width in pixels of text at `scale`. */
int rnd_text_width(const char *text, int scale);

/** Writes a top-down RGB image as a PNG file (zlib level 3). */
firas_status_t rnd_png_write(const char *path, int width, int height,
                             const unsigned char *rgb);

/** Same, to an open stream. */
firas_status_t rnd_png_write_stream(FILE *f, int width, int height,
                                    const unsigned char *rgb);

/**
 * Reads an 8-bit RGB or RGBA PNG into a malloc'd top-down RGB buffer
 * (used by the tests).
 */
firas_status_t rnd_png_read(const char *path, int *width, int *height,
                            unsigned char **rgb);

#ifdef __cplusplus
}
#endif
#endif
