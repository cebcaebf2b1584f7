#!/usr/bin/env bash
# A real-time soak (./firas soak): one set of processes runs a mission
# over and over for MINUTES of wall time, and the soak reports from the
# log and from /proc (firas-soak-report), never from what a process says
# of itself: each process's RSS over time and its growth after the
# warm-up, deadline misses, watchdog ticks, dropped commands, and whether
# the log is complete.
#
# How the mission repeats: a plan holds at most FIRAS_MAX_PLAN (32) ops,
# so the soak runs SCENARIO with a plan that goes back and forth: its ops,
# then back to the first op's goal (each op undone in reverse order: a path
# by its points reversed, a move by a move to the previous op's goal; holds
# left out), so that the next cycle starts where the first did; the cycle
# repeated R = 32 / (its ops + 1) times, with a hold of MINUTES * 60 / R s
# at the turn (the last op's goal: mission.json's "out and up", clear of
# the objects; a long hold at its first goal, by the post, is reported
# stalled by strategic), so that the plan outlasts MINUTES (a mission's
# end pose is not its start: mission.json's first op, from its last op's
# goal, stalls on the post); `./firas run
# --timeout` ends the run at MINUTES (decision's wall timeout). Nothing of
# the levels changes: the same processes stay up through every repetition.
#
#   soak.sh FIRAS BIN OUT MINUTES SCENARIO [SAMPLE_S]
# FIRAS: the ./firas script; BIN: its build's bin folder; OUT: the soak's
# folder (the run's outputs, rss.tsv: 'SECONDS NAME PID RSS_KB' every
# SAMPLE_S s (default 2), report.txt). Exit: firas-soak-report's (0 a
# complete log and flat memory, 1 not), 2 bad input, 3 something left
# running or a run that did not start.
set -euo pipefail
[ $# -ge 5 ] && [ $# -le 6 ] || { echo "usage: soak.sh FIRAS BIN OUT MINUTES SCENARIO [SAMPLE_S]" >&2; exit 2; }
firas=$1 bin=$2 out=$3 minutes=$4 scenario=$5 sample=${6:-2}
bad() { echo "firas soak: $*" >&2; exit 2; }
[[ $minutes =~ ^[0-9]+(\.[0-9]+)?$ ]] || bad "MINUTES: expected a number > 0, got '$minutes'"
secs=$(awk -v m="$minutes" 'BEGIN { s = int(m * 60 + 0.999); print (s > 0 && s <= 86400) ? s : 0 }')
[ "$secs" -gt 0 ] || bad "MINUTES: expected a number in (0, 1440], got '$minutes'"
[ -f "$scenario" ] || bad "$scenario: no such file"
[ ! -e "$out" ] || [ -z "$(ls -A "$out" 2>/dev/null)" ] || bad "--out $out: not an empty folder"
mkdir -p "$out" 2>/dev/null && [ -w "$out" ] || bad "--out $out: cannot make a writable folder there"
out=$(realpath "$out")

# The repeated plan (python3's json: the plan's ops as the file has them).
plan=$(python3 - "$scenario" "$secs" <<'PY'
import json, sys
sc = json.load(open(sys.argv[1]))
ops, secs = sc.get("plan"), int(sys.argv[2])
if not isinstance(ops, list) or not ops or len(ops) > 15:
    sys.exit(f"firas soak: {sys.argv[1]}: plan: expected 1 to 15 ops to repeat")
def end(op):
    return op.get("goal") or op["points"][-1]["point"]
# Back: from the last op's end to the first op's, each op undone in turn
# (a path by its points in reverse, anything else by a move; holds left out).
back = []
for k in range(len(ops) - 1, 0, -1):
    op, to = ops[k], end(ops[k - 1])
    if op["op"] == "hold":
        continue
    step = {"op": "move", "goal": to, "tolerance": 0.01, "timeout": op.get("timeout", 30)}
    if op["op"] == "path":
        pts = [dict(p) for p in reversed(op["points"][:-1])] + [{"point": to}]
        step = {"op": "path", "points": pts, "tolerance": 0.01, "timeout": op.get("timeout", 40)}
    back.append(step)
cycle = ops + back
reps = 32 // (len(cycle) + 1)
if reps < 1:
    sys.exit(f"firas soak: {sys.argv[1]}: plan: too many ops to repeat within 32")
hold = max(2.0, secs / reps)
rest = {"op": "hold", "goal": end(ops[-1]), "duration": hold, "tolerance": 0.01,
        "timeout": hold + 30}
print(json.dumps((ops + [rest] + back) * reps, separators=(",", ":")))
PY
) || exit 2

# A prefix of its own: every process of this run names it (the logger, the
# log): the sampler finds them, and only them, in /proc.
prefix=soak$$_
names=" firas-logger firas-plant firas-execution firas-strategic firas-decision firas-progress "
ours() { # PIDs of this soak's processes
  local f pid
  for f in $(grep -alsF -e "$prefix" -e "$out/run.lcmlog" /proc/[0-9]*/cmdline); do
    pid=${f#/proc/} pid=${pid%/cmdline}
    case $names in *" $(cat "/proc/$pid/comm" 2>/dev/null) "*) echo "$pid" ;; esac
  done
}

"$firas" run --realtime --no-render --timeout "$secs" --prefix "$prefix" --out "$out" \
  --set "plan=$plan" "$scenario" >"$out/run.txt" 2>&1 &
run=$!
t0=$(date +%s.%N)
: >"$out/rss.tsv"
while kill -0 "$run" 2>/dev/null; do
  t=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  for pid in $(ours); do
    # the name first: a process ending between two reads of /proc must not
    # leave a line without its name
    name=$(cat "/proc/$pid/comm" 2>/dev/null) || continue
    kb=$(sed -n 's/^VmRSS:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$pid/status" 2>/dev/null) || continue
    [ -z "$name" ] || [ -z "$kb" ] || echo "$t $name $pid $kb" >>"$out/rss.tsv"
  done
  sleep "$sample"
done
wait "$run" && rc=0 || rc=$?
left=$(ours | wc -l)
echo "soak: $minutes min of ${scenario##*/} (plan: its ops there and back, then a hold, $(echo "$plan" |
  grep -o '"op"' | wc -l) ops), run exit $rc ($(tail -n 1 "$out/run.txt"))" | tee "$out/report.txt"
[ -s "$out/run.lcmlog" ] || { echo "firas soak: the run did not start (see $out/run.txt)" >&2; exit 3; }
warm=$(awk -v s="$secs" 'BEGIN { w = s / 5; print (w < 60) ? w : 60 }')
rc=0
"$bin/firas-soak-report" --rss "$out/rss.tsv" --prefix "$prefix" --warmup "$warm" \
  "$out/run.lcmlog" | tee -a "$out/report.txt" || rc=${PIPESTATUS[0]}
echo "left running: $left" | tee -a "$out/report.txt"
[ "$left" -eq 0 ] || exit 3
exit "$rc"
