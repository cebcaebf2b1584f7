/* Judges the binding tests (tests/run/bind.sh) from what crossed the bus,
 * the raw events of lcm-logger's file (no firas_log filtering). The live
 * run is the plant of the log's first ARM_STATE.
 *   bind_judge same REF LOG     LOG's live q at every tick is REF's, bit for
 *                               bit; an intruder's 40 N.m commands crossed
 *                               the bus and the plant counted them foreign
 *   bind_judge refused LOG      two controllers commanded the live run; one
 *                               held the arm all along; the other said
 *                               NOT_IN_CONTROL; the plant counted it foreign
 *   bind_judge keyed REF LOG    (--key runs) LOG's live q is REF's; forged
 *                               40 N.m commands (no MAC, a wrong key, the
 *                               holder's ids copied) and another keyed run's
 *                               states and commands crossed the bus; the
 *                               plant counted the forged ones dropped, the
 *                               replayed ones foreign; one holder all along
 *   bind_judge replay REF LOG   another run's states and commands crossed
 *                               the bus; the live controller never answered
 *                               them; the live q is REF's; counted foreign;
 *                               and the upper levels: another run's
 *                               MISSION_STATUS DONE crossed the bus, yet the
 *                               live mission's last status (its run id) has
 *                               REF's ops (states; ends within 0.1 s), the plant
 *                               stopped no earlier than that end plus
 *                               END_AFTER_S, execution and strategic counted
 *                               foreign messages
 *   bind_judge strategic LOG    two strategic instances sent EXEC_TASK; one
 *                               held execution all along (task_holder_id);
 *                               the other's ACTION_STATUS said NOT_IN_CONTROL
 *   bind_judge decision LOG     two decision instances sent ACTION; one held
 *                               strategic all along (action_holder_id); the
 *                               other's MISSION_STATUS said NOT_IN_CONTROL;
 *                               the holder's mission DONE
 *   bind_judge takeover LOG     execution's task_holder_id changed once, to
 *                               the instance of a second strategic's tasks;
 *                               the mission DONE
 * Exit 0 if all holds, 1 (one line per failure) if not, 2 on bad usage. */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/guard.h"

#define MAX_TICKS 200000

typedef struct {
  int64_t run_id, holder, last_foreign, last_dropped;
  int holders_seen;         /* changes of a non-zero holder */
  int64_t last_tick;
  double (*q)[FIRAS_MAX_JOINTS];
  unsigned char *have;
  int nj;
  long other_states;        /* of another run id */
  long cmds_other_run, cmds_other_run_by_holder, cmds_40, cmds_not_holder;
  int64_t instances[2];
  long not_in_control;
  /* the upper levels (the live run's) */
  int64_t task_senders[2], action_senders[2], task_holder, action_holder;
  int task_holders_seen, action_holders_seen;
  long other_run_done, exec_foreign, strat_foreign;
  long strat_not_in_control, decision_not_in_control;
  int have_mission;
  firas_mission_status_t mission; /* the live run's last, of the first decision */
  int64_t mission_instance;
} run_t;

static void note_instance(int64_t *seen, int64_t id)
{
  for (int k = 0; k < 2; k++) {
    if (seen[k] == id)
      return;
    if (seen[k] == 0) {
      seen[k] = id;
      return;
    }
  }
}

static void note_holder(int64_t *holder, int *changes, int64_t id)
{
  if (id != 0 && id != *holder) {
    (*changes)++;
    *holder = id;
  }
}

static int failures;
#define CHECK(c, ...) \
  do { if (!(c)) { failures++; printf("bind_judge: " __VA_ARGS__); printf("\n"); } } while (0)

static void on_state(run_t *r, const firas_arm_state_fixed_t *s)
{
  if (r->run_id == 0)
    r->run_id = s->run_id;
  if (s->run_id != r->run_id) {
    r->other_states++;
    return;
  }
  if (s->holder_id != 0 && s->holder_id != r->holder) {
    r->holders_seen++;
    r->holder = s->holder_id;
  }
  r->last_foreign = s->foreign_commands;
  r->last_dropped = s->commands_dropped;
  r->last_tick = s->tick;
  r->nj = s->num_joints;
  if (s->tick >= 0 && s->tick < MAX_TICKS) {
    memcpy(r->q[s->tick], s->q, sizeof(double) * (size_t)s->num_joints);
    r->have[s->tick] = 1;
  }
}

static void on_command(run_t *r, const firas_arm_command_fixed_t *c)
{
  if (c->run_id != r->run_id) {
    r->cmds_other_run++;
    r->cmds_other_run_by_holder += c->instance_id == r->holder && r->holder != 0;
    return;
  }
  r->cmds_40 += c->num_joints > 0 && c->tau[0] == 40.0;
  r->cmds_not_holder += r->holder != 0 && c->instance_id != r->holder;
  note_instance(r->instances, c->instance_id);
}

