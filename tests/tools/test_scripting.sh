#!/usr/bin/env bash
# docs/scripting.md's example, tools/examples/drive_run.py, against a real
# run: started before the run, it follows it over LCM and reports the
# mission's outcome. Judged from what crossed the bus: the run's log (read
# here with the lcm package's EventLog) holds the MISSION_STATUS, the
# ARM_STATE tick and the EXEC_STATUS tool point the script says it heard
# last. Needs build/venv (./firas test makes it). Inside tools/netns.sh.
# usage: test_scripting.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
fail() { echo "FAIL: $*"; exit 1; }
py=$build/venv/bin/python
[ -x "$py" ] || fail "no $build/venv: run ./firas test (or ./firas plot) to create it"
[ -f "$build/lcmpy/.stamp" ] || fail "no $build/lcmpy: run ./firas test (or ./firas plot)"
[ "${FIRAS_IN_NETNS:-}" = 1 ] || fail "run inside tools/netns.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-scripting.XXXXXX")
pid=
trap '[ -z "$pid" ] || kill "$pid" 2>/dev/null; rm -rf "$out"' EXIT
export PYTHONPATH=$build/lcmpy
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
left=$(leftovers)
[ -z "$left" ] || fail "left running: $left"
echo "ok"
