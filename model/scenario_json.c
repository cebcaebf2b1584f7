/*
 * The scenario loader's JSON-path toolkit (scenario_internal.h): one-line
 * messages "SOURCE: JSON.PATH: expected ..., got ...", paths, and typed
 * getters that check a value and say what was wrong with it.
 */
#include "scenario_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

/* ---- messages ------------------------------------------------------------ */

/* Copies at most `max` characters of s, replacing control characters, so
 * text from the file can never break the one-line message. */
void scn_printable(char *dst, size_t n, const char *s, size_t max)
{
  size_t i = 0;
  for (; s[i] != '\0' && i < max && i + 1 < n; i++) {
    unsigned char ch = (unsigned char)s[i];
    dst[i] = (ch < 0x20 || ch == 0x7f) ? '?' : (char)ch;
  }
  dst[i] = '\0';
  if (s[i] != '\0' && i + 4 < n) strcat(dst, "...");
}

static firas_status_t vreport(const ctx_t *c, const char *where,
                              const char *fmt, va_list ap)
{
  if (c->err == NULL || c->err_len == 0) return FIRAS_ERR_SCENARIO;
  int k = snprintf(c->err, c->err_len, "%s%s", c->source, where);
  if (k >= 0 && (size_t)k < c->err_len)
    vsnprintf(c->err + k, c->err_len - (size_t)k, fmt, ap);
  for (char *p = c->err; *p != '\0'; p++)
    if (*p == '\n' || *p == '\r') *p = ' ';
  return FIRAS_ERR_SCENARIO;
}

/* "SOURCE<where><message>", e.g. where = ":3:14: " for a syntax error. */
firas_status_t scn_fail_at(const ctx_t *c, const char *where,
                           const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  firas_status_t st = vreport(c, where, fmt, ap);
  va_end(ap);
  return st;
}

/* "SOURCE: PATH: <message>"; returns FIRAS_ERR_SCENARIO. */
firas_status_t scn_fail(const ctx_t *c, const char *path, const char *fmt,
                        ...)
{
  char where[PATH_LEN + 4];
  snprintf(where, sizeof where, ": %s: ", path);
  va_list ap;
  va_start(ap, fmt);
  firas_status_t st = vreport(c, where, fmt, ap);
  va_end(ap);
  return st;
}

/* What a JSON value is, for the "got ..." half of a message. */
const char *scn_describe(const cJSON *it, char *buf, size_t n)
{
  if (it == NULL) {
    snprintf(buf, n, "nothing (the key is missing)");
  } else if (cJSON_IsNumber(it)) {
    if (isfinite(it->valuedouble))
      snprintf(buf, n, "%.10g", it->valuedouble);
    else
      snprintf(buf, n, "a number too large for a double (%s)",
               it->valuedouble > 0 ? "inf" : "-inf");
  } else if (cJSON_IsString(it)) {
    char s[48];
    scn_printable(s, sizeof s, it->valuestring, 40);
    snprintf(buf, n, "the string \"%s\"", s);
  } else if (cJSON_IsArray(it)) {
    int len = cJSON_GetArraySize(it);
    snprintf(buf, n, "an array of %d element%s", len, len == 1 ? "" : "s");
  } else if (cJSON_IsObject(it)) {
    snprintf(buf, n, "an object");
  } else if (cJSON_IsBool(it)) {
    snprintf(buf, n, "%s", cJSON_IsTrue(it) ? "true" : "false");
  } else if (cJSON_IsNull(it)) {
    snprintf(buf, n, "null");
  } else {
    snprintf(buf, n, "an invalid value");
  }
  return buf;
}

#define GOT(it) scn_describe((it), got_buf_, sizeof got_buf_)
#define GOT_BUF char got_buf_[96]

/* The bound alone: "> 0", "in (0, 0.01]", or "" when there is none. */
static const char *bound_text(range_t r, char *buf, size_t n)
{
  int has_lo = isfinite(r.lo), has_hi = isfinite(r.hi);
  if (has_lo && has_hi)
    snprintf(buf, n, "in %c%.10g, %.10g%c", r.lo_open ? '(' : '[', r.lo, r.hi,
             r.hi_open ? ')' : ']');
  else if (has_lo)
    snprintf(buf, n, "%s %.10g", r.lo_open ? ">" : ">=", r.lo);
  else if (has_hi)
    snprintf(buf, n, "%s %.10g", r.hi_open ? "<" : "<=", r.hi);
  else
    snprintf(buf, n, "%s", "");
  return buf;
}

/* "a number > 0", "a number in (0, 0.01]", "a finite number" */
const char *scn_range_text(range_t r, char *buf, size_t n)
{
  char b[80];
  bound_text(r, b, sizeof b);
  if (b[0] == '\0')
    snprintf(buf, n, "a finite number");
  else
    snprintf(buf, n, "a number %s", b);
  return buf;
}

