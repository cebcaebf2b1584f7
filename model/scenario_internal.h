/*
 * Private to the scenario loader (model/scenario*.c): the JSON-path toolkit
 * every section parser uses, and the sections themselves.
 *
 * The toolkit's one rule: every check reports one line
 * "SOURCE: JSON.PATH: expected ..., got ..." through scn_fail() and returns
 * FIRAS_ERR_SCENARIO; the getters thread the JSON path down the tree so each
 * message names exactly the value at fault. Nothing here allocates.
 *
 *   scenario_json.c     messages, paths, typed getters (this toolkit)
 *   scenario_arm.c      arm: base, joints, limits, links, inertia; initial.q
 *   scenario_objects.c  objects, their primitives and voids; PSPs
 *   scenario_run.c      control, plan, sim, camera
 *   scenario_checks.c   geometry: voids inside objects, start pose clear,
 *                       plan points within reach (and a planar arm's plane)
 *   scenario.c          the top level and the entry points
 *   scenario_override.c --set KEY=VALUE on the text, before the loader
 */
#ifndef FIRAS_SCENARIO_INTERNAL_H
#define FIRAS_SCENARIO_INTERNAL_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

#include <cJSON.h>

#include "firas/scenario.h"

#define PATH_LEN 256
#define FIRAS_PI 3.14159265358979323846

#define TRY(expr)                                                              \
  do {                                                                         \
    firas_status_t try_status_ = (expr);                                       \
    if (try_status_ != FIRAS_OK) return try_status_;                           \
  } while (0)

/* Where messages go: the file's name and the caller's buffer. */
typedef struct {
  const char *source;
  char *err;
  size_t err_len;
} ctx_t;

/* What the file says that has no field of its own in firas_scenario_t until
 * a later section resolves it (per-joint overrides, per-object overrides). */
typedef struct {
  double rho_q[FIRAS_MAX_JOINTS]; /* arm.joints[i].limits.rho_q, or NAN */
  int eta_given[FIRAS_MAX_OBJECTS], influence_given[FIRAS_MAX_OBJECTS];
} pending_t;

/* A closed or open interval; an infinite end means "no bound". */
typedef struct {
  double lo, hi;
  int lo_open, hi_open;
} range_t;

static const range_t ANY = {-INFINITY, INFINITY, 0, 0};
static const range_t POSITIVE = {0.0, INFINITY, 1, 0};
static const range_t NONNEGATIVE = {0.0, INFINITY, 0, 0};

#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))

/* ---- messages (scenario_json.c) ------------------------------------------ */

/* Copies at most `max` characters of s, replacing control characters, so
 * text from the file can never break the one-line message. */
void scn_printable(char *dst, size_t n, const char *s, size_t max);

/* "SOURCE<where><message>", e.g. where = ":3:14: " for a syntax error;
 * returns FIRAS_ERR_SCENARIO. */
PRINTF_LIKE(3, 4)
firas_status_t scn_fail_at(const ctx_t *c, const char *where, const char *fmt,
                           ...);

/* "SOURCE: PATH: <message>"; returns FIRAS_ERR_SCENARIO. */
PRINTF_LIKE(3, 4)
firas_status_t scn_fail(const ctx_t *c, const char *path, const char *fmt, ...);

/* Reads the file at path whole into *text ('\0'-terminated, len bytes
 * before it; malloc'd, the caller frees it); errors as
 * firas_scenario_load's FIRAS_ERR_IO / FIRAS_ERR_NOMEM (scenario.c). */
firas_status_t scn_read_all(const char *path, char **text, size_t *len,
                            char *err, size_t err_len);

/* What a JSON value is, for the "got ..." half of a message. */
const char *scn_describe(const cJSON *it, char *buf, size_t n);

#define GOT(it) scn_describe((it), got_buf_, sizeof got_buf_)
#define GOT_BUF char got_buf_[96]

/* "a number > 0", "a number in (0, 0.01]", "a finite number" */
const char *scn_range_text(range_t r, char *buf, size_t n);
/* "an array of 3 finite numbers", "an array of 3 numbers, each >= 0" */
const char *scn_array_text(int count, range_t r, char *buf, size_t n);

/* ---- paths --------------------------------------------------------------- */

/* Marks a path cut at PATH_LEN (len: what snprintf returned) with "...". */
void scn_mark_truncated(char out[PATH_LEN], int len);
/* out = parent.key (key alone at the top level) */
void scn_path_key(char out[PATH_LEN], const char *parent, const char *key);
/* out = parent[i] */
void scn_path_index(char out[PATH_LEN], const char *parent, int i);

/* The elements of an array, in order, each with its index and path:
 *   for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, arr_path);) ... */
typedef struct {
  const cJSON *e;      /* the element */
  int i;               /* its index */
  char path[PATH_LEN]; /* arr_path[i] */
} scn_elem_t;
#define SCN_ELEMS {NULL, -1, ""}
bool scn_next(scn_elem_t *it, const cJSON *arr, const char *arr_path);

