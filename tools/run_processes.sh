# The processes of a run, and the order they start and stop in: the one
# table that ./firas run, tools/bench.sh and the tests that run processes
# by hand (tests/run/kill_execution.sh, tests/execution/execution_closed_loop.sh) use.
# Sourced by bash (needs 4.3+: associative arrays).
#
# The caller sets, before run_start_all / run_start:
#   RUN_BIN           folder of the binaries (required)
#   RUN_SCENARIO      scenario file (every level reads it)
#   RUN_PREFIX        channel prefix ("" for none)
#   RUN_LOG           the log file the logger writes
#   RUN_LCM_URL       the logger's --lcm-url (empty: LCM_DEFAULT_URL or LCM's default)
#   RUN_PLANT_MODE    "--lockstep", or "" for real time (execution gets it
#                     too: in lockstep a state waits for a task's set-up)
#   RUN_LEVELS_LOCKSTEP  1 (with RUN_PLANT_MODE --lockstep): every level in
#                     lockstep too (execution --upper-lockstep, strategic and
#                     decision --lockstep: docs/lockstep.md), for runs with
#                     all of them; empty: the upper levels on wall time.
#                     The plant's --silence-limit is then 60 s, not 5: a
#                     replan holds every level for its wall time (no_path's
#                     failing search took 7.2 s on a loaded machine)
#   RUN_WATCHDOG_MS   the plant's --watchdog-ms (empty: the scenario's)
#   RUN_END_AFTER     the plant's --end-after S (empty: none): it exits S s
#                     of sim time after the mission's end, so a run's length
#                     does not hang on when the caller stops it
#   RUN_RT_ARGS       plant's and execution's --rt-priority / --cpu (empty:
#                     their defaults; the plant uses them in real time only)
#   RUN_WALL_TIMEOUT  the mission's --wall-timeout (firas-decision), s
#   RUN_JOURNAL       firas-decision's --journal (empty: none): a restarted
#                     decision resumes the mission from it
#   RUN_STRATEGIC_ARGS  firas-strategic's own flags (--no-unlock, --full-field)
#   RUN_EXECUTION_ARGS  firas-execution's own flags (--ignore-world, --world-ahead S)
#   RUN_DECISION_ARGS   firas-decision's own flags (--no-replan)
#   RUN_KEY           a key file: plant, execution, strategic and decision
#                     get --key FILE (the authenticated mode, docs/security.md)
#   RUN_ERR_DIR       each process's stderr goes to RUN_ERR_DIR/NAME.txt
#                     (empty: /dev/null)
#   RUN_SETSID        1: each process in a session of its own (setsid), so
#                     that a Ctrl-C on the terminal reaches only the caller,
#                     which then stops them in order (./firas run)
#
# Each process dies with the shell that started it ($FIRAS_LAUNCHER_PID:
# SIGTERM when that shell exits, even SIGKILLed; firas_proc_signals), so
# call run_start from the shell that lives as long as the run, not from a
# $(...) or a background subshell that exits first.

