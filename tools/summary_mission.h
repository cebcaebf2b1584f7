/* firas-summary's mission part: what the log's last MISSION_STATUS says
 * (tools/summary_mission.c). Internal to firas-summary. */
#ifndef FIRAS_TOOLS_SUMMARY_MISSION_H
#define FIRAS_TOOLS_SUMMARY_MISSION_H

#include <cJSON.h>

#include "firas/log.h"
#include "firas/scenario.h"

/* Prints the mission's lines (its outcome, then one per op: state, typed
 * reason, actions, replans, sim times) and adds summary.json's "mission"
 * to root. m: the log's last MISSION_STATUS (firas_log_mission), not NULL.
 * Returns 1 if the mission is DONE with as many ops as the plan, else 0. */
int summary_mission(const firas_scenario_t *sc, const firas_mission_status_t *m, cJSON *root);

/* A sim time for people: "1.234 s", or "never" for one not reached
 * (t_s < 0: the metrics' and MISSION_STATUS's -1), into buf. */
const char *summary_time(char *buf, size_t n, double t_s);
/* key: t_s in summary.json, or null for a time not reached (t_s < 0). */
void summary_time_json(cJSON *o, const char *key, double t_s);

#endif