/* The upper levels' messages (lcm-gen decoded, guarded). */
static void on_upper(run_t *r, const lcm_eventlog_event_t *ev)
{
  const char *ch = ev->channel;
  if (!strcmp(ch, FIRAS_CH_EXEC_TASK)) {
    firas_exec_task_t t;
    if (firas_exec_task_decode_guarded(ev->data, ev->datalen, &t, NULL, 0) != FIRAS_OK)
      return;
    if (t.run_id == r->run_id || t.run_id == 0)
      note_instance(r->task_senders, t.instance_id);
    firas_exec_task_t_decode_cleanup(&t);
  } else if (!strcmp(ch, FIRAS_CH_EXEC_STATUS)) {
    firas_exec_status_t st;
    if (firas_exec_status_decode_guarded(ev->data, ev->datalen, &st, NULL, 0) != FIRAS_OK)
      return;
    r->not_in_control += st.state == FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL;
    if (st.run_id == r->run_id && st.state != FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL) {
      note_holder(&r->task_holder, &r->task_holders_seen, st.task_holder_id);
      r->exec_foreign = st.foreign_messages > r->exec_foreign ? st.foreign_messages : r->exec_foreign;
    }
    firas_exec_status_t_decode_cleanup(&st);
  } else if (!strcmp(ch, FIRAS_CH_ACTION)) {
    firas_action_t a;
    if (firas_action_decode_guarded(ev->data, ev->datalen, &a, NULL, 0) != FIRAS_OK)
      return;
    if (a.run_id == r->run_id || a.run_id == 0)
      note_instance(r->action_senders, a.instance_id);
    firas_action_t_decode_cleanup(&a);
  } else if (!strcmp(ch, FIRAS_CH_ACTION_STATUS)) {
    firas_action_status_t a;
    if (firas_action_status_decode_guarded(ev->data, ev->datalen, &a, NULL, 0) != FIRAS_OK)
      return;
    if (a.run_id == r->run_id) {
      if (a.reason == FIRAS_ACTION_STATUS_T_REASON_NOT_IN_CONTROL)
        r->strat_not_in_control++;
      else
        note_holder(&r->action_holder, &r->action_holders_seen, a.action_holder_id);
      r->strat_foreign = a.foreign_messages > r->strat_foreign ? a.foreign_messages : r->strat_foreign;
    }
    firas_action_status_t_decode_cleanup(&a);
  } else if (!strcmp(ch, FIRAS_CH_MISSION_STATUS)) {
    firas_mission_status_t m;
    if (firas_mission_status_decode_guarded(ev->data, ev->datalen, &m, NULL, 0) != FIRAS_OK)
      return;
    /* of the live run, or of no run (a decision never addressed); the
     * run's decision is the first to name the live run (a replayed one's
     * first seconds name none) */
    const int ours = m.run_id == r->run_id || m.run_id == 0;
    r->other_run_done += !ours && m.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE;
    if (r->run_id != 0 && m.run_id == r->run_id && r->mission_instance == 0)
      r->mission_instance = m.instance_id;
    if (ours && m.instance_id != r->mission_instance) {
      r->decision_not_in_control +=
          m.num_ops > 0 && m.op_reason[0] == FIRAS_MISSION_STATUS_T_REASON_NOT_IN_CONTROL;
    } else if (ours) {
      if (r->have_mission)
        firas_mission_status_t_decode_cleanup(&r->mission);
      r->mission = m;
      r->have_mission = 1;
      return; /* kept */
    }
    firas_mission_status_t_decode_cleanup(&m);
  }
}

