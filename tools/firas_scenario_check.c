/*
 * firas-scenario-check FILE...: validates scenario files the way every
 * firas process loads them, one line per file.
 */
#include <stdio.h>
#include <string.h>

#include "firas/scenario.h"

static void usage(FILE *f)
{
  fprintf(f,
          "usage: firas-scenario-check FILE...\n"
          "Loads and validates each scenario file (docs/scenarios.md).\n"
          "Prints \"FILE: ok (N joints, M ops)\" on stdout for a valid file and\n"
          "one error line \"FILE: JSON.PATH: expected ...\" on stderr otherwise.\n"
          "Exit status: 0 if every file is valid, 2 otherwise or on bad usage.\n");
}

int main(int argc, char **argv)
{
  int first = 1;
  if (argc > 1 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
    usage(stdout);
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--") == 0) {
    first = 2;
  } else if (argc > 1 && argv[1][0] == '-' && argv[1][1] != '\0') {
    fprintf(stderr, "firas-scenario-check: unknown option '%s' (try --help)\n",
            argv[1]);
    return 2;
  }
  if (first >= argc) {
    usage(stderr);
    return 2;
  }
  int bad = 0;
  static firas_scenario_t sc; /* large: keep it off the stack */
  for (int i = first; i < argc; i++) {
    char err[FIRAS_ERR_LEN];
    if (firas_scenario_load(argv[i], &sc, err, sizeof err) == FIRAS_OK) {
      printf("%s: ok (%d joint%s, %d op%s)\n", argv[i], sc.num_joints,
             sc.num_joints == 1 ? "" : "s", sc.num_ops,
             sc.num_ops == 1 ? "" : "s");
    } else {
      fprintf(stderr, "%s\n", err);
      bad = 1;
    }
  }
  return bad ? 2 : 0;
}
