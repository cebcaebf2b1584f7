#!/usr/bin/env bash
# ./firas run --set KEY=VALUE: the override is what every process ran on.
# Judged from the log: its SCENARIO (the plant's copy of what it loaded)
# has the new goal and gain, and the last EXEC_STATUS puts the tool at the
# new goal, not at the file's. A bad --set: one line naming it, exit 2, no
# folder left. Needs build/venv (./firas test makes it). Inside tools/netns.sh.
# usage: test_ux_set.sh BUILD SCENARIO(theta4: goal [0.7, 0, 0.5])
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
fail() { echo "FAIL: $*"; exit 1; }
py=$build/venv/bin/python
[ -x "$py" ] && [ -f "$build/lcmtypes/python/firas/__init__.py" ] || fail "no $build/venv or $build/lcmtypes/python: run ./firas test to create them"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-set.XXXXXX")
trap 'rm -rf "$out"' EXIT
st=0
"$root/firas" run --no-render --watchdog-ms "$UX_WATCHDOG_MS" --out "$out/run" \
  --set 'plan[0].goal=[0.6,0,0.4]' --set control.kp=80 "$scenario" >"$out/stdout.txt" 2>&1 || st=$?
cat "$out/stdout.txt"
[ "$st" = 0 ] || fail "./firas run --set exited $st"
# The run's folder holds what ran: the file with its overrides.
"$build/bin/firas-scenario-check" --json "$out/run/scenario.json" | tr -d ' \t\n' >"$out/dump.txt"
grep -qF '"goal":[0.6,0,0.4]' "$out/dump.txt" || fail "scenario.json does not have the --set goal"
PYTHONPATH=$build/lcmtypes/python "$py" - "$out/run/run.lcmlog" "$build/bin/firas-scenario-check" <<'PY' || fail "the log does not say the override ran"
import json, math, subprocess, sys
import lcm
from firas import exec_status_t, scenario_msg_t
texts, last = set(), None
for ev in lcm.EventLog(sys.argv[1], "r"):
    if ev.channel == "SCENARIO":
        texts.add(scenario_msg_t.decode(ev.data).json)
    elif ev.channel == "EXEC_STATUS":
        last = exec_status_t.decode(ev.data)
assert len(texts) == 1, f"{len(texts)} different SCENARIO texts"
loaded = json.loads(subprocess.run([sys.argv[2], "--json", "-"], input=texts.pop(), text=True,
                                   stdout=subprocess.PIPE, check=True).stdout)
goal, kp = loaded["plan"][0]["goal"], loaded["control"]["kp"]
print(f"log's SCENARIO: goal {goal}, kp {kp}; last EXEC_STATUS tool {list(last.tool)}")
assert goal == [0.6, 0, 0.4] and kp == [80, 80, 80]
d_new = math.dist(last.tool, (0.6, 0, 0.4))
d_old = math.dist(last.tool, (0.7, 0, 0.5))
print(f"final tool: {d_new * 1e3:.2f} mm from the --set goal, {d_old * 1e3:.1f} mm from the file's")
assert d_new <= 0.005 < d_old
PY
# A bad override: one line naming it, exit 2, nothing left behind.
for bad in 'plan[2].goal=[0,0,1]' 'control.kp=-5' 'control.kp=eighty'; do
  st=0
  "$root/firas" run --no-render --out "$out/bad" --set "$bad" "$scenario" >"$out/bad.txt" 2>&1 || st=$?
  cat "$out/bad.txt"
  [ "$st" = 2 ] || fail "--set $bad: exit $st, expected 2"
  [ "$(wc -l <"$out/bad.txt")" = 1 ] || fail "--set $bad: expected one line"
  grep -qF -- "--set $bad" "$out/bad.txt" || fail "--set $bad: the line does not name it"
  [ ! -e "$out/bad" ] || fail "--set $bad: left $out/bad behind"
done
left=$(leftovers)
[ -z "$left" ] || fail "left running: $left"
echo "ok"
