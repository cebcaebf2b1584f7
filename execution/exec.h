/*
 * The execution process's logic without the bus: message checks, the task,
 * the status state machine. main.c only moves bytes; the tests drive this
 * directly. Internal to execution/ and its tests.
 */
#ifndef FIRAS_EXECUTION_EXEC_H
#define FIRAS_EXECUTION_EXEC_H

#include <stdint.h>
#include <stdio.h>

#include "firas/bus.h"
#include "firas/control.h"
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas_arm_command_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

/* An arm_state_t in fixed storage, decoded by the bus library's
 * firas_arm_state_decode_fixed() (lcm-gen's decode mallocs). The plant's
 * ground truth in it is not used by the law, only validated (finite,
 * num_contacts >= 0). */
typedef firas_arm_state_fixed_t exec_arm_state_t;

/*
 * Status states, from each answered ARM_STATE (sim time = state utime):
 *   IDLE     no task yet (ARM_STATE is not answered at all).
 *   NOT_IN_CONTROL  the state's holder_id is another controller's: the
 *            plant drops our commands (arm_state_t.lcm). Commands still
 *            go out, so that the arm is taken over once its holder has
 *            been silent for the watchdog time and the arm braked.
 *   FAULT    the state's faults has any bit but FAULT_WAITING and
 *            FAULT_FOREIGN set (WAITING only says the lockstep plant waits
 *            for our first command, FOREIGN that another's were dropped).
 *   REACHED  distance <= tolerance and speed <= rest_speed; with hysteresis,
 *            it is left only when distance > 1.5 tolerance or speed > 1.5
 *            rest_speed, so noise at the boundary does not flood the bus.
 *   STALLED  not REACHED and the tool speed stayed < rest_speed for
 *            stall_time_s. The stall clock restarts whenever speed >=
 *            rest_speed, on leaving REACHED and during FAULT, and starts
 *            EXEC_STALL_GRACE_S after the task did (an arm at rest needs a
 *            moment to get going). Speed >= rest_speed again: MOVING.
 *   MOVING   otherwise. A new task starts in MOVING.
 */

/* Grace period after a task starts before a slow arm can count as stalled:
 * the attraction has to set an arm at rest moving first. */
#define EXEC_STALL_GRACE_S 0.2
/* Hysteresis: REACHED holds until distance > EXEC_REACHED_EXIT *
 * tolerance or speed > EXEC_REACHED_EXIT * rest_speed. */
#define EXEC_REACHED_EXIT 1.5

/* The plant we follow is gone when it has published no state for
 * FIRAS_PLANT_GONE_NS (bus.h, wall time): a state of another run id is
 * then a restarted plant, followed at once from its tick; before, it is
 * dropped and counted (a replayed or foreign plant's). */
#define EXEC_PLANT_GONE_S (FIRAS_PLANT_GONE_NS * 1e-9)

typedef struct exec_node exec_node_t;

/* model is borrowed (outlives the node). NULL log: silent. */
firas_status_t exec_node_create(const firas_model_t *model,
                                const firas_control_options_t *copt,
                                int status_every, FILE *log,
                                exec_node_t **out);
void exec_node_destroy(exec_node_t *node);

/* What a message asks the caller to publish. */
enum { EXEC_SEND_COMMAND = 1, EXEC_SEND_STATUS = 2 };

/*
 * An EXEC_TASK arrived (decoded; `task` may be freed after the call: its
 * arrays are copied). Validates every field: the header with
 * firas_task_check_header(), the field of forces with firas_task_to_field()
 * (lcmtypes/include/firas/task.h: the message's structure, num_joints == n
 * and every rho_q > 0, the joint posture, then firas_field_check()), and
 * an attitude against the arm (firas_attitude_check(), model.h: a task
 * whose attitude this arm cannot hold is dropped with its reason). The
 * attitude is judged at the q of the last ARM_STATE when the task is
 * admitted (the configuration it will start from, a set-up earlier); a
 * task admitted before any state is judged at the first state that would
 * start it and dropped there if refused. The field (objects built
 * by firas_object_init, PSPs, barriers) is handed to the control law at
 * once; the task itself becomes current at the next state (no tick runs in
 * between, so both change together).
 * The three steps below on the caller's thread, in one call (slow: f0 per
 * primitive); never with a preparation of exec_task_prepare() in flight.
 * Returns what became of it.
 */