# Start: in `start` order; after a process with a `pause`, wait until it
# has written its first line to its stderr file (the logger's "recording"
# comes once it has subscribed: no traffic may come before that), up to 20
# s or its exit; `pause` s instead when its stderr goes nowhere (no
# RUN_ERR_DIR). A fixed 0.3 s was too short on a loaded machine. Stop: in `stop` order,
# with `signal`, waiting up to `grace` s before SIGKILL, after `settle` s of
# quiet: the plant first (no state after it), then who answers it, then the
# watchers; the recorder last, once the bus is quiet, with time to write out
# its queue. stdout "err": the process's stdout goes with its stderr (the
# mission's lines, shown at the end of a run), "-": the caller's.
#
# name      binary          start pause stop signal grace settle stdout arguments
RUN_PROCESSES=(
  'logger    firas-logger    1     0.3   6    INT    60    0.2    -      --force ${RUN_LCM_URL:+--lcm-url="$RUN_LCM_URL"} "$RUN_LOG"'
  'progress  firas-progress  2     0     5    TERM   5     0      -      --prefix "${RUN_PREFIX-}"'
  'plant     firas-plant     3     0     1    TERM   5     0      -      --scenario "$RUN_SCENARIO" ${RUN_PLANT_MODE-} --prefix "${RUN_PREFIX-}" ${RUN_WATCHDOG_MS:+--watchdog-ms "$RUN_WATCHDOG_MS"} ${RUN_END_AFTER:+--end-after "$RUN_END_AFTER"} ${RUN_LEVELS_LOCKSTEP:+--silence-limit 60} ${RUN_RT_ARGS-} ${RUN_KEY:+--key "$RUN_KEY"}'
  'execution firas-execution 4     0     2    TERM   5     0      -      --scenario "$RUN_SCENARIO" ${RUN_PLANT_MODE-} ${RUN_LEVELS_LOCKSTEP:+--upper-lockstep} --prefix "${RUN_PREFIX-}" ${RUN_RT_ARGS-} ${RUN_EXECUTION_ARGS-} ${RUN_KEY:+--key "$RUN_KEY"}'
  'strategic firas-strategic 5     0     3    TERM   5     0      -      --scenario "$RUN_SCENARIO" --prefix "${RUN_PREFIX-}" ${RUN_LEVELS_LOCKSTEP:+--lockstep} ${RUN_STRATEGIC_ARGS-} ${RUN_KEY:+--key "$RUN_KEY"}'
  'decision  firas-decision  6     0     4    TERM   5     0      err    --scenario "$RUN_SCENARIO" --prefix "${RUN_PREFIX-}" --wall-timeout "$RUN_WALL_TIMEOUT" ${RUN_JOURNAL:+--journal "$RUN_JOURNAL"} ${RUN_LEVELS_LOCKSTEP:+--lockstep} ${RUN_DECISION_ARGS-} ${RUN_KEY:+--key "$RUN_KEY"}'
)

declare -gA RUN_PID=()    # name -> pid of the running process ("" once stopped)
declare -gA RUN_STATUS=() # name -> its exit status, once stopped or waited for

# The table by column, read once: RUN_COL_<column>[name].
declare -gA RUN_COL_bin=() RUN_COL_start=() RUN_COL_pause=() RUN_COL_stop=() \
  RUN_COL_signal=() RUN_COL_grace=() RUN_COL_settle=() RUN_COL_stdout=() RUN_COL_args=()
run_read_table() {
  local row name bin start pause stop signal grace settle stdout args
  for row in "${RUN_PROCESSES[@]}"; do
    read -r name bin start pause stop signal grace settle stdout args <<<"$row"
    RUN_COL_bin[$name]=$bin RUN_COL_start[$name]=$start RUN_COL_pause[$name]=$pause
    RUN_COL_stop[$name]=$stop RUN_COL_signal[$name]=$signal RUN_COL_grace[$name]=$grace
    RUN_COL_settle[$name]=$settle RUN_COL_stdout[$name]=$stdout RUN_COL_args[$name]=$args
  done
}
run_read_table
# The names in start and in stop order.
mapfile -t RUN_START_ORDER < <(for n in "${!RUN_COL_start[@]}"; do echo "${RUN_COL_start[$n]} $n"; done |
  sort -n | cut -d' ' -f2)
mapfile -t RUN_STOP_ORDER < <(for n in "${!RUN_COL_stop[@]}"; do echo "${RUN_COL_stop[$n]} $n"; done |
  sort -n | cut -d' ' -f2)

