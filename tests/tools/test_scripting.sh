#!/usr/bin/env bash
# docs/scripting.md's example, tools/examples/drive_run.py, against real
# runs. 1: started before ./firas run, it follows the run over LCM and
# reports the mission's outcome; the run's log (read here with the lcm
# package's EventLog) holds the MISSION_STATUS, the ARM_STATE tick and the
# EXEC_STATUS tool point it says it heard last. 2: with --goal, it is the
# decision level of plant, execution and strategic started by hand; the
# log holds its ACTION (that goal), the strategic level's DONE for it, and
# the tool at the goal. Needs build/venv (./firas test makes it). Inside
# tools/netns.sh.
# usage: test_scripting.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
fail() { echo "FAIL: $*"; exit 1; }
py=$build/venv/bin/python
[ -x "$py" ] || fail "no $build/venv: run ./firas test (or ./firas plot) to create it"
[ -f "$build/lcmtypes/python/firas/__init__.py" ] || fail "no $build/lcmtypes/python: run ./firas test (or ./firas plot)"
[ "${FIRAS_IN_NETNS:-}" = 1 ] || fail "run inside tools/netns.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-scripting.XXXXXX")
pid=
trap '[ -z "$pid" ] || kill "$pid" 2>/dev/null; rm -rf "$out"' EXIT
export PYTHONPATH=$build/lcmtypes/python
"$py" "$root/tools/examples/drive_run.py" --wait 170 --json "$out/heard.json" \
  >"$out/drive.txt" 2>"$out/drive.err" &
pid=$!
for _ in $(seq 200); do
  grep -q listening "$out/drive.err" && break
  sleep 0.05
done
grep -q listening "$out/drive.err" || fail "drive_run.py did not start: $(cat "$out/drive.err")"
st=0
"$root/firas" run --host-bus --no-render --watchdog-ms "$UX_WATCHDOG_MS" --out "$out/run" "$scenario" \
  >"$out/run.txt" 2>&1 || st=$?
[ "$st" = 0 ] || { cat "$out/run.txt"; fail "./firas run exited $st"; }
rc=0
wait "$pid" || rc=$?
pid=
cat "$out/drive.txt" "$out/drive.err"
[ "$rc" = 0 ] || fail "drive_run.py exited $rc (expected 0: mission done)"
grep -Eq '^sim +[0-9.]+ s  q \[' "$out/drive.txt" || fail "no progress line from ARM_STATE"
"$py" - "$out/run/run.lcmlog" "$out/heard.json" <<'PY' || fail "what the script heard is not what crossed the bus"
import json, sys
import lcm
from firas import arm_state_t, exec_status_t, mission_status_t
log, heard = lcm.EventLog(sys.argv[1], "r"), json.load(open(sys.argv[2]))
last_mission, ticks, tools = None, set(), []
for ev in log:
    if ev.channel == "MISSION_STATUS":
        m = mission_status_t.decode(ev.data)
        if last_mission is None or m.sequence >= last_mission.sequence:
            last_mission = m
    elif ev.channel == "ARM_STATE":
        ticks.add(arm_state_t.decode(ev.data).tick)
    elif ev.channel == "EXEC_STATUS":
        tools.append(tuple(exec_status_t.decode(ev.data).tool))
assert last_mission is not None, "no MISSION_STATUS in the log"
assert last_mission.outcome == mission_status_t.OUTCOME_DONE, last_mission.outcome
print(f"log: last MISSION_STATUS sequence {last_mission.sequence} outcome DONE; "
      f"{len(ticks)} ARM_STATE ticks, {len(tools)} EXEC_STATUS")
print(f"heard: {heard['outcome']} sequence {heard['mission_sequence']}, "
      f"last tick {heard['last_tick']}, {heard['states_heard']} ARM_STATE, tool {heard['tool']}")
assert heard["outcome"] == "DONE", heard["outcome"]
assert heard["mission_sequence"] == last_mission.sequence, "not the log's last MISSION_STATUS"
assert heard["ops_state"] == list(last_mission.op_state)
assert heard["last_tick"] in ticks, "a tick the plant never logged"
assert heard["states_heard"] > 0
assert tuple(heard["tool"]) in tools, "a tool point no EXEC_STATUS carried"
PY

# 2: the script as the decision level (no firas-decision).
source "$root/tools/run_processes.sh"
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_LOG=$out/goal.lcmlog RUN_ERR_DIR=$out
RUN_PLANT_MODE=--lockstep RUN_WATCHDOG_MS=$UX_WATCHDOG_MS
trap 'run_kill_all; rm -rf "$out"' EXIT
run_start_all logger plant execution strategic
rc=0
"$py" "$root/tools/examples/drive_run.py" --goal 0.6 0 0.4 --wait 120 --json "$out/goal.json" \
  >"$out/goal.txt" 2>&1 || rc=$?
run_stop_all
cat "$out/goal.txt"
[ "$rc" = 0 ] || { tail -n 5 "$out"/strategic.txt; fail "drive_run.py --goal exited $rc (expected 0: DONE)"; }
"$py" - "$out/goal.lcmlog" "$out/goal.json" <<'PY' || fail "the log does not show the script's ACTION done"
import json, math, sys
import lcm
from firas import action_status_t, action_t, exec_status_t
heard = json.load(open(sys.argv[2]))
ids, done, last = set(), False, None
for ev in lcm.EventLog(sys.argv[1], "r"):
    if ev.channel == "ACTION":
        a = action_t.decode(ev.data)
        assert list(a.goal) == [0.6, 0, 0.4] and a.op == action_t.OP_MOVE, list(a.goal)
        ids.add(a.action_id)
    elif ev.channel == "ACTION_STATUS":
        s = action_status_t.decode(ev.data)
        done = done or (s.action_id == heard["action_id"] and s.state == action_status_t.STATE_DONE)
    elif ev.channel == "EXEC_STATUS":
        last = exec_status_t.decode(ev.data)
assert ids == {heard["action_id"]}, f"ACTION ids {ids}, the script's {heard['action_id']}"
assert done, "no ACTION_STATUS DONE for the script's action"
d = math.dist(last.tool, (0.6, 0, 0.4))
print(f"log: ACTION {heard['action_id']} to [0.6, 0, 0.4] DONE; last EXEC_STATUS tool {d * 1e3:.2f} mm from it")
assert d <= 0.005
PY
left=$(leftovers)
[ -z "$left" ] || fail "left running: $left"
echo "ok"