/* ---- members and values -------------------------------------------------- */

/* Rejects keys not in `allowed` (NULL-terminated) and repeated keys; keys
 * starting with '_' are comments and skipped. */
firas_status_t scn_check_keys(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *const *allowed);

/* Finds obj[key] (NULL if absent) and its path; a missing required key is
 * an error saying `what` was expected. */
firas_status_t scn_member(const ctx_t *c, const cJSON *obj, const char *path,
                          const char *key, const char *what, int required,
                          const cJSON **item, char item_path[PATH_LEN]);

/* obj[key] must be an object with only the allowed keys. */
firas_status_t scn_get_object(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key,
                              const char *const *allowed, const cJSON **out,
                              char out_path[PATH_LEN]);

/* obj[key]: an array of lo..hi elements (`what` says so in the message).
 * An optional key that is absent gives *arr = NULL and *n = 0. */
firas_status_t scn_get_array(const ctx_t *c, const cJSON *obj,
                             const char *path, const char *key,
                             const char *what, int lo, int hi, int required,
                             const cJSON **arr, char arr_path[PATH_LEN],
                             int *n);

/* `it` as a number in r; `note`, if not NULL, says why the range is what it
 * is. */
firas_status_t scn_to_number(const ctx_t *c, const cJSON *it, const char *path,
                             range_t r, const char *note, double *out);

/* obj[key] as a number in r; def == NULL makes the key required. */
firas_status_t scn_get_number(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key, range_t r,
                              const char *note, const double *def,
                              double *out);

/* `it` must be an array of exactly n numbers, each in r. */
firas_status_t scn_to_vector(const ctx_t *c, const cJSON *it, const char *path,
                             int n, range_t r, double *out);

/* obj[key] (required) as an array of exactly n numbers, each in r. */
firas_status_t scn_get_vector(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key, int n,
                              range_t r, double *out);

/* obj[key] (required) must be a string; *it and p receive it and its path. */
firas_status_t scn_get_string(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key,
                              const char *what, const cJSON **it,
                              char p[PATH_LEN]);

/* A name: 1 .. FIRAS_NAME_LEN-1 printable characters. */
firas_status_t scn_get_name(const ctx_t *c, const cJSON *obj, const char *path,
                            const char *key, char out[FIRAS_NAME_LEN]);

/* The i-th of an array's names (they lie `stride` bytes apart from `first`)
 * must differ from those before it; `noun` names the elements ("joint"). */
firas_status_t scn_check_unique_name(const ctx_t *c, const char *first,
                                     size_t stride, int i, const char *noun,
                                     const char *elem_path,
                                     const char *array_path);

/* obj[key] as one of the strings in `choices` (NULL-terminated); its index
 * in *out. def < 0 makes the key required, else it is the default index. */
firas_status_t scn_get_choice(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key,
                              const char *const *choices, int def, int *out);

/* ---- sections ------------------------------------------------------------ */

/* scenario_arm.c */
firas_status_t scn_parse_arm(const ctx_t *c, const cJSON *root,
                             firas_scenario_t *s, pending_t *pend);
firas_status_t scn_parse_initial(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s);
/* scenario_objects.c */
firas_status_t scn_parse_objects(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s, pending_t *pend);
/* Objects without their own eta / influence take control's. */
void scn_resolve_object_gains(firas_scenario_t *s, const pending_t *pend);
firas_status_t scn_parse_psps(const ctx_t *c, const cJSON *root,
                              firas_scenario_t *s);
/* scenario_run.c */
firas_status_t scn_parse_control(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s, const pending_t *pend);
firas_status_t scn_parse_plan(const ctx_t *c, const cJSON *root,
                              firas_scenario_t *s);
firas_status_t scn_parse_mission(const ctx_t *c, const cJSON *root,
                                 firas_mission_spec_t *m);
/* `arr` as one number per joint of s, each strictly inside its joint's
 * limits (initial.q, plan[k].via[i].q). */
firas_status_t scn_to_q(const ctx_t *c, const cJSON *arr, const char *path,
                        const firas_scenario_t *s, double *q);
firas_status_t scn_parse_sim(const ctx_t *c, const cJSON *root,
                             firas_sim_spec_t *sim);
firas_status_t scn_parse_camera(const ctx_t *c, const cJSON *root,
                                firas_camera_spec_t *cam);
/* scenario_checks.c: needs the whole arm, the objects and the PSPs. */
firas_status_t scn_check_geometry(const ctx_t *c, const firas_scenario_t *s);
/* scenario_checks.c: every plan goal, path point and via-point within the
 * arm's reach (firas_arm_reach) and, for an arm whose tool moves in a
 * plane, in that plane, each within its op's tolerance. */
firas_status_t scn_check_reach(const ctx_t *c, const firas_scenario_t *s);

#endif
