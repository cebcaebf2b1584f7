/* libFuzzer harness of the scenario loader (model/scenario.c), built with
 * clang -fsanitize=fuzzer,address,undefined together with the whole of
 * model/ (its C and C++ sources, so that the URDF import and the mesh
 * capsules are fuzzed too). Each input is a scenario's text:
 * firas_scenario_parse must accept it or refuse it with a one-line error;
 * a crash, an overrun, undefined behaviour, a leak, an error that is not
 * one line, or a refusal without an error is a finding.
 *
 * The loader reads files a scenario names (arm.urdf, its package paths,
 * the URDF's meshes), and a fuzzed text may name any path: the harness
 * parses as if the file were FIRAS_FUZZ_SCRATCH/fuzz.json (a scratch
 * folder run_fuzz.sh fills with copies of the URDFs and meshes the seeds
 * name), works in that folder, sets FIRAS_PACKAGE_PATH to it, and skips
 * (without parsing) every input holding a JSON string that could lead
 * out of it: one starting with '/' or '~', or holding "..". So a fuzzed
 * scenario reads only the scratch folder's copies. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cJSON.h>

#include "firas/scenario.h"

#define MAX_INPUT (1 << 20) /* well over every seed; the loader's own limit is a file's */

static char g_source[4096];
static char g_text[MAX_INPUT + 1];
static firas_scenario_t g_sc; /* large: not on the stack */

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc, (void)argv;
  const char *dir = getenv("FIRAS_FUZZ_SCRATCH");
  if (!dir || dir[0] != '/' || chdir(dir) != 0) {
    fprintf(stderr, "fuzz_scenario: FIRAS_FUZZ_SCRATCH must name a scratch folder "
                    "(an absolute path; tests/fuzz/run_fuzz.sh makes it)\n");
    exit(2);
  }
  snprintf(g_source, sizeof g_source, "%s/fuzz.json", dir);
  setenv("FIRAS_PACKAGE_PATH", dir, 1);
  return 0;
}

/* 1 if a string of the tree could name a path out of the scratch folder. */
static int leads_out(const cJSON *j)
{
  for (; j; j = j->next) {
    const char *s = j->valuestring;
    if (cJSON_IsString(j) && s && (s[0] == '/' || s[0] == '~' || strstr(s, "..")))
      return 1;
    if (j->string && (j->string[0] == '/' || strstr(j->string, "..")))
      return 1;
    if (leads_out(j->child))
      return 1;
  }
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > MAX_INPUT)
    return 0;
  memcpy(g_text, data, size);
  g_text[size] = '\0';
  /* The loader's parser, on the same text (it stops at a NUL likewise). */
  cJSON *root = cJSON_ParseWithLengthOpts(g_text, strlen(g_text) + 1, NULL, 1);
  int out = root && leads_out(root);
  cJSON_Delete(root);
  if (out)
    return 0;
  char err[FIRAS_ERR_LEN];
  err[0] = '\0';
  firas_status_t st = firas_scenario_parse(g_text, g_source, &g_sc, err, sizeof err);
  if (st != FIRAS_OK && (err[0] == '\0' || strchr(err, '\n'))) {
    fprintf(stderr, "fuzz_scenario: refused (status %d) without a one-line error: '%s'\n",
            (int)st, err);
    abort();
  }
  return 0;
}