typedef enum {
  EXEC_TASK_ACCEPTED = 0, /* the new current task (from the next state on) */
  EXEC_TASK_REPEAT,       /* the current task_id again: a no-op */
  EXEC_TASK_DROPPED,      /* invalid or older than the current: counted, logged */
  EXEC_TASK_PREPARE,      /* exec_task_admit: to be prepared (exec_task_prepare) */
  EXEC_TASK_NONE          /* exec_task_collect: no preparation has finished */
} exec_task_result_t;
exec_task_result_t exec_on_task(exec_node_t *node, const firas_exec_task_t *task);

/*
 * The same set-up off the tick, in three steps (execution/task_worker.c
 * runs step 2 on a thread of its own):
 * 1. exec_task_admit (the bus's thread, cheap; the thread of exec_on_state
 *    too, since it reads the last state's q): the task_id against the
 *    highest admitted (REPEAT, or DROPPED when older), the header
 *    (firas_task_check_header; DROPPED) and the attitude at the last
 *    state's q (firas_attitude_check, ~15 us; DROPPED). EXEC_TASK_PREPARE:
 *    hand `task` to step 2. Drops are counted and logged here.
 * 2. exec_task_prepare (one preparer thread, slow): converts the field
 *    (firas_task_to_field, which judges the posture too), copies the
 *    attitude and posture into the control law's task, and has the law
 *    build the field (firas_control_prepare_field), while exec_on_state runs on the other
 *    thread. Returns 1 when done (the result, good or bad, waits for step
 *    3), 0 when the previous result has not been collected yet (nothing
 *    done: call again later). `task` is borrowed for the call.
 * 3. exec_task_collect (the thread of exec_on_state, before it): never
 *    blocks, never allocates. A finished preparation becomes the pending
 *    task, its field current in the control law at the same moment
 *    (firas_control_swap_field), so the task and its field start together
 *    at the next exec_on_state: EXEC_TASK_ACCEPTED; a failed one is counted
 *    and logged: EXEC_TASK_DROPPED; EXEC_TASK_NONE: nothing finished.
 */
exec_task_result_t exec_task_admit(exec_node_t *node, const firas_exec_task_t *task);
/*
 * The binding one level up, first in exec_task_admit (exec_task_t.lcm): a
 * task of another run_id than the plant followed (0: the sender knows none
 * yet, taken) is dropped; then only the strategic instance holding
 * execution is taken (firas_holder_take, bus.h): the first valid one, and
 * another only once the holder sent no EXEC_TASK for FIRAS_HOLDER_SILENT_NS
 * of wall time (strategic republishes every 250 ms); its task ids start
 * over. Both drops count in EXEC_STATUS foreign_messages (not in
 * messages_dropped), logged; task_holder_id names the holder, so that a
 * refused strategic knows it. exec_set_holder_silence: that silence, ns
 * (tests).
 */
void exec_set_holder_silence(exec_node_t *node, int64_t silent_ns);
int exec_task_prepare(exec_node_t *node, const firas_exec_task_t *task);
exec_task_result_t exec_task_collect(exec_node_t *node);
/* The task that becomes current at the next state (after an ACCEPTED), or
 * the current one; its arrays are NULL. NULL before the first. */
const firas_exec_task_t *exec_node_task(const exec_node_t *node);

/* One line describing a task (header, field counts, attitude, posture),
 * what firas-execution logs when a task starts. */
void exec_describe_task(const firas_exec_task_t *task, char *buf, size_t len);

/* An EXEC_TASK that could not be decoded. Counted and logged. */
void exec_on_bad_message(exec_node_t *node, const char *channel,
                         const char *why);

/*
 * An ARM_STATE arrived (rc: firas_arm_state_decode_fixed()'s status; a
 * failed decode is counted and logged, FIRAS_ERR_SIZE with num_joints out
 * of 0..FIRAS_MAX_JOINTS as a wrong size, any other as undecodable).
 * A state answered already (same tick, same q: the lockstep plant offers
 * it again while its command is late or lost) is answered with the same
 * command, the control law not stepped again and nothing else changed.
 * Returns a mask of EXEC_SEND_*: the command and status to publish are in
 * exec_node_command() / exec_node_status(). Never allocates.
 */
