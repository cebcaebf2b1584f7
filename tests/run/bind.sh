#!/usr/bin/env bash
# One controller holds the arm (issue 10), judged from what crossed the bus
# (tests/run/bind_judge.c on lcm-logger's files). Lockstep runs of SCENARIO:
#   intruder  a run alone, then one with tests/bin/intruder answering every
#             ARM_STATE (40 N.m on joint 1, the right tick and run id, its
#             own instance id): the same q at every tick, foreign counted
#   second    a second firas-execution started mid-run: refused
#             (NOT_IN_CONTROL), foreign counted, the goal reached by the first
#   keyed     (--key) a keyed run alone, then one with three intruders: the
#             holder's ids copied with no MAC, the same with a wrong key, and
#             an old keyed run's ARM_STATE and ARM_COMMAND replayed at 4x:
#             the same q at every tick, the forged commands counted dropped,
#             the replayed ones foreign, the summary says done
#   replay    an old (real-time) run's whole log (ARM_STATE, ARM_COMMAND and
#   replay1   the upper levels' EXEC_TASK/EXEC_STATUS/ACTION/ACTION_STATUS/
#             MISSION_STATUS, its REACHED and DONE included) replayed at 4x
#             (replay) or 1x (replay1) onto a live run (lcm-logplayer): the
#             same q at every tick as the run alone, the live controller
#             never answers the old run, the old commands dropped and
#             counted; the live mission's ops and end are the run alone's,
#             the plant stopped no earlier than that end (the replayed DONE
#             ended and credited nothing), the levels counted foreign
#             messages, the summary says done
#   strategic a second firas-strategic started mid-run (a mission with a
#             hold, long enough to refuse it): execution keeps the first's
#             tasks, the second's ACTION_STATUS says NOT_IN_CONTROL
#   decision  a second firas-decision started mid-run (the same): strategic
#             keeps the first's actions, the second's MISSION_STATUS says
#             NOT_IN_CONTROL
# Run inside tools/netns.sh.
# usage: bind.sh BUILD SCENARIO intruder|second|replay|replay1|strategic|decision|keyed
set -euo pipefail
build=$1 scenario=$2 mode=$3
source "$(dirname "$0")/../../tools/run_processes.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-bind.XXXXXX")
extra=
cleanup() {
  # shellcheck disable=SC2086
  [ -n "$extra" ] && kill $extra 2>/dev/null || true
  run_kill_all; wait 2>/dev/null || true; [ -n "${BIND_KEEP:-}" ] || rm -rf "$out"
}
trap cleanup EXIT
# A lockstep run is the same run at every tick unless its plant brakes: a
# watchdog no loaded machine reaches, so that any difference is the
# intruder's (the lockstep brake itself is plant.watchdog_lockstep's).
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_PLANT_MODE=--lockstep RUN_PREFIX=
RUN_WATCHDOG_MS=5000 RUN_END_AFTER=0.5 RUN_WALL_TIMEOUT=60