/* "an array of 3 finite numbers", "an array of 3 numbers, each >= 0" */
const char *scn_array_text(int count, range_t r, char *buf, size_t n)
{
  char b[80];
  bound_text(r, b, sizeof b);
  const char *s = count == 1 ? "" : "s";
  if (b[0] == '\0')
    snprintf(buf, n, "an array of %d finite number%s", count, s);
  else if (count == 1)
    snprintf(buf, n, "an array of 1 number %s", b);
  else
    snprintf(buf, n, "an array of %d number%s, each %s", count, s, b);
  return buf;
}

static bool in_range(double v, range_t r)
{
  if (!isfinite(v)) return false;
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}

/* ---- paths and members --------------------------------------------------- */

/* Paths are far shorter than PATH_LEN in practice; never cut one silently. */
void scn_mark_truncated(char out[PATH_LEN], int len)
{
  if (len < 0 || len >= PATH_LEN) memcpy(out + PATH_LEN - 4, "...", 4);
}

void scn_path_key(char out[PATH_LEN], const char *parent, const char *key)
{
  char k[64];
  scn_printable(k, sizeof k, key, 48);
  int len = parent[0] == '\0' ? snprintf(out, PATH_LEN, "%s", k)
                              : snprintf(out, PATH_LEN, "%s.%s", parent, k);
  scn_mark_truncated(out, len);
}

void scn_path_index(char out[PATH_LEN], const char *parent, int i)
{
  scn_mark_truncated(out, snprintf(out, PATH_LEN, "%s[%d]", parent, i));
}

bool scn_next(scn_elem_t *it, const cJSON *arr, const char *arr_path)
{
  it->e = it->i < 0 ? (arr != NULL ? arr->child : NULL) : it->e->next;
  it->i++;
  if (it->e == NULL) return false;
  scn_path_index(it->path, arr_path, it->i);
  return true;
}

/*
 * Rejects keys not in `allowed` (NULL-terminated) and repeated keys: a typo
 * must not silently fall back to a default. Keys starting with '_' are
 * comments and skipped.
 */
firas_status_t scn_check_keys(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *const *allowed)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, obj) {
    const char *key = it->string;
    char p[PATH_LEN];
    scn_path_key(p, path, key);
    if (key[0] == '_') continue;
    int known = 0;
    for (const char *const *a = allowed; *a != NULL; a++)
      if (strcmp(*a, key) == 0) known = 1;
    if (!known) {
      char list[256] = "";
      for (const char *const *a = allowed; *a != NULL; a++) {
        if (a != allowed) strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, *a, sizeof list - strlen(list) - 1);
      }
      return scn_fail(c, p, "expected one of the keys %s (or a \"_comment\"), "
                      "got an unknown key", list);
    }
    for (const cJSON *prev = obj->child; prev != it; prev = prev->next)
      if (strcmp(prev->string, key) == 0)
        return scn_fail(c, p, "expected each key once, got a repeated key");
  }
  return FIRAS_OK;
}

/* Finds obj[key] and its path; a missing required key is an error. */
firas_status_t scn_member(const ctx_t *c, const cJSON *obj, const char *path,
                          const char *key, const char *what, int required,
                          const cJSON **item, char item_path[PATH_LEN])
{
  scn_path_key(item_path, path, key);
  *item = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (*item == NULL && required) {
    GOT_BUF;
    return scn_fail(c, item_path, "expected %s, got %s", what, GOT(NULL));
  }
  return FIRAS_OK;
}

/* obj[key] must be an object with only the allowed keys. */
firas_status_t scn_get_object(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key,
                              const char *const *allowed, const cJSON **out,
                              char out_path[PATH_LEN])
{
  TRY(scn_member(c, obj, path, key, "an object", 1, out, out_path));
  if (!cJSON_IsObject(*out)) {
    GOT_BUF;
    return scn_fail(c, out_path, "expected an object, got %s", GOT(*out));
  }
  return scn_check_keys(c, *out, out_path, allowed);
}

firas_status_t scn_get_array(const ctx_t *c, const cJSON *obj,
                             const char *path, const char *key,
                             const char *what, int lo, int hi, int required,
                             const cJSON **arr, char arr_path[PATH_LEN],
                             int *n)
{
  GOT_BUF;
  *n = 0;
  TRY(scn_member(c, obj, path, key, what, required, arr, arr_path));
  if (*arr == NULL) return FIRAS_OK;
  *n = cJSON_IsArray(*arr) ? cJSON_GetArraySize(*arr) : -1;
  if (*n < lo || *n > hi)
    return scn_fail(c, arr_path, "expected %s, got %s", what, GOT(*arr));
  return FIRAS_OK;
}

/* ---- values -------------------------------------------------------------- */

/* `note`, if not NULL, says why the range is what it is. */
firas_status_t scn_to_number(const ctx_t *c, const cJSON *it,
                             const char *path, range_t r, const char *note,
                             double *out)
{
  char want[96];
  GOT_BUF;
  scn_range_text(r, want, sizeof want);
  if (!cJSON_IsNumber(it) || !in_range(it->valuedouble, r))
    return scn_fail(c, path, "expected %s%s%s, got %s", want, note ? " " : "",
                    note ? note : "", GOT(it));
  *out = it->valuedouble;
  return FIRAS_OK;
}

