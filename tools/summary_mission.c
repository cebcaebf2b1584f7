/* firas-summary's mission part (summary_mission.h). */
#include "summary_mission.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "firas/bus.h"

static const char *const kinds[] = {"move", "path", "hold"};

/* "FAILED" -> "failed" into buf. */
static const char *lower(const char *s, char *buf, size_t n)
{
  size_t i = 0;
  for (; s[i] && i + 1 < n; i++)
    buf[i] = (char)tolower((unsigned char)s[i]);
  buf[i] = '\0';
  return buf;
}

static double seconds(int64_t utime) { return utime < 0 ? -1 : (double)utime * 1e-6; }

const char *summary_time(char *buf, size_t n, double t_s)
{
  if (t_s < 0)
    snprintf(buf, n, "never");
  else
    snprintf(buf, n, "%.3f s", t_s);
  return buf;
}

void summary_time_json(cJSON *o, const char *key, double t_s)
{
  if (t_s < 0)
    cJSON_AddNullToObject(o, key);
  else
    cJSON_AddNumberToObject(o, key, t_s);
}

static cJSON *op_json(const firas_scenario_t *sc, const firas_mission_status_t *m, int k)
{
  char b[32];
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "op", k + 1);
  cJSON_AddStringToObject(o, "kind", k < sc->num_ops ? kinds[sc->plan[k].op] : "?");
  cJSON_AddStringToObject(o, "state", lower(firas_mission_op_state_name(m->op_state[k]), b, sizeof b));
  cJSON_AddStringToObject(o, "reason", firas_mission_reason_name(m->op_reason[k]));
  cJSON_AddNumberToObject(o, "actions", m->op_attempts[k]);
  cJSON_AddNumberToObject(o, "replans", m->op_replans[k]);
  summary_time_json(o, "start_s", seconds(m->op_start_utime[k]));
  summary_time_json(o, "end_s", seconds(m->op_end_utime[k]));
  return o;
}

int summary_mission(const firas_scenario_t *sc, const firas_mission_status_t *m, cJSON *root)
{
  char b[32];
  cJSON *mj = cJSON_AddObjectToObject(root, "mission");
  cJSON_AddStringToObject(mj, "outcome", lower(firas_mission_outcome_name(m->outcome), b, sizeof b));
  cJSON_AddStringToObject(mj, "policy", firas_mission_policy_name(m->policy));
  cJSON_AddNumberToObject(mj, "replans", m->replans);
  if (m->failed_op >= 0)
    cJSON_AddNumberToObject(mj, "failed_op", m->failed_op + 1);
  else
    cJSON_AddNullToObject(mj, "failed_op");
  cJSON_AddStringToObject(mj, "detail", m->detail ? m->detail : "");
  cJSON *ops = cJSON_AddArrayToObject(mj, "ops");
  int done = 0;
  for (int k = 0; k < m->num_ops; k++) {
    cJSON_AddItemToArray(ops, op_json(sc, m, k));
    done += m->op_state[k] == FIRAS_MISSION_STATUS_T_OP_DONE;
  }
  if (m->failed_op >= 0 && m->failed_op < m->num_ops)
    printf("mission: %s at op %d/%d (%s): %s, after %d action%s and %d replan%s; policy %s\n",
           firas_mission_outcome_name(m->outcome), m->failed_op + 1, (int)m->num_ops,
           m->failed_op < sc->num_ops ? kinds[sc->plan[m->failed_op].op] : "?",
           firas_mission_reason_name(m->op_reason[m->failed_op]),
           (int)m->op_attempts[m->failed_op], m->op_attempts[m->failed_op] == 1 ? "" : "s",
           (int)m->op_replans[m->failed_op], m->op_replans[m->failed_op] == 1 ? "" : "s",
           firas_mission_policy_name(m->policy));
  else
    printf("mission: %s, %d/%d ops done, %d replan%s\n", firas_mission_outcome_name(m->outcome),
           done, (int)m->num_ops, (int)m->replans, m->replans == 1 ? "" : "s");
  for (int k = 0; k < m->num_ops; k++) {
    char t0[24], t1[24];
    printf("  op %d %s: %s %s, %d action%s, %d replan%s, sim %s .. %s\n", k + 1,
           k < sc->num_ops ? kinds[sc->plan[k].op] : "?",
           firas_mission_op_state_name(m->op_state[k]), firas_mission_reason_name(m->op_reason[k]),
           (int)m->op_attempts[k], m->op_attempts[k] == 1 ? "" : "s", (int)m->op_replans[k],
           m->op_replans[k] == 1 ? "" : "s", summary_time(t0, sizeof t0, seconds(m->op_start_utime[k])),
           summary_time(t1, sizeof t1, seconds(m->op_end_utime[k])));
  }
  return m->outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE && m->num_ops == sc->num_ops &&
         done == sc->num_ops;
}
