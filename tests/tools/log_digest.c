/* What a run's log says about its length and its end, from what crossed
 * the bus: one line "states S last_tick T end_tick E q Q..." (S distinct
 * ARM_STATEs, T the last one's tick, E the tick the mission ended at: the
 * last MISSION_STATUS's latest op_end_utime over the plan's dt, -1 if none;
 * Q the last state's joint positions, bit for bit as %a), so that two runs
 * compare as text (tests/tools/test_ux_repeat.sh).
 * usage: log_digest SCENARIO RUN.lcmlog */
#include <stdio.h>

#include "firas/log.h"
#include "firas/scenario.h"

int main(int argc, char **argv)
{
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  firas_log_t *log = NULL;
  if (argc != 3 || firas_scenario_load(argv[1], &sc, err, sizeof err) != FIRAS_OK ||
      firas_log_load(argv[2], NULL, &log) != FIRAS_OK || log->num_states == 0) {
    fprintf(stderr, "usage: log_digest SCENARIO RUN.lcmlog (a log with states)\n");
    return 2;
  }
  int distinct = 0;
  for (int k = 0; k < log->num_states; k++)
    distinct += !firas_log_state_repeats(log, k);
  const firas_mission_status_t *m = firas_log_mission(log);
  long long end_utime = -1, end = -1;
  for (int k = 0; m && k < m->num_ops; k++)
    if (m->op_end_utime[k] > end_utime)
      end_utime = m->op_end_utime[k];
  if (end_utime >= 0)
    end = (long long)((double)end_utime * 1e-6 / sc.sim.dt_s + 0.5);
  const firas_arm_state_t *s = &log->states[log->num_states - 1];
  printf("states %d last_tick %lld end_tick %lld q", distinct, (long long)s->tick, end);
  for (int j = 0; j < s->num_joints; j++)
    printf(" %a", s->q[j]);
  printf("\n");
  firas_log_destroy(log);
  return 0;
}
