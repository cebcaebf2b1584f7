#!/usr/bin/env bash
# Lockstep is reproducible under any load: the same scenario run twice in
# lockstep, once on a quiet machine and once with every core busy (busy-loop
# processes this script starts and kills) and the controller stopped for
# 200 ms (SIGSTOP: 10 times the real-time watchdog), gives identical ARM_STATE
# streams: the same q at each tick both logged (the logs' distinct states,
# firas-summary --series; the end, the upper levels', may differ by a few
# ticks), every tick logged, and no watchdog tick in either.
# Run inside tools/netns.sh. usage: lockstep_load.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-load.XXXXXX")
busy=()
cleanup() {
  for p in ${busy[@]+"${busy[@]}"}; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$out"
}
trap cleanup EXIT
run() { # run NAME: the scenario in lockstep, execution level alone
  FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --lockstep --rt-priority 0 --full-field \
    --no-unlock --no-replan --out "$out/$1" "$scenario" >"$out/$1.txt" 2>&1 || {
    echo "run $1 failed; it said:"; tail -n 30 "$out/$1.txt" "$out/$1"/*.txt; exit 1
  }
  "$build/bin/firas-summary" --series "$out/$1.json" --log "$out/$1/run.lcmlog" >/dev/null
}
# descendant ROOT NAME: the pid of the process called NAME below ROOT.
descendant() {
  local level=("$1") next c
  while [ ${#level[@]} -gt 0 ]; do
    next=()
    for p in "${level[@]}"; do
      for c in $(pgrep -P "$p"); do
        [ "$(cat "/proc/$c/comm" 2>/dev/null)" != "$2" ] || { echo "$c"; return 0; }
        next+=("$c")
      done
    done
    level=(${next[@]+"${next[@]}"})
  done
  return 1
}
run quiet
# Two per core, each in a session of its own (as the run's processes are:
# with autogroup scheduling, a session is one share of the CPU), at a
# higher priority than the run (nice -5, when allowed): the run's processes
# wait for a core, tens of milliseconds at times.
for _ in $(seq $((2 * $(nproc)))); do
  setsid nice -n -5 sh -c 'while :; do :; done' 2>/dev/null &
  busy+=($!)
done
# ... and, the worst of a busy machine, its controller not scheduled at
# all for 200 ms mid-run (SIGSTOP, SIGCONT).
# Mid-run: once the loaded run's log holds a few hundred states (the file
# grows as the logger writes, about 480 bytes a tick of theta4's), not
# after a fixed sleep: a loaded run can be over within 1 s.
run loaded &
runner=$!
log=$out/loaded/run.lcmlog
until [ "$(stat -c %s "$log" 2>/dev/null || echo 0)" -ge 200000 ] &&
    exe=$(descendant "$runner" firas-execution); do
  kill -0 "$runner" 2>/dev/null || {
    echo "the loaded run ended before it was mid-run (its log: $(stat -c %s "$log" 2>/dev/null || echo no) bytes)"
    wait "$runner" || true; exit 1; }
  sleep 0.02
done
kill -STOP "$exe" || { echo "the run's execution ended before it was stopped"; wait "$runner"; exit 1; }
sleep 0.2
kill -CONT "$exe"
wait "$runner"
for p in "${busy[@]}"; do kill "$p"; done
busy=()
python3 - "$out/quiet.json" "$out/loaded.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for name, r in (("quiet", a), ("loaded", b)):
    s = r["summary"]
    print(f"{name}: {len(r['tick'])} states, {s['watchdog_ticks']} watchdog ticks, "
          f"{s['tick_gaps']} tick gaps, {s.get('states_again', 0)} states offered again, "
          f"outcome {s['outcome']}")
for name, r in (("quiet", a), ("loaded", b)):
    assert r["summary"]["watchdog_ticks"] == 0, f"{name}: the lockstep plant braked"
    assert r["summary"]["tick_gaps"] == 0, f"{name}: the log lost states"
# The 200 ms stop happened mid-run: the plant offered its state again every
# 20 ms meanwhile (states_again counts them), some 10 more than quiet.
again = [r["summary"].get("states_again", 0) for r in (a, b)]
assert again[1] >= again[0] + 5, f"states offered again {again}: the stop missed the run"
# The run's end is the upper levels' (strategic judges the goal reached,
# decision ends the mission, the plant stops 0.5 s of sim time later): they
# are not lockstepped, so the stream's length may differ by a few ticks;
# every tick both logged must be the same state.
n = min(len(a["tick"]), len(b["tick"]))
assert a["tick"][:n] == b["tick"][:n] == list(range(n)), "not the same ticks"
for k in range(n):
    assert a["q"][k] == b["q"][k], f"tick {k}: q {a['q'][k]} quiet, {b['q'][k]} loaded"
print(f"identical: {n} states, q bit for bit at every tick (the runs ended at "
      f"ticks {a['tick'][-1]} and {b['tick'][-1]})")
PY
