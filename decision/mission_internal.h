/* The mission node's state, shared by its files (mission_node.c: the
 * sequence; mission_retry.c: what a failed action leads to;
 * mission_report.c: the lines and MISSION_STATUS; mission_journal.c: the
 * journal). Internal to decision/. */
#ifndef FIRAS_DECISION_MISSION_INTERNAL_H
#define FIRAS_DECISION_MISSION_INTERNAL_H

#include "firas/action.h"
#include "firas/bus.h"
#include "mission_node.h"

#define KINDS_KEPT 16   /* attempt kinds named in a line */
#define HOLDING_KEPT 8  /* holding objects named in a line */
#define DETAIL_LEN 256
#define MISSION_IDS_PER_OP 1000 /* action_id = base + (op + 1) * 1000 + attempt */
/* The bases are multiples of this, above every id of a mission. */
#define MISSION_IDS_PER_RUN ((int64_t)(FIRAS_MAX_PLAN + 1) * MISSION_IDS_PER_OP)
#define MISSION_HOLD_ATTEMPT 999

/* What the latest status of the action in force said (no pointers). */
typedef struct {
  int seen;                 /* a status carried the action_id */
  int fresh;                /* new since the node looked */
  int64_t utime;
  int8_t state, reason;
  char detail[DETAIL_LEN];
  double distance;
  double tool[3];
  int32_t path_index;
  int num_q;
  double q[FIRAS_MAX_JOINTS];
  int32_t num_attempts;
  int8_t kinds[KINDS_KEPT];
  int32_t num_holding;
  int32_t holding[HOLDING_KEPT];
} seen_t;

struct mission_node {
  const firas_scenario_t *sc;
  mission_options_t opt;
  FILE *out, *log;
  int64_t wall_end;
  int op;                   /* current op; sc->num_ops once over */
  int done;
  int holding;              /* the hold policy's HOLD is in force */
  int8_t outcome;           /* mission_status_t OUTCOME_* */
  int8_t abort_reason;      /* WALL_TIMEOUT, STOPPED, LCM_ERROR (0: none) */
  int failed_op;            /* -1: none */
  int replans;
  int64_t latest_utime;     /* the latest sim time of any status, us */
  int64_t id_base;          /* added to every action_id: 0, or the journal's
                               (a resumed mission, mission_journal.c) */
  firas_plan_op_t work;     /* the op as the action in force carries it */
  firas_action_t action;
  firas_action_storage_t storage;
  seen_t s;
  int64_t next_pub, next_status;
  int64_t op_start_ns;      /* wall time of the action's first poll (-1: none yet) */
  int silence_noted;
  int changed;              /* since the last MISSION_STATUS */
  int64_t sequence;
  char detail[DETAIL_LEN];  /* MISSION_STATUS's line */
  /* per op */
  int8_t op_state[FIRAS_MAX_PLAN], op_reason[FIRAS_MAX_PLAN];
  int32_t op_attempts[FIRAS_MAX_PLAN], op_replans[FIRAS_MAX_PLAN];
  int64_t op_start[FIRAS_MAX_PLAN], op_end[FIRAS_MAX_PLAN];
  firas_mission_status_t status; /* its arrays point at the per-op ones */
  /* the binding one level up (mission_node.h) */
  int64_t instance_id;      /* ours, in every ACTION and MISSION_STATUS */
  firas_holder_t strategic; /* the strategic instance whose statuses we take */
  int64_t run_id;           /* the run of its last status (0: none yet) */
  int64_t foreign;          /* statuses dropped: another decision's, strategic's */
  int64_t now_ns;           /* the last poll's wall time */
  int64_t refused_since_ns; /* statuses name another decision since (-1: not) */
  int64_t refused_by;       /* ... that decision */
};
/* Statuses naming another decision as holder, none ours, this long (wall
 * time): the mission ends FAILED NOT_IN_CONTROL. Twice the holder's
 * silence, so that a restarted decision's takeover is not one. */
#define MISSION_REFUSED_NS (2 * FIRAS_HOLDER_SILENT_NS)

int64_t mission_action_id(const mission_node_t *nd, int op, int attempt);
/* The action in force becomes nd->work under id; 0 on success. */
int mission_send(mission_node_t *nd, int64_t id);
/* Op nd->op failed for good: the line, then the mission's policy. */
void mission_fail_op(mission_node_t *nd, int8_t reason, const char *why);
/* The action in force ended LOCKED or FAILED: a retry, or the policy. */
void mission_retry(mission_node_t *nd);

/* mission_report.c. The action's line (outcome NULL: the state and reason
 * of its last status); a failed op's; the mission's. */
void mission_report_action(mission_node_t *nd, const char *outcome);
void mission_report_failure(mission_node_t *nd, int8_t reason, const char *why);
void mission_report_mission(mission_node_t *nd);
void mission_fill_status(mission_node_t *nd);

/* mission_journal.c. Write: the status and the action in force (no-op
 * without a journal; a failure is logged, the mission goes on). Resume:
 * from an existing journal (FIRAS_OK when there is none). */
void mission_journal_write(mission_node_t *nd);
firas_status_t mission_journal_resume(mission_node_t *nd);

#endif
