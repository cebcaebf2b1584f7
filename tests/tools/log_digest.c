/* What a run's log says about its length and its end, from what crossed
 * the bus, as two lines:
 *   "states S end_tick E q Q..."  S distinct ARM_STATEs up to tick E + TAIL,
 *       E the tick the mission ended at (the last MISSION_STATUS's latest
 *       op_end_utime over the plan's dt, -1 if none), Q the joint positions
 *       of the state at tick E + TAIL, bit for bit as %a (none: "q none");
 *   "last_tick T"  the last state's tick (the plant's stop).
 * Two runs compare by their first lines (tests/tools/test_ux_repeat.sh).
 * usage: log_digest SCENARIO RUN.lcmlog TAIL_TICKS */
#include <stdio.h>
#include <stdlib.h>

#include "firas/log.h"
#include "firas/scenario.h"

int main(int argc, char **argv)
{
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  firas_log_t *log = NULL;
  char *rest = NULL;
  long long tail = argc == 4 ? strtoll(argv[3], &rest, 10) : -1;
  if (argc != 4 || *rest != '\0' || tail < 0 ||
      firas_scenario_load(argv[1], &sc, err, sizeof err) != FIRAS_OK ||
      firas_log_load(argv[2], NULL, &log) != FIRAS_OK || log->num_states == 0) {
    fprintf(stderr, "usage: log_digest SCENARIO RUN.lcmlog TAIL_TICKS (a log with states)\n");
    return 2;
  }
  const firas_mission_status_t *m = firas_log_mission(log);
  long long end_utime = -1, end = -1;
  for (int k = 0; m && k < m->num_ops; k++)
    if (m->op_end_utime[k] > end_utime)
      end_utime = m->op_end_utime[k];
  if (end_utime >= 0)
    end = (long long)((double)end_utime * 1e-6 / sc.sim.dt_s + 0.5);
  const long long stop = end >= 0 ? end + tail : -1;
  int distinct = 0;
  const firas_arm_state_t *at_stop = NULL;
  for (int k = 0; k < log->num_states; k++) {
    const firas_arm_state_t *s = &log->states[k];
    if (stop >= 0 && s->tick > stop) continue;
    distinct += !firas_log_state_repeats(log, k);
    if (s->tick == stop) at_stop = s;
  }
  printf("states %d end_tick %lld q", distinct, end);
  if (at_stop == NULL) printf(" none");
  for (int j = 0; at_stop && j < at_stop->num_joints; j++)
    printf(" %a", at_stop->q[j]);
  printf("\nlast_tick %lld\n", (long long)log->states[log->num_states - 1].tick);
  firas_log_destroy(log);
  return 0;
}