static void load(const char *path, run_t *r)
{
  memset(r, 0, sizeof *r);
  r->q = calloc(MAX_TICKS, sizeof *r->q);
  r->have = calloc(MAX_TICKS, 1);
  lcm_eventlog_t *el = lcm_eventlog_create(path, "r");
  if (!r->q || !r->have || !el) {
    fprintf(stderr, "bind_judge: %s: cannot read\n", path);
    exit(2);
  }
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(el)) != NULL) {
    firas_arm_state_fixed_t s;
    firas_arm_command_fixed_t c;
    if (!strcmp(ev->channel, FIRAS_CH_ARM_STATE) &&
        firas_arm_state_decode_fixed(ev->data, ev->datalen, &s) == FIRAS_OK)
      on_state(r, &s);
    else if (!strcmp(ev->channel, FIRAS_CH_ARM_COMMAND) &&
             firas_arm_command_decode_fixed(ev->data, ev->datalen, &c) == FIRAS_OK)
      on_command(r, &c);
    else if (r->run_id != 0)
      on_upper(r, ev);
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(el);
  printf("%s: run %llx to tick %lld, holder %llx (%d), %lld foreign, %lld dropped, "
         "%ld other-run states, "
         "%ld other-run commands, %ld 40 N.m commands, %ld NOT_IN_CONTROL\n", path,
         (unsigned long long)r->run_id, (long long)r->last_tick, (unsigned long long)r->holder,
         r->holders_seen, (long long)r->last_foreign, (long long)r->last_dropped,
         r->other_states, r->cmds_other_run,
         r->cmds_40, r->not_in_control);
  printf("%s: task holder %llx (%d), action holder %llx (%d), %ld other-run DONE, foreign "
         "%ld (execution) %ld (strategic), NOT_IN_CONTROL %ld (strategic) %ld (decision), "
         "mission outcome %d\n", path, (unsigned long long)r->task_holder, r->task_holders_seen,
         (unsigned long long)r->action_holder, r->action_holders_seen, r->other_run_done,
         r->exec_foreign, r->strat_foreign, r->strat_not_in_control,
         r->decision_not_in_control, r->have_mission ? r->mission.outcome : -1);
}

/* The live missions of a and b ended alike: every op's state, and its end
 * within OP_END_SLACK_US of sim time (the arm's ticks are lockstep's, the
 * upper levels read the bus on the wall clock: their judgement may fall a
 * few statuses apart). */
#define OP_END_SLACK_US 100000
static void same_ops(const run_t *a, const run_t *b)
{
  CHECK(a->have_mission && b->have_mission, "no MISSION_STATUS of the live run");
  if (!a->have_mission || !b->have_mission)
    return;
  CHECK(b->mission.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE, "the live mission is not DONE");
  CHECK(a->mission.num_ops == b->mission.num_ops, "%d ops, the reference %d",
        b->mission.num_ops, a->mission.num_ops);
  for (int k = 0; k < a->mission.num_ops && k < b->mission.num_ops; k++)
    CHECK(a->mission.op_state[k] == b->mission.op_state[k] &&
              llabs(a->mission.op_end_utime[k] - b->mission.op_end_utime[k]) <= OP_END_SLACK_US,
          "op %d: state %d end %lld us, the reference's %d %lld", k, b->mission.op_state[k],
          (long long)b->mission.op_end_utime[k], a->mission.op_state[k],
          (long long)a->mission.op_end_utime[k]);
}

/* The plant stopped no earlier than the live mission's end + end_after_s. */
static void stopped_after_the_end(const run_t *r, double end_after_s, double dt_s)
{
  if (!r->have_mission)
    return;
  int64_t end = -1;
  for (int k = 0; k < r->mission.num_ops; k++)
    end = r->mission.op_end_utime[k] > end ? r->mission.op_end_utime[k] : end;
  const int64_t stop = (int64_t)((double)end * 1e-6 / dt_s + end_after_s / dt_s) - 1;
  CHECK(end > 0 && r->last_tick >= stop, "the plant stopped at tick %lld, before the live "
        "mission's end (%lld us) + %g s", (long long)r->last_tick, (long long)end, end_after_s);
}

/* The live q of b is a's, bit for bit, at every tick up to the end of the
 * shorter run (a run's last ticks follow when the mission's end was heard:
 * load, not control), and each has every one of those ticks. */
static void same_q(const run_t *a, const run_t *b)
{
  const int64_t end = a->last_tick < b->last_tick ? a->last_tick : b->last_tick;
  CHECK(end > 0, "no common tick");
  long compared = 0;
  for (int64_t t = 0; t <= end && t < MAX_TICKS; t++) {
    if (!a->have[t] || !b->have[t]) {
      CHECK(0, "tick %lld missing from %s", (long long)t, a->have[t] ? "the run" : "the reference");
      return;
    }
    compared++;
    if (memcmp(a->q[t], b->q[t], sizeof(double) * (size_t)a->nj)) {
      CHECK(0, "tick %lld: q differs from the reference's (q1 %.17g vs %.17g)", (long long)t,
            b->q[t][0], a->q[t][0]);
      return;
    }
  }
  printf("bind_judge: q identical at %ld ticks (to tick %lld)\n", compared, (long long)end);
}

