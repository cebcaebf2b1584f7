/*
 * Decodes a SCENARIO message with lcm-gen's own decoder, for
 * test_plant_bus.c. A separate file because the generated C type
 * firas_scenario_t has the same name as the scenario struct of
 * firas/scenario.h, which test_plant_bus.c needs.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "firas_scenario_t.h"

int plant_msg_decode_scenario(const void *buf, int len, int64_t *utime,
                              char **name, char **path, char **json);

/* 0 and three malloc'ed strings, or -1 if buf is not a firas.scenario_t. */
int plant_msg_decode_scenario(const void *buf, int len, int64_t *utime,
                              char **name, char **path, char **json)
{
  firas_scenario_t m;
  memset(&m, 0, sizeof m);
  if (firas_scenario_t_decode(buf, 0, len, &m) != len)
    return -1;
  *utime = m.utime;
  *name = strdup(m.name);
  *path = strdup(m.path);
  *json = strdup(m.json);
  firas_scenario_t_decode_cleanup(&m);
  return 0;
}
