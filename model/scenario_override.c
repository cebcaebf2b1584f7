/*
 * Command-line overrides of a scenario: "--set KEY=VALUE" applied to the
 * file's JSON text before the loader sees it, so that the result is
 * validated exactly like a file (firas_scenario_override,
 * firas_scenario_load_set in firas/scenario.h). KEY is a JSON path in the
 * loader's own syntax (the one its errors print): names joined by '.',
 * array elements as [N], e.g. plan[0].goal.
 */
#include "firas/scenario.h"

#include "scenario_internal.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SET_SHOWN 120 /* characters of a --set its message repeats */

/* "--set KEY=VALUE: <why>" into err; returns st. */
PRINTF_LIKE(5, 6)
static firas_status_t set_fail(firas_status_t st, const char *set, char *err,
                               size_t err_len, const char *fmt, ...)
{
  if (err == NULL || err_len == 0)
    return st;
  char shown[SET_SHOWN + 4];
  scn_printable(shown, sizeof shown, set, SET_SHOWN);
  int k = snprintf(err, err_len, "--set %s: ", shown);
  if (k >= 0 && (size_t)k < err_len) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + k, err_len - (size_t)k, fmt, ap);
    va_end(ap);
  }
  for (char *p = err; *p != '\0'; p++)
    if (*p == '\n' || *p == '\r') *p = ' ';
  return st;
}

static const char *kind_of(const cJSON *it)
{
  if (cJSON_IsObject(it)) return "an object";
  if (cJSON_IsArray(it)) return "an array";
  if (cJSON_IsNumber(it)) return "a number";
  if (cJSON_IsString(it)) return "a string";
  if (cJSON_IsBool(it)) return "a boolean";
  return "null";
}

/* One step of a KEY: a member name, or an index (name[0] == '\0'). */
typedef struct {
  char name[PATH_LEN];
  long index;
} step_t;

/* Reads the step at key[*at] (*at moves past it and its '.'); walked is the
 * path so far, for messages. 0 on success, else the message in why. */
static int next_step(const char *key, size_t *at, step_t *s, char *why,
                     size_t why_len)
{
  size_t i = *at;
  s->name[0] = '\0';
  s->index = -1;
  if (key[i] == '[') {
    char *end = NULL;
    if (!isdigit((unsigned char)key[i + 1])) {
      snprintf(why, why_len, "expected an index [N] at character %zu of the key", i + 1);
      return -1;
    }
    s->index = strtol(key + i + 1, &end, 10);
    if (*end != ']' || s->index > 1000000) {
      snprintf(why, why_len, "expected an index [N] at character %zu of the key", i + 1);
      return -1;
    }
    i = (size_t)(end - key) + 1;
  } else {
    size_t n = 0;
    while (isalnum((unsigned char)key[i]) || key[i] == '_') {
      if (n + 1 >= sizeof s->name) {
        snprintf(why, why_len, "a key name longer than %zu characters", sizeof s->name - 1);
        return -1;
      }
      s->name[n++] = key[i++];
    }
    s->name[n] = '\0';
    if (n == 0) {
      snprintf(why, why_len, "expected a key name (letters, digits, '_') at "
               "character %zu of the key", i + 1);
      return -1;
    }
  }
  if (key[i] == '.') {
    i++;
    if (key[i] == '\0' || key[i] == '[') {
      snprintf(why, why_len, "expected a key name after '.' at character %zu of the key", i + 1);
      return -1;
    }
  } else if (key[i] != '\0' && key[i] != '[') {
    snprintf(why, why_len, "expected '.', '[' or '=' at character %zu of the key", i + 1);
    return -1;
  }
  *at = i;
  return 0;
}

/* Appends step s to the path text (as the loader prints it). */
static void path_add(char *path, size_t n, const step_t *s)
{
  size_t k = strlen(path);
  if (s->name[0] != '\0')
    snprintf(path + k, n - k, "%s%s", k > 0 ? "." : "", s->name);
  else
    snprintf(path + k, n - k, "[%ld]", s->index);
}

/* Puts value at key inside root (which owns it on success). */
static firas_status_t put(cJSON *root, const char *key, cJSON *value,
                          const char *set, char *err, size_t err_len)
{
  char walked[PATH_LEN] = "", why[160];
  cJSON *node = root;
  size_t at = 0;
  while (1) {
    step_t s;
    if (next_step(key, &at, &s, why, sizeof why) != 0)
      return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len, "%s", why);
    const char *here = walked[0] != '\0' ? walked : "the top level";
    int last = key[at] == '\0';
    cJSON *child;
    if (s.name[0] == '\0') {
      if (!cJSON_IsArray(node))
        return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len,
                        "%s is %s, not an array: no [%ld] in it", here,
                        kind_of(node), s.index);
      int size = cJSON_GetArraySize(node);
      if (s.index >= size)
        return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len,
                        "%s has %d element%s: no [%ld] (an override replaces "
                        "an element, it adds none)", here, size,
                        size == 1 ? "" : "s", s.index);
      if (last)
        return cJSON_ReplaceItemInArray(node, (int)s.index, value)
                   ? FIRAS_OK : FIRAS_ERR_NOMEM;
      child = cJSON_GetArrayItem(node, (int)s.index);
    } else {
      if (!cJSON_IsObject(node))
        return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len,
                        "%s is %s, not an object: no key \"%s\" in it", here,
                        kind_of(node), s.name);
      child = cJSON_GetObjectItemCaseSensitive(node, s.name);
      if (last) {
        cJSON_bool ok = child != NULL
                            ? cJSON_ReplaceItemInObjectCaseSensitive(node, s.name, value)
                            : cJSON_AddItemToObject(node, s.name, value);
        return ok ? FIRAS_OK : FIRAS_ERR_NOMEM;
      }
      if (child == NULL) { /* a missing section: created, the loader judges it */
        child = cJSON_AddObjectToObject(node, s.name);
        if (child == NULL) return FIRAS_ERR_NOMEM;
      }
    }
    path_add(walked, sizeof walked, &s);
    node = child;
  }
}

