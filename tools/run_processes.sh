# The processes of a run, and the order they start and stop in: the one
# table that ./firas run, tools/bench.sh and the tests that run processes
# by hand (tests/kill_execution.sh, tests/execution_closed_loop.sh) use.
# Sourced by bash (needs 4.3+: associative arrays).
#
# The caller sets, before run_start_all / run_start:
#   RUN_BIN           folder of the binaries (required)
#   RUN_SCENARIO      scenario file (plant, execution, plan)
#   RUN_PREFIX        channel prefix ("" for none)
#   RUN_LOG           the log file the logger writes
#   RUN_LCM_URL       the logger's --lcm-url (empty: LCM_DEFAULT_URL or LCM's default)
#   RUN_PLANT_MODE    "--lockstep", or "" for real time
#   RUN_WATCHDOG_MS   the plant's --watchdog-ms (empty: the scenario's)
#   RUN_WALL_TIMEOUT  the plan's --wall-timeout, s
#   RUN_ERR_DIR       each process's stderr goes to RUN_ERR_DIR/NAME.txt
#                     (empty: /dev/null)
#   RUN_SETSID        1: each process in a session of its own (setsid), so
#                     that a Ctrl-C on the terminal reaches only the caller,
#                     which then stops them in order (./firas run)

# Start: in `start` order, waiting `pause` s after one (the logger subscribes
# at start: give it that moment before any traffic). Stop: in `stop` order,
# with `signal`, waiting up to `grace` s before SIGKILL, after `settle` s of
# quiet: the plant first (no state after it), then who answers it, then the
# watchers; the recorder last, once the bus is quiet, with time to write out
# its queue. stdout "err": the process's stdout goes with its stderr (the
# plan's lines, shown at the end of a run), "-": the caller's.
#
# name      binary          start pause stop signal grace settle stdout arguments
RUN_PROCESSES=(
  'logger    firas-logger    1     0.3   5    INT    60    0.2    -      --force ${RUN_LCM_URL:+--lcm-url="$RUN_LCM_URL"} "$RUN_LOG"'
  'progress  firas-progress  2     0     4    TERM   5     0      -      --prefix "${RUN_PREFIX-}"'
  'plant     firas-plant     3     0     1    TERM   5     0      -      --scenario "$RUN_SCENARIO" ${RUN_PLANT_MODE-} --prefix "${RUN_PREFIX-}" ${RUN_WATCHDOG_MS:+--watchdog-ms "$RUN_WATCHDOG_MS"}'
  'execution firas-execution 4     0     2    TERM   5     0      -      --scenario "$RUN_SCENARIO" --prefix "${RUN_PREFIX-}"'
  'plan      firas-plan      5     0     3    TERM   5     0      err    --scenario "$RUN_SCENARIO" --prefix "${RUN_PREFIX-}" --wall-timeout "$RUN_WALL_TIMEOUT"'
)

declare -gA RUN_PID=()    # name -> pid of the running process ("" once stopped)
declare -gA RUN_STATUS=() # name -> its exit status, once stopped or waited for

# run_field NAME COLUMN: one column of NAME's row (columns as in the header).
run_field() {
  local row name bin start pause stop signal grace settle out args
  for row in "${RUN_PROCESSES[@]}"; do
    read -r name bin start pause stop signal grace settle out args <<<"$row"
    [ "$name" = "$1" ] && { echo "${!2}"; return 0; }
  done
  echo "run_processes: no process '$1'" >&2
  return 1
}

# run_names COLUMN: the names in the order of COLUMN (start or stop).
run_names() {
  local row
  for row in "${RUN_PROCESSES[@]}"; do
    read -r name bin start pause stop _ <<<"$row"
    echo "${!1} $name"
  done | sort -n | cut -d' ' -f2
}

# run_start NAME [ERR_FILE]: starts NAME in the background with its table
# arguments (stderr to ERR_FILE, default from RUN_ERR_DIR); replaces a
# stopped process of that name (a restart).
run_start() {
  local name=$1 bin args out err argv
  bin=$(run_field "$name" bin) || return 2
  args=$(run_field "$name" args) out=$(run_field "$name" out)
  err=${2:-${RUN_ERR_DIR:+$RUN_ERR_DIR/$name.txt}}
  err=${err:-/dev/null}
  eval "argv=($args)"
  local run=("$RUN_BIN/$bin" "${argv[@]}")
  [ "${RUN_SETSID:-0}" != 1 ] || run=(setsid "${run[@]}")
  if [ "$out" = err ]; then
    "${run[@]}" >"$err" 2>&1 &
  else
    "${run[@]}" 2>"$err" &
  fi
  RUN_PID[$name]=$!
}

# run_start_all NAME...: starts those processes in the table's start order.
run_start_all() {
  local name want pause
  for name in $(run_names start); do
    for want in "$@"; do
      [ "$want" = "$name" ] || continue
      run_start "$name" || return
      pause=$(run_field "$name" pause)
      [ "$pause" = 0 ] || sleep "$pause"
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
  sig=$(run_field "$name" signal) grace=$(run_field "$name" grace)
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
  local name settle
  for name in $(run_names stop); do
    [ -n "${RUN_PID[$name]:-}" ] || continue
    settle=$(run_field "$name" settle)
    [ "$settle" = 0 ] || sleep "$settle"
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