int main(int argc, char **argv)
{
  static run_t ref, run;
  if (argc == 4 && !strcmp(argv[1], "same")) {
    load(argv[2], &ref);
    load(argv[3], &run);
    same_q(&ref, &run);
    CHECK(run.cmds_40 > 0, "no intruder's command crossed the bus");
    CHECK(run.last_foreign > 0, "the plant counted no foreign command");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
  } else if (argc == 3 && !strcmp(argv[1], "refused")) {
    load(argv[2], &run);
    CHECK(run.instances[1] != 0, "only one controller commanded the run");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
    CHECK(run.cmds_not_holder > 0, "no command of another controller than the holder");
    CHECK(run.not_in_control > 0, "no EXEC_STATUS said NOT_IN_CONTROL");
    CHECK(run.last_foreign > 0, "the plant counted no foreign command");
  } else if (argc == 4 && !strcmp(argv[1], "keyed")) {
    load(argv[2], &ref);
    load(argv[3], &run);
    same_q(&ref, &run);
    CHECK(run.cmds_40 > 0, "no forged command crossed the bus");
    CHECK(run.last_dropped >= run.cmds_40 / 2,
          "the plant counted %lld commands dropped of %ld forged", (long long)run.last_dropped,
          run.cmds_40);
    CHECK(run.other_states > 0, "no replayed state crossed the bus");
    CHECK(run.cmds_other_run > 0, "no replayed command crossed the bus");
    CHECK(run.last_foreign > 0, "the plant counted no replayed command foreign");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
  } else if ((argc == 4 || argc == 6) && !strcmp(argv[1], "replay")) {
    load(argv[2], &ref);
    load(argv[3], &run);
    same_q(&ref, &run);
    CHECK(run.other_states > 0, "no replayed state crossed the bus");
    CHECK(run.cmds_other_run > 0, "no replayed command crossed the bus");
    CHECK(run.cmds_other_run_by_holder == 0,
          "the live controller answered %ld replayed states", run.cmds_other_run_by_holder);
    CHECK(run.last_foreign > 0, "the plant counted no foreign command");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
    if (argc == 6) { /* the whole log replayed: the upper levels too */
      same_ops(&ref, &run);
      stopped_after_the_end(&run, atof(argv[4]), atof(argv[5]));
      CHECK(run.other_run_done > 0, "no replayed MISSION_STATUS DONE crossed the bus");
      CHECK(run.exec_foreign > 0, "execution counted no foreign message");
      CHECK(run.strat_foreign > 0, "strategic counted no foreign message");
      CHECK(run.task_holders_seen == 1 && run.action_holders_seen == 1,
            "execution's holder changed %d times, strategic's %d", run.task_holders_seen,
            run.action_holders_seen);
    }
  } else if (argc == 3 && !strcmp(argv[1], "strategic")) {
    load(argv[2], &run);
    CHECK(run.task_senders[1] != 0, "only one strategic sent EXEC_TASK");
    CHECK(run.task_holders_seen == 1, "execution's holder changed %d times",
          run.task_holders_seen);
    CHECK(run.strat_not_in_control > 0, "no ACTION_STATUS said NOT_IN_CONTROL");
    CHECK(run.exec_foreign > 0, "execution counted no foreign EXEC_TASK");
    CHECK(run.have_mission && run.mission.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE,
          "the mission is not DONE");
  } else if (argc == 3 && !strcmp(argv[1], "decision")) {
    load(argv[2], &run);
    CHECK(run.action_senders[1] != 0, "only one decision sent ACTION");
    CHECK(run.action_holders_seen == 1, "strategic's holder changed %d times",
          run.action_holders_seen);
    CHECK(run.decision_not_in_control > 0, "no second decision's MISSION_STATUS said "
          "NOT_IN_CONTROL");
    CHECK(run.strat_foreign > 0, "strategic counted no foreign ACTION");
    CHECK(run.have_mission && run.mission.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE,
          "the mission is not DONE");
  } else if (argc == 3 && !strcmp(argv[1], "takeover")) {
    load(argv[2], &run);
    CHECK(run.task_senders[1] != 0, "only one strategic instance sent EXEC_TASK");
    CHECK(run.task_holders_seen == 2, "execution's holder changed %d times, not once after "
          "the first", run.task_holders_seen);
    CHECK(run.task_holder == run.task_senders[1], "execution's last holder %llx is not the "
          "restarted strategic %llx", (unsigned long long)run.task_holder,
          (unsigned long long)run.task_senders[1]);
    CHECK(run.have_mission && run.mission.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE,
          "the mission is not DONE");
  } else {
    fprintf(stderr, "usage: bind_judge same REF LOG | refused LOG | keyed REF LOG | replay REF LOG "
            "[END_AFTER_S DT_S] | strategic LOG | decision LOG | takeover LOG\n");
    return 2;
  }
  return failures ? 1 : 0;
}
