/*
 * A URDF arm written out as the hand-written chain (firas/urdf.h), so that
 * a log of the run needs no URDF or mesh file.
 */
#include "firas/urdf.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

/* A growing text; every append fails once memory has run out. */
typedef struct {
  char *s;
  size_t len, cap;
  int nomem;
} text_t;

__attribute__((format(printf, 2, 3)))
static void put(text_t *t, const char *fmt, ...)
{
  for (int tries = 0; !t->nomem && tries < 2; tries++) {
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(t->s + t->len, t->cap - t->len, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n < t->cap - t->len) {
      t->len += (size_t)n;
      return;
    }
    size_t cap = t->cap * 2 + (size_t)(n > 0 ? n : 0) + 1;
    char *s = realloc(t->s, cap);
    if (s == NULL || n < 0) {
      t->nomem = 1;
      return;
    }
    t->s = s;
    t->cap = cap;
  }
}

/* s as a JSON string literal (quotes and escapes), malloc'ed, or NULL. */
static char *json_string(const char *s)
{
  cJSON *item = cJSON_CreateStringReference(s);
  char *out = item ? cJSON_PrintUnformatted(item) : NULL;
  cJSON_Delete(item); /* a reference: s stays */
  return out;
}

static void put_v3(text_t *t, const char *key, const double v[3])
{
  put(t, "\"%s\": [%.17g, %.17g, %.17g]", key, v[0], v[1], v[2]);
}

static void put_pose(text_t *t, const char *key, const firas_pose_t *p)
{
  put(t, "\"%s\": {", key);
  put_v3(t, "xyz", p->xyz);
  put(t, ", ");
  put_v3(t, "rpy", p->rpy);
  put(t, "}");
}

static void put_joint(text_t *t, const firas_joint_spec_t *j)
{
  const double *I = j->inertia;
  put(t, "{\"name\": ");
  char *name = json_string(j->name);
  put(t, "%s, \"type\": \"%s\", ", name ? name : "\"\"",
      j->type == FIRAS_JOINT_PRISMATIC ? "prismatic" : "revolute");
  if (name == NULL) t->nomem = 1;
  free(name);
  put_pose(t, "origin", &j->origin);
  put(t, ", ");
  put_v3(t, "axis", j->axis);
  put(t, ", \"limits\": {\"lower\": %.17g, \"upper\": %.17g, \"effort\": "
      "%.17g, \"velocity\": %.17g}", j->lower, j->upper, j->effort,
      j->velocity);
  put(t, ", \"link\": {\"mass\": %.17g, ", j->mass);
  put_v3(t, "com", j->com);
  put(t, ", \"inertia\": [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g], "
      "\"shape\": {", I[0], I[1], I[2], I[3], I[4], I[5]);
  put_v3(t, "start", j->start);
  put(t, ", ");
  put_v3(t, "tip", j->tip);
  put(t, ", \"radius\": %.17g}}}", j->radius);
}

/* The arm of sc as hand-written JSON text, urdf its comment. */
static char *arm_text(const firas_scenario_t *sc, const char *urdf)
{
  text_t t = {malloc(4096), 0, 4096, 0};
  if (t.s == NULL) return NULL;
  char *u = json_string(urdf);
  put(&t, "{\"_urdf\": %s, ", u ? u : "\"\"");
  if (u == NULL) t.nomem = 1;
  free(u);
  put_pose(&t, "base", &sc->base);
  put(&t, ", \"joints\": [");
  for (int i = 0; i < sc->num_joints; i++) {
    put(&t, i ? ",\n    " : "\n    ");
    put_joint(&t, &sc->joints[i]);
  }
  put(&t, "], ");
  put_v3(&t, "tool", sc->tool);
  put(&t, "}");
  if (t.nomem) {
    free(t.s);
    return NULL;
  }
  return t.s;
}

firas_status_t firas_scenario_self_contained(const char *text,
                                             const firas_scenario_t *sc,
                                             char **out, char *err,
                                             size_t err_len)
{
  if (text == NULL || sc == NULL || out == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_self_contained: NULL argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  *out = NULL;
  cJSON *root = cJSON_Parse(text);
  cJSON *arm = cJSON_GetObjectItemCaseSensitive(root, "arm");
  const char *urdf =
      cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(arm, "urdf"));
  if (!cJSON_IsObject(root) || !cJSON_IsObject(arm)) {
    cJSON_Delete(root);
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_self_contained: expected a "
               "scenario (a JSON object with an arm)");
    return FIRAS_ERR_INVALID_ARG;
  }
  if (urdf == NULL) {
    cJSON_Delete(root);
    return FIRAS_OK;
  }
  char *arm_json = arm_text(sc, urdf);
  cJSON *raw = arm_json ? cJSON_CreateRaw(arm_json) : NULL;
  free(arm_json);
  if (raw == NULL || !cJSON_ReplaceItemInObjectCaseSensitive(root, "arm", raw)) {
    cJSON_Delete(raw);
    cJSON_Delete(root);
    return FIRAS_ERR_NOMEM;
  }
  *out = cJSON_Print(root);
  cJSON_Delete(root);
  return *out != NULL ? FIRAS_OK : FIRAS_ERR_NOMEM;
}