# run NAME [hook]: one run to the mission's end, the hook (a function) run
# once the processes started; its log in $out/NAME.lcmlog.
run() {
  local name=$1 hook=${2:-}
  RUN_LOG=$out/$name.lcmlog RUN_ERR_DIR=$out/$name
  mkdir -p "$RUN_ERR_DIR"
  run_start_all logger plant execution strategic decision
  [ -z "$hook" ] || "$hook"
  local status=0 k limit=$((2 * ${RUN_END_AFTER%.*} + 30))
  run_wait decision || status=$?
  # the plant ends END_AFTER s of sim time after the mission's end it took:
  # still running well after that, it never took it (a line, not a hang)
  for k in $(seq $((20 * limit))); do
    run_alive "$(run_pid plant)" || break
    sleep 0.05
  done
  if run_alive "$(run_pid plant)"; then
    echo "$name: the plant took no end of the mission ($limit s after" \
      "the decision exited); its log ends:"; tail -n 4 "$RUN_ERR_DIR/plant.txt"; exit 1
  fi
  run_wait plant || true
  # shellcheck disable=SC2086 # extra: the pids of the hook's programs
  [ -n "$extra" ] && { kill -TERM $extra 2>/dev/null || true; wait $extra || true; extra=; }
  run_stop_all
  if [ "$status" != 0 ]; then
    echo "$name: mission failed ($status)"; tail -n 5 "$RUN_ERR_DIR"/*.txt; exit 1
  fi
  "$build/bin/firas-summary" --scenario "$RUN_SCENARIO" --log "$out/$name.lcmlog" \
    --json "$out/$name.json" >"$out/$name.summary" ||
    { echo "$name: the summary says the run failed"; cat "$out/$name.summary"; exit 1; }
  tail -n 1 "$out/$name.summary"
}

# await_line NAME PATTERN WHAT: until process NAME's log has a line with
# PATTERN (30 s at most: then WHAT, the log's end, and the test fails).
await_line() {
  local k
  for k in $(seq 600); do
    grep -q "$2" "$RUN_ERR_DIR/$1.txt" 2>/dev/null && return 0
    sleep 0.05
  done
  echo "$3; its log ends:"; tail -n 3 "$RUN_ERR_DIR/$1.txt"; exit 1
}
# Until the plant granted the arm to the run's execution: the first valid
# command wins it while the plant waits, so an intruder there before the
# controller would hold it (only a key tells them apart).
granted() { await_line plant "the arm is granted" "the plant never granted the arm"; }
# Until strategic took the live decision's first ACTION: a decision's first
# ACTIONs name no run (it learns it from strategic's answer), so a replayed
# log's first ones heard before it would hold strategic for a second
# (docs/security.md, the window the binding leaves).
strategic_bound() {
  await_line strategic "ACTION from decision" "strategic never took the decision's ACTION"
}
start_intruder() { granted; "$build/tests/bin/intruder" >"$out/intruder.txt" & extra=$!; }
start_second() {
  granted # mid-run: the first holds the arm
  "$build/bin/firas-execution" --scenario "$scenario" --lockstep \
    2>"$out/second.txt" & extra=$!
}
replay_speed=4
start_forgers() {
  granted
  "$build/tests/bin/intruder" --copy-holder >"$out/nomac.txt" & extra=$!
  "$build/tests/bin/intruder" --copy-holder --key "$out/wrong.key" >"$out/wrongkey.txt" &
  extra="$extra $!"
  lcm-logplayer -s 4 -e '^ARM_(STATE|COMMAND)$' "$out/old.lcmlog" & extra="$extra $!"
}
start_replay() {
  granted; strategic_bound
  lcm-logplayer -s "$replay_speed" \
    -e '^(ARM_STATE|ARM_COMMAND|EXEC_TASK|EXEC_STATUS|ACTION|ACTION_STATUS|MISSION_STATUS)$' \
    "$out/old.lcmlog" & extra=$!
}
# A second upper level, mid-run (its stderr in $out/second.txt).
start_second_level() {
  granted
  "$build/bin/firas-$1" --scenario "$RUN_SCENARIO" 2>"$out/second.txt" >/dev/null & extra=$!
}
start_second_strategic() { start_second_level strategic; }
start_second_decision() { start_second_level decision; }

if [ "$mode" = keyed ]; then
  "$build/bin/firas-keygen" "$out/run.key" && "$build/bin/firas-keygen" "$out/wrong.key"
  RUN_KEY=$out/run.key
  RUN_END_AFTER=8 # the forged run lasts for the forgers and the replay to start
fi
# the replays: a live run long enough for the whole old log to cross (its
# DONE included) at 1x as at 4x
case $mode in replay) RUN_END_AFTER=8 ;; replay1) RUN_END_AFTER=20 ;; esac
case $mode in second|strategic|decision) ;; *) run alone ;; esac
case $mode in
  intruder)
    run intruded start_intruder
    cat "$out/intruder.txt"
    "$build/tests/bin/bind_judge" same "$out/alone.lcmlog" "$out/intruded.lcmlog" ;;
  second)
    RUN_END_AFTER=3 run second start_second # time for it to start and get a task
    grep -q "foreign command" "$out/second.summary" ||
      { echo "the summary reports no foreign command"; cat "$out/second.summary"; exit 1; }
    "$build/tests/bin/bind_judge" refused "$out/second.lcmlog" ;;
  keyed)
    RUN_PLANT_MODE= RUN_END_AFTER=2 run old # another keyed run (real time), to replay
    run forged start_forgers
    cat "$out/nomac.txt" "$out/wrongkey.txt"
    grep -q "MAC" "$out/forged/plant.txt" ||
      { echo "the plant's log names no refused MAC"; tail -n 5 "$out/forged/plant.txt"; exit 1; }
    "$build/tests/bin/bind_judge" keyed "$out/alone.lcmlog" "$out/forged.lcmlog" ;;
  replay|replay1)
    [ "$mode" = replay ] || replay_speed=1
    # the old run's mission ends sooner (a looser tolerance): a replayed
    # DONE that ended the live run would stop it before its own end
    python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); s["plan"][0]["tolerance"]=0.08
json.dump(s, open(sys.argv[2], "w"))' "$scenario" "$out/old.json"
    RUN_PLANT_MODE= RUN_SCENARIO=$out/old.json run old
    run replayed start_replay
    dt=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["sim"]["dt"])' "$scenario")
    "$build/tests/bin/bind_judge" replay "$out/alone.lcmlog" "$out/replayed.lcmlog" \
      "$RUN_END_AFTER" "$dt" ;;
  strategic|decision)
    # real time, the move then a hold of 6 s at the goal: the first decision
    # lives on for the second to start (late on a loaded machine), take the
    # action and be refused for 2 s of wall time; were the first's mission
    # over and it silent for 1 s, a second would take over by right
    python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); g=s["plan"][0]["goal"]
s["plan"].append({"op": "hold", "goal": g, "duration": 6, "tolerance": 0.005,
                   "timeout": 12})
json.dump(s, open(sys.argv[2], "w"))' "$scenario" "$out/held.json"
    RUN_PLANT_MODE= RUN_END_AFTER=2 RUN_SCENARIO=$out/held.json run "$mode" "start_second_$mode"
    grep -i "not in control\|does not hold" "$out/second.txt" | head -n 2 || true
    "$build/tests/bin/bind_judge" "$mode" "$out/$mode.lcmlog" ;;
  *) echo "bind.sh: unknown mode $mode" >&2; exit 2 ;;
esac
