/*
 * Scenario files: JSON (cJSON) to firas_scenario_t, validating every key.
 * The format is documented in docs/scenarios.md; keep the two in step.
 *
 * This file holds the top level and the entry points; each section has its
 * own file and the JSON-path toolkit they share is scenario_json.c (see
 * scenario_internal.h).
 */
#include "firas/scenario.h"

#include "scenario_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static firas_status_t parse_root(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s)
{
  static const char *const keys[] = {"name", "description", "gravity", "arm",
                                     "initial", "objects", "control", "psps",
                                     "plan", "mission", "sim", "camera", NULL};
  pending_t pend;
  GOT_BUF;
  if (!cJSON_IsObject(root))
    return scn_fail(c, "(top level)", "expected an object, got %s", GOT(root));
  TRY(scn_check_keys(c, root, "", keys));
  TRY(scn_get_name(c, root, "", "name", s->name));
  const cJSON *desc = cJSON_GetObjectItemCaseSensitive(root, "description");
  if (desc != NULL && !cJSON_IsString(desc))
    return scn_fail(c, "description", "expected a string, got %s", GOT(desc));
  TRY(scn_get_vector(c, root, "", "gravity", 3, ANY, s->gravity));
  memset(&pend, 0, sizeof pend);
  TRY(scn_parse_arm(c, root, s, &pend));
  TRY(scn_parse_initial(c, root, s));
  TRY(scn_parse_objects(c, root, s, &pend));
  TRY(scn_parse_control(c, root, s, &pend));
  scn_resolve_object_gains(s, &pend);
  TRY(scn_parse_psps(c, root, s));
  TRY(scn_parse_plan(c, root, s));
  TRY(scn_parse_mission(c, root, &s->mission));
  TRY(scn_parse_camera(c, root, &s->camera));
  TRY(scn_parse_sim(c, root, &s->sim));
  /* last: needs the whole arm, the objects and the PSPs */
  TRY(scn_check_geometry(c, s));
  return scn_check_reach(c, s);
}

/* ---- entry points -------------------------------------------------------- */

/* text[len] must be '\0'. */
static firas_status_t parse_text(const char *text, size_t len,
                                 const char *source, firas_scenario_t *out,
                                 char *err, size_t err_len)
{
  ctx_t c = {source != NULL ? source : "<string>", err, err_len};
  if (err != NULL && err_len > 0) err[0] = '\0';
  memset(out, 0, sizeof *out);

  const char *end = NULL;
  cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, &end, 1);
  if (root == NULL) {
    size_t off = end != NULL && end >= text ? (size_t)(end - text) : len;
    if (off > len) off = len;
    int line = 1, col = 1;
    for (size_t i = 0; i < off; i++) {
      if (text[i] == '\n') {
        line++;
        col = 1;
      } else {
        col++;
      }
    }
    char near[32];
    size_t k = 0;
    while (k < 24 && off + k < len && text[off + k] != '\n') k++;
    char raw[32];
    memcpy(raw, text + off, k);
    raw[k] = '\0';
    scn_printable(near, sizeof near, raw, 24);
    char where[32];
    snprintf(where, sizeof where, ":%d:%d: ", line, col);
    if (off >= len || text[off] == '\0')
      return scn_fail_at(&c, where, "expected valid JSON, got a syntax error "
                         "(unexpected end of input)");
    return scn_fail_at(&c, where, "expected valid JSON, got a syntax error "
                       "near '%s'", near);
  }
  firas_status_t st = parse_root(&c, root, out);
  cJSON_Delete(root);
  if (st != FIRAS_OK) memset(out, 0, sizeof *out);
  return st;
}

firas_status_t firas_scenario_parse(const char *json, const char *source,
                                    firas_scenario_t *out, char *err,
                                    size_t err_len)
{
  if (json == NULL || out == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_parse: NULL argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  return parse_text(json, strlen(json), source, out, err, err_len);
}

/* Reads a whole file into a '\0'-terminated buffer. */
firas_status_t scn_read_all(const char *path, char **text, size_t *len,
                               char *err, size_t err_len)
{
  /* O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused
   * below like every file that is not regular. */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  struct stat sb;
  const char *why = NULL;
  if (fd < 0 || fstat(fd, &sb) != 0)
    why = strerror(errno);
  else if (!S_ISREG(sb.st_mode))
    why = "not a regular file";
  else if (sb.st_size > FIRAS_SCENARIO_MAX_BYTES)
    why = "larger than a scenario may be (FIRAS_SCENARIO_MAX_BYTES, 4 MiB)";
  FILE *f = why == NULL ? fdopen(fd, "rb") : NULL;
  if (f == NULL) {
    if (why == NULL)
      why = strerror(errno);
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "%s: cannot open: %s", path, why);
    if (fd >= 0)
      close(fd);
    return FIRAS_ERR_IO;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  firas_status_t st = buf != NULL ? FIRAS_OK : FIRAS_ERR_NOMEM;
  while (st == FIRAS_OK) {
    if (n > FIRAS_SCENARIO_MAX_BYTES) { /* it grew while being read */
      if (err != NULL && err_len > 0)
        snprintf(err, err_len, "%s: cannot read: larger than 4 MiB", path);
      st = FIRAS_ERR_IO;
      break;
    }
    if (n + 1 >= cap) {
      char *bigger = realloc(buf, cap * 2);
      if (bigger == NULL) {
        st = FIRAS_ERR_NOMEM;
        break;
      }
      buf = bigger;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0) {
      if (ferror(f)) {
        if (err != NULL && err_len > 0)
          snprintf(err, err_len, "%s: cannot read: %s", path, strerror(errno));
        st = FIRAS_ERR_IO;
      }
      break;
    }
  }
  fclose(f);
  if (st == FIRAS_ERR_NOMEM && err != NULL && err_len > 0)
    snprintf(err, err_len, "%s: cannot read: out of memory", path);
  if (st != FIRAS_OK) {
    free(buf);
    return st;
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return FIRAS_OK;
}

firas_status_t firas_scenario_load(const char *path, firas_scenario_t *out,
                                   char *err, size_t err_len)
{
  if (path == NULL || out == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_load: NULL argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  memset(out, 0, sizeof *out);
  char *text = NULL;
  size_t len = 0;
  TRY(scn_read_all(path, &text, &len, err, err_len));
  firas_status_t st;
  const char *nul = memchr(text, '\0', len);
  if (nul != NULL) {
    ctx_t c = {path, err, err_len};
    st = scn_fail_at(&c, "", ": expected a text file, got a NUL byte at offset "
                     "%zu", (size_t)(nul - text));
  } else {
    st = parse_text(text, len, path, out, err, err_len);
  }
  free(text);
  return st;
}