/* Applies one "KEY=VALUE" to root. */
static firas_status_t apply_one(cJSON *root, const char *set, char *err,
                                size_t err_len)
{
  const char *eq = strchr(set, '=');
  if (eq == NULL)
    return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len,
                    "expected KEY=VALUE (e.g. control.kp=80), got no '='");
  size_t klen = (size_t)(eq - set);
  if (klen == 0 || klen >= PATH_LEN)
    return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len,
                    "expected a KEY of 1 to %d characters before '='", PATH_LEN - 1);
  char key[PATH_LEN];
  memcpy(key, set, klen);
  key[klen] = '\0';
  const char *end = NULL;
  cJSON *value = cJSON_ParseWithOpts(eq + 1, &end, 1);
  if (value == NULL)
    return set_fail(FIRAS_ERR_INVALID_ARG, set, err, err_len,
                    "the VALUE is not JSON (a number, [a, b, c], true, null, "
                    "{...}, or a string in double quotes: name='\"x\"')");
  firas_status_t st = put(root, key, value, set, err, err_len);
  if (st != FIRAS_OK)
    cJSON_Delete(value);
  return st;
}

firas_status_t firas_scenario_override(const char *json,
                                       const char *const *sets, int num_sets,
                                       char **out, char *err, size_t err_len)
{
  if (err != NULL && err_len > 0) err[0] = '\0';
  if (out != NULL) *out = NULL;
  if (json == NULL || out == NULL || num_sets < 0 || (num_sets > 0 && sets == NULL)) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_override: NULL or negative argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  cJSON *root = cJSON_Parse(json);
  if (root == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_override: the scenario is not valid JSON");
    return FIRAS_ERR_SCENARIO;
  }
  firas_status_t st = FIRAS_OK;
  for (int i = 0; i < num_sets && st == FIRAS_OK; i++) {
    if (sets[i] == NULL) {
      st = FIRAS_ERR_INVALID_ARG;
      if (err != NULL && err_len > 0)
        snprintf(err, err_len, "firas_scenario_override: sets[%d] is NULL", i);
    } else {
      st = apply_one(root, sets[i], err, err_len);
    }
  }
  if (st == FIRAS_OK) {
    *out = cJSON_Print(root);
    if (*out == NULL) st = FIRAS_ERR_NOMEM;
  }
  cJSON_Delete(root);
  return st;
}

/* "PATH with --set A --set B" (cut short when long), the loader's source. */
static void source_name(char *dst, size_t n, const char *path,
                        const char *const *sets, int num_sets)
{
  size_t k = (size_t)snprintf(dst, n, "%s with", path);
  for (int i = 0; i < num_sets && k < n; i++) {
    char shown[SET_SHOWN + 4];
    scn_printable(shown, sizeof shown, sets[i], SET_SHOWN);
    k += (size_t)snprintf(dst + k, n - k, " --set %s", shown);
  }
}

firas_status_t firas_scenario_load_set(const char *path,
                                       const char *const *sets, int num_sets,
                                       firas_scenario_t *out, char **effective,
                                       char *err, size_t err_len)
{
  if (effective != NULL) *effective = NULL;
  if (path == NULL || out == NULL || num_sets < 0 || (num_sets > 0 && sets == NULL)) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_load_set: NULL or negative argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  memset(out, 0, sizeof *out);
  char *text = NULL, *merged = NULL;
  size_t len = 0;
  TRY(scn_read_all(path, &text, &len, err, err_len));
  /* A file the loader refuses as it is (syntax, a NUL byte) gets the
   * loader's own line, naming the file, line and column. */
  firas_status_t st;
  cJSON *probe = memchr(text, '\0', len) != NULL ? NULL : cJSON_ParseWithOpts(text, NULL, 1);
  if (probe == NULL) {
    st = firas_scenario_load(path, out, err, err_len);
    if (st == FIRAS_OK) { /* cannot be: the loader parses with cJSON too */
      memset(out, 0, sizeof *out);
      st = FIRAS_ERR_SCENARIO;
    }
    goto done;
  }
  cJSON_Delete(probe);
  st = firas_scenario_override(text, sets, num_sets, &merged, err, err_len);
  if (st != FIRAS_OK) {
    memset(out, 0, sizeof *out);
    goto done;
  }
  char source[FIRAS_ERR_LEN];
  source_name(source, sizeof source, path, sets, num_sets);
  st = firas_scenario_parse(merged, num_sets > 0 ? source : path, out, err, err_len);
  if (st == FIRAS_OK && effective != NULL) {
    *effective = merged;
    merged = NULL;
  }
done:
  free(text);
  free(merged);
  return st;
}