/* obj[key] as a number in r; def == NULL makes the key required. */
firas_status_t scn_get_number(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key, range_t r,
                              const char *note, const double *def,
                              double *out)
{
  char want[96], p[PATH_LEN];
  const cJSON *it;
  TRY(scn_member(c, obj, path, key, scn_range_text(r, want, sizeof want),
                 def == NULL, &it, p));
  if (it == NULL) {
    *out = *def;
    return FIRAS_OK;
  }
  return scn_to_number(c, it, p, r, note, out);
}

/* `it` must be an array of exactly n numbers, each in r. */
firas_status_t scn_to_vector(const ctx_t *c, const cJSON *it,
                             const char *path, int n, range_t r,
                             double *out)
{
  char want[128];
  GOT_BUF;
  if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != n)
    return scn_fail(c, path, "expected %s, got %s",
                    scn_array_text(n, r, want, sizeof want), GOT(it));
  for (scn_elem_t el = SCN_ELEMS; scn_next(&el, it, path);)
    TRY(scn_to_number(c, el.e, el.path, r, NULL, &out[el.i]));
  return FIRAS_OK;
}

firas_status_t scn_get_vector(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key, int n,
                              range_t r, double *out)
{
  char want[128], p[PATH_LEN];
  const cJSON *it;
  TRY(scn_member(c, obj, path, key, scn_array_text(n, r, want, sizeof want), 1,
                 &it, p));
  return scn_to_vector(c, it, p, n, r, out);
}

firas_status_t scn_get_string(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key,
                              const char *what, const cJSON **it,
                              char p[PATH_LEN])
{
  GOT_BUF;
  TRY(scn_member(c, obj, path, key, what, 1, it, p));
  if (!cJSON_IsString(*it))
    return scn_fail(c, p, "expected %s, got %s", what, GOT(*it));
  return FIRAS_OK;
}

/* A name: 1 .. FIRAS_NAME_LEN-1 printable characters. */
firas_status_t scn_get_name(const ctx_t *c, const cJSON *obj,
                            const char *path, const char *key,
                            char out[FIRAS_NAME_LEN])
{
  char what[96], p[PATH_LEN];
  const cJSON *it;
  GOT_BUF;
  snprintf(what, sizeof what, "a name of 1 to %d printable characters",
           FIRAS_NAME_LEN - 1);
  TRY(scn_get_string(c, obj, path, key, what, &it, p));
  size_t len = strlen(it->valuestring);
  int ok = len >= 1 && len < FIRAS_NAME_LEN;
  for (size_t i = 0; ok && i < len; i++)
    if ((unsigned char)it->valuestring[i] < 0x20) ok = 0;
  if (!ok) {
    if (len >= FIRAS_NAME_LEN)
      return scn_fail(c, p, "expected %s, got a string of %zu characters", what,
                      len);
    return scn_fail(c, p, "expected %s, got %s", what, GOT(it));
  }
  memcpy(out, it->valuestring, len + 1);
  return FIRAS_OK;
}


/* obj[key] as one of the strings in `choices` (NULL-terminated); its index
 * in *out. def < 0 makes the key required, else it is the default index. */
firas_status_t scn_get_choice(const ctx_t *c, const cJSON *obj,
                              const char *path, const char *key,
                              const char *const *choices, int def, int *out)
{
  char what[160] = "", p[PATH_LEN];
  const cJSON *it;
  GOT_BUF;
  for (const char *const *ch = choices; *ch != NULL; ch++) {
    size_t len = strlen(what);
    snprintf(what + len, sizeof what - len, "%s\"%s\"",
             ch == choices ? "" : ch[1] == NULL ? " or " : ", ", *ch);
  }
  TRY(scn_member(c, obj, path, key, what, def < 0, &it, p));
  if (it == NULL) {
    *out = def;
    return FIRAS_OK;
  }
  if (cJSON_IsString(it))
    for (int i = 0; choices[i] != NULL; i++)
      if (strcmp(choices[i], it->valuestring) == 0) {
        *out = i;
        return FIRAS_OK;
      }
  return scn_fail(c, p, "expected %s, got %s", what, GOT(it));
}

firas_status_t scn_check_unique_name(const ctx_t *c, const char *first,
                                     size_t stride, int i, const char *noun,
                                     const char *elem_path,
                                     const char *array_path)
{
  const char *name = first + (size_t)i * stride;
  for (int k = 0; k < i; k++)
    if (strcmp(first + (size_t)k * stride, name) == 0) {
      char np[PATH_LEN], shown[FIRAS_NAME_LEN];
      scn_path_key(np, elem_path, "name");
      scn_printable(shown, sizeof shown, name, FIRAS_NAME_LEN);
      return scn_fail(c, np, "expected a unique %s name, got \"%s\" (also "
                      "%s[%d].name)", noun, shown, array_path, k);
    }
  return FIRAS_OK;
}