int exec_on_state(exec_node_t *node, firas_status_t rc,
                  const exec_arm_state_t *st);

const firas_arm_command_t *exec_node_command(const exec_node_t *node);
const firas_exec_status_t *exec_node_status(const exec_node_t *node);
/* This controller's instance id (firas_random_id at creation, never 0): in
 * every ARM_COMMAND, with the run id of the state it answers. */
int64_t exec_node_instance_id(const exec_node_t *node);
/*
 * The status's field figures cover every tick since the previous status:
 * clearance[i] / closest_psp[i] the smallest clearance of object i of the
 * task and its PSP, penetration and speed_bounded whether it happened in
 * any of them, min_limit_margin the smallest joint-limit margin (1e9 =
 * FIRAS_CONTROL_FAR when no tick ran). num_objects is the current task's.
 */

/*
 * The evolving world. A WORLD (decoded without allocating: rc is
 * firas_world_decode_fixed's status) is checked (present 0/1, finite
 * displacements and velocities, version >= 1, tick not older than the last
 * WORLD's; else counted, logged, 0) and kept (1). From then on every
 * ARM_STATE first places the current field's objects where it says
 * (firas_control_follow_world, by each object's object_id): its
 * observation extrapolated with the velocity to the state's utime, by at
 * most EXEC_WORLD_AHEAD_MAX_S (the latency left is then the extrapolation's
 * error, not the message's age). EXEC_STATUS carries the WORLD version and
 * observation tick the field of its tick used. Never allocates.
 */
#define EXEC_WORLD_AHEAD_MAX_S 0.05
int exec_on_world(exec_node_t *node, firas_status_t rc, const firas_poses_msg_t *world);
/* Lockstep (the plant waits for execution, not for decision's WORLD;
 * docs/lockstep.md): the state of tick t is answered with exactly the
 * WORLD of tick t (D = 0: the plant publishes OBJECTS t, observed every
 * tick in lockstep when the world evolves, before state t). exec_world_behind:
 * 1 when WORLD is followed and the WORLD held is not yet of `tick` (none,
 * or older), so that the caller waits for it (main.c asks only when the
 * scenario has an object that evolves); 0 when WORLD is ignored. */
int exec_world_behind(const exec_node_t *node, int64_t tick);
/* The wait itself, on the thread of exec_on_state (main.c only moves the
 * bytes). exec_hold: a state (rc: its decode status) with WORLD behind is
 * held (copied; 1); while one is held every state is (the plant offering
 * it again: 1, ignored); else 0: answer it now. exec_release: the held
 * state to answer now (rc its status) once WORLD of its tick came (call it
 * after exec_on_world), else NULL: no wall-clock cap (a silent decision
 * stalls sim time; the plant's --silence-limit ends the run).
 * exec_held_tick: the held state's tick, -1 if none. Never allocate. */
int exec_hold(exec_node_t *node, firas_status_t rc, const exec_arm_state_t *st);
const exec_arm_state_t *exec_release(exec_node_t *node, firas_status_t *rc);
int64_t exec_held_tick(const exec_node_t *node);
/* follow 0: WORLD is ignored (the field stays at the task's geometry: a
 * test's negative control); ahead_max_s <= 0: no extrapolation. */
void exec_set_world_options(exec_node_t *node, int follow, double ahead_max_s);

/* Lockstep through the levels (docs/lockstep.md). exec_set_sync(on): the
 * status of every tick that is a multiple of the status period is a sync
 * status (EXEC_STATUS.sync = 1, sent whatever the task), which strategic
 * answers; exec_sync_every: that period in ticks (0: off);
 * exec_is_sync_tick: 1 if `tick` is a sync tick. Never allocate. */
void exec_set_sync(exec_node_t *node, int on);
int exec_sync_every(const exec_node_t *node);
int exec_is_sync_tick(const exec_node_t *node, int64_t tick);

/* Last control info (valid once a command was sent). */
const firas_control_info_t *exec_node_info(const exec_node_t *node);


#endif