# run_start NAME [ERR_FILE]: starts NAME in the background with its table
# arguments (stderr to ERR_FILE, default from RUN_ERR_DIR); replaces a
# stopped process of that name (a restart).
run_start() {
  local name=$1 err argv
  [ -n "${RUN_COL_bin[$name]:-}" ] || { echo "run_processes: no process '$name'" >&2; return 2; }
  err=${2:-${RUN_ERR_DIR:+$RUN_ERR_DIR/$name.txt}}
  err=${err:-/dev/null}
  eval "argv=(${RUN_COL_args[$name]})"
  local run=("$RUN_BIN/${RUN_COL_bin[$name]}" "${argv[@]}")
  [ "${RUN_SETSID:-0}" != 1 ] || run=(setsid "${run[@]}")
  # The process dies with this shell (firas_proc_signals: PR_SET_PDEATHSIG),
  # even in a session of its own: a SIGKILLed launcher leaves nothing behind.
  # $BASHPID here, before the fork: the shell that is the process's parent.
  local launcher=$BASHPID
  if [ "${RUN_COL_stdout[$name]}" = err ]; then
    FIRAS_LAUNCHER_PID=$launcher "${run[@]}" >"$err" 2>&1 &
  else
    FIRAS_LAUNCHER_PID=$launcher "${run[@]}" 2>"$err" &
  fi
  RUN_PID[$name]=$!
}

# run_wait_ready NAME: waits for NAME's first line on its stderr file (see
# the table's `pause`).
run_wait_ready() {
  local name=$1 err=${RUN_ERR_DIR:+$RUN_ERR_DIR/$1.txt} i
  if [ -z "$err" ]; then
    sleep "${RUN_COL_pause[$name]}"
    return
  fi
  for ((i = 0; i < 1000; i++)); do
    [ ! -s "$err" ] || return 0
    run_alive "${RUN_PID[$name]}" || return 0
    sleep 0.02
  done
}

# run_start_all NAME...: starts those processes in the table's start order.
run_start_all() {
  local name want
  for name in "${RUN_START_ORDER[@]}"; do
    for want in "$@"; do
      [ "$want" = "$name" ] || continue
      run_start "$name" || return
      [ "${RUN_COL_pause[$name]}" = 0 ] || run_wait_ready "$name"
    done
  done
}

run_pid() { echo "${RUN_PID[$1]:-}"; }

# run_wait NAME: waits for NAME to exit by itself; returns its exit status.
run_wait() {
  local pid=${RUN_PID[$1]:-} st=0
  [ -n "$pid" ] || return "${RUN_STATUS[$1]:-0}"
  wait "$pid" || st=$?
  RUN_PID[$1]="" RUN_STATUS[$1]=$st
  return "$st"
}

run_alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }

# run_stop NAME: its signal, up to its grace for it to exit, then SIGKILL;
# its exit status in RUN_STATUS[NAME].
run_stop() {
  local name=$1 pid sig grace i
  pid=${RUN_PID[$name]:-}
  [ -n "$pid" ] || return 0
  sig=${RUN_COL_signal[$name]} grace=${RUN_COL_grace[$name]}
  kill -"$sig" "$pid" 2>/dev/null || true
  for ((i = 0; i < 20 * grace; i++)); do
    run_alive "$pid" || break
    sleep 0.05
  done
  if run_alive "$pid"; then
    echo "firas: $name (pid $pid) did not stop on SIG$sig; killed" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
  local st=0
  wait "$pid" 2>/dev/null || st=$?
  RUN_PID[$name]="" RUN_STATUS[$name]=$st
  return 0
}

# run_stop_all: every started process, in the table's stop order.
run_stop_all() {
  local name
  for name in "${RUN_STOP_ORDER[@]}"; do
    [ -n "${RUN_PID[$name]:-}" ] || continue
    [ "${RUN_COL_settle[$name]}" = 0 ] || sleep "${RUN_COL_settle[$name]}"
    run_stop "$name"
  done
}

# run_kill_all: the safety net, whatever happened: no process left behind.
run_kill_all() {
  local name
  for name in "${!RUN_PID[@]}"; do
    [ -z "${RUN_PID[$name]}" ] || kill -KILL "${RUN_PID[$name]}" 2>/dev/null || true
  done
}
