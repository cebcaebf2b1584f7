#include "model_fixtures.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *shipped[] = {"theta4", "rotheta2", "ram"};

void fixture_chain_json(int n, char *buf, size_t len)
{
  size_t off = 0;
#define OUT(...) off += (size_t)snprintf(buf + off, off < len ? len - off : 0, __VA_ARGS__)
  OUT("{\"name\": \"chain%d\", \"gravity\": [0, 0, -9.81], \"arm\": {"
      "\"base\": {\"xyz\": [0.1, -0.2, 0.3], \"rpy\": [0.1, 0.2, 0.3]}, \"joints\": [",
      n);
  static const char *axes[] = {"[0,0,1]", "[0,1,0]", "[1,0,0]", "[0.6,0,0.8]"};
  for (int i = 0; i < n; i++) {
    int prismatic = i % 3 == 2;
    OUT("%s{\"name\": \"j%d\", \"type\": \"%s\", "
        "\"origin\": {\"xyz\": [0.01, 0.02, %.3f], \"rpy\": [%.2f, %.2f, %.2f]}, "
        "\"axis\": %s, \"limits\": {\"lower\": %s, \"upper\": %s, \"effort\": 100, "
        "\"velocity\": 3}, \"link\": {\"mass\": %.2f, \"com\": [0.01, -0.01, 0.08], ",
        i ? "," : "", i, prismatic ? "prismatic" : "revolute", i ? 0.16 : 0.0,
        0.1 * (i % 4), -0.2 * (i % 3), 0.3 * (i % 2), axes[i % 4],
        prismatic ? "-0.25" : "-2.5", prismatic ? "0.3" : "2.5", 2.0 - 0.1 * i);
    if (i % 2)
      OUT("\"inertia\": [0.02, 0.025, 0.012, 0.002, -0.001, 0.0015], ");
    OUT("\"shape\": {\"tip\": [0, 0, 0.16], \"radius\": 0.03}}}");
  }
  OUT("], \"tool\": [0, 0.05, 0.1]}, \"initial\": {\"q\": [");
  for (int i = 0; i < n; i++)
    OUT("%s0.1", i ? ", " : "");
  OUT("]}, \"control\": {\"kp\": 50, \"xi1\": 1, \"xi2\": 20}, "
      "\"plan\": [{\"op\": \"move\", \"goal\": [0.8, -0.9, 0.9], \"tolerance\": 0.005, "
      "\"timeout\": 8}], \"sim\": {\"dt\": 0.001}}");
#undef OUT
}

firas_status_t fixture_scenario(int which, firas_scenario_t *out, char *err,
                                size_t err_len)
{
  if (which < 3) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.json", FIRAS_SCENARIO_DIR, shipped[which]);
    return firas_scenario_load(path, out, err, err_len);
  }
  char json[16384];
  fixture_chain_json(12, json, sizeof json);
  return firas_scenario_parse(json, "chain12", out, err, err_len);
}
