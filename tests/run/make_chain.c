/* Writes the generated n-joint chain scenario (tests/model/model_fixtures.c) to a
 * file, so that the end-to-end tests run a 12-joint arm as well.
 * usage: make_chain N FILE */
#include <stdio.h>
#include <stdlib.h>

#include "model_fixtures.h"

int main(int argc, char **argv)
{
  if (argc != 3 || atoi(argv[1]) < 1 || atoi(argv[1]) > FIRAS_MAX_JOINTS) {
    fprintf(stderr, "usage: make_chain N FILE (1 <= N <= %d)\n", FIRAS_MAX_JOINTS);
    return 2;
  }
  static char json[32768];
  fixture_chain_json(atoi(argv[1]), json, sizeof json);
  FILE *f = fopen(argv[2], "w");
  if (!f || fputs(json, f) < 0 || fclose(f) != 0) {
    fprintf(stderr, "make_chain: cannot write %s\n", argv[2]);
    return 2;
  }
  return 0;
}
