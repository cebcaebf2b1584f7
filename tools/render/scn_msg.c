#include "scn_msg.h"

#include <stdlib.h>
#include <string.h>

#include "firas_scenario_t.h"

int rnd_scenario_msg_decode(const void *data, int len, int64_t *utime,
                            char **json)
{
  firas_scenario_t m;
  if (firas_scenario_t_decode(data, 0, len, &m) < 0)
    return -1;
  int ret = -1;
  if (m.json) {
    *json = strdup(m.json);
    *utime = m.utime;
    ret = *json ? 0 : -1;
  }
  firas_scenario_t_decode_cleanup(&m);
  return ret;
}

int rnd_scenario_msg_encode(int64_t utime, const char *name, const char *path,
                            const char *json, void **buf, int *len)
{
  firas_scenario_t m = {.utime = utime, .name = (char *)name,
                        .path = (char *)path, .json = (char *)json};
  int n = firas_scenario_t_encoded_size(&m);
  void *b = malloc((size_t)n);
  if (!b || firas_scenario_t_encode(b, 0, n, &m) != n) {
    free(b);
    return -1;
  }
  *buf = b;
  *len = n;
  return 0;
}
