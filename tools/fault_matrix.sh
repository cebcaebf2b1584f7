#!/usr/bin/env bash
# The fault matrix of issue 10: each of plant, execution, strategic,
# decision and the recorder SIGKILLed at two moments of a real-time run and
# restarted 0.5 s later (decision with its --journal, the recorder into a
# second log, joined to the first: what crossed while it was down is lost),
# then the run judged from its log by firas-summary: outcome, contacts,
# joint-limit margin, watchdog ticks. Prints the table (Markdown); with
# --results FILE, writes it into FILE's "Fault matrix" section (replaced
# between its markers, appended when absent). On a private bus (netns.sh).
# --process NAME (repeatable): only those rows (plant, execution, strategic,
# decision, logger).
# usage: tools/fault_matrix.sh [--scenario FILE] [--results FILE] [--process NAME]... BUILD
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
usage() { echo "usage: fault_matrix.sh [--scenario FILE] [--results FILE] [--process NAME]... BUILD" >&2; exit 2; }
scenario=$ROOT/scenarios/obstacle.json results="" build="" only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) [ $# -ge 2 ] || usage; scenario=$(realpath "$2"); shift 2 ;;
    --results) [ $# -ge 2 ] || usage; results=$(realpath -m "$2"); shift 2 ;;
    --process) [ $# -ge 2 ] || usage
      case " plant execution strategic decision logger " in *" $2 "*) ;; *)
        echo "fault_matrix.sh: --process: expected plant, execution, strategic, decision or logger, got '$2'" >&2; exit 2 ;; esac
      only+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fault_matrix.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$build" ] || usage; build=$(realpath "$1"); shift ;;
  esac
done
[ -n "$build" ] && [ -x "$build/bin/firas-plant" ] || { echo "fault_matrix.sh: BUILD: expected a build folder with bin/firas-plant" >&2; exit 2; }
[ -f "$scenario" ] || { echo "fault_matrix.sh: --scenario $scenario: no such file" >&2; exit 2; }
if [ "${FIRAS_IN_NETNS:-}" != 1 ]; then
  again=(--scenario "$scenario" ${results:+--results "$results"})
  for p in ${only[@]+"${only[@]}"}; do again+=(--process "$p"); done
  exec "$ROOT/tools/netns.sh" "$0" "${again[@]}" "$build"
fi
source "$ROOT/tools/run_processes.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/firas-fault-matrix.XXXXXX")
trap 'run_kill_all; wait 2>/dev/null || true; [ -n "${FAULT_KEEP:-}" ] || rm -rf "$work"' EXIT
PROCS=(plant execution strategic decision logger)
[ ${#only[@]} -eq 0 ] || PROCS=("${only[@]}")
# The moments of the kill, in wall s after the decision level's start:
# during the first approach, and later, near the obstacle.
declare -A MOMENT=([early]=0.5 [late]=2.0)
DOWN_S=0.5 # how long the killed process stays down

# one_run PROC MOMENT: one faulted run in $work/PROC-MOMENT; its table row.
one_run() {
  local proc=$1 moment=$2 out=$work/$1-$2 status=0 pid
  mkdir -p "$out"
  RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_PREFIX="" RUN_LOG=$out/run.lcmlog
  RUN_ERR_DIR=$out RUN_JOURNAL=$out/decision.journal RUN_WALL_TIMEOUT=40
  RUN_PLANT_MODE="" RUN_WATCHDOG_MS="" RUN_END_AFTER="" RUN_LCM_URL=${LCM_DEFAULT_URL:-}
  RUN_PID=() RUN_STATUS=()
  run_start_all logger plant execution strategic decision
  sleep "${MOMENT[$moment]}"
  pid=$(run_pid "$proc")
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
  RUN_PID[$proc]=""
  sleep "$DOWN_S"
  [ "$proc" != logger ] || RUN_LOG=$out/run2.lcmlog
  run_start "$proc" "$out/$proc.2.txt"
  run_wait decision || status=$?
  run_stop_all
  local log=$out/run.lcmlog
  if [ "$proc" = logger ]; then
    log=$out/joined.lcmlog
    # The first log ends where the SIGKILL cut it (mid-event, its buffer
    # lost): its whole events, then the second log's.
    python3 - "$out/run.lcmlog" "$out/run2.lcmlog" "$log" <<'PY'
import struct, sys
first, second, joined = sys.argv[1:]
data, at = open(first, "rb").read(), 0
while at + 28 <= len(data):
    sync, _, _, clen, dlen = struct.unpack(">IqqII", data[at:at + 28])
    if sync != 0xEDA1DA01 or at + 28 + clen + dlen > len(data):
        break
    at += 28 + clen + dlen
with open(joined, "wb") as f:
    f.write(data[:at] + open(second, "rb").read())
PY
  fi
  "$build/bin/firas-summary" --scenario "$scenario" --log "$log" --json "$out/summary.json" \
    >"$out/summary.txt" 2>&1 || true
  local left=0 p
  for p in "${!RUN_PID[@]}"; do run_alive "${RUN_PID[$p]}" && left=$((left + 1)); done
  python3 - "$proc" "$moment" "${MOMENT[$moment]}" "$status" "$out/summary.json" "$left" <<'PY'
import json, sys
proc, moment, at, status, path, left = sys.argv[1:]
mission = {"0": "done", "1": "failed"}.get(status, "decision status " + status)
try:
    s = json.load(open(path))
except (OSError, ValueError) as e:
    print(f"| {proc} | {moment} ({at} s) | {mission}; no summary ({e.__class__.__name__}) | | | | | {left} |")
    sys.exit(0)
margin = s.get("min_limit_margin")
margin = "" if margin is None else f"{margin:.3f}"
print(f"| {proc} | {moment} ({at} s) | {mission}; log: {s.get('verdict', '?')} | "
      f"{s.get('contact_ticks', '?')} | {margin} | {s.get('watchdog_ticks', '?')} | "
      f"{s.get('tick_gaps', '?')} | {left} |")
PY
}

table() {
  echo "| killed | at (wall s after start) | outcome (mission's exit; the log's verdict) | contact ticks | min joint-limit margin (rad) | watchdog ticks | ticks missing from the log | left running |"
  echo "|---|---|---|---|---|---|---|---|"
  local proc moment
  for proc in "${PROCS[@]}"; do
    for moment in early late; do one_run "$proc" "$moment"; done
  done
}

load=$(cut -d' ' -f1 /proc/loadavg) # the machine's, before the runs
rows=$(table)
section="<!-- fault_matrix.sh: begin (tools/fault_matrix.sh --results docs/results.md BUILD rewrites it) -->
## Fault matrix: each process killed and restarted

Measured by \`tools/fault_matrix.sh\` on $(basename "$scenario" .json) (real time), $(date -u +%Y-%m-%d),
$(nproc) cores, load average $load at the start:
each process SIGKILLed at the moment given, restarted ${DOWN_S} s later
(decision with its journal; the recorder into a second log, joined to the
first for the judgement: the ${DOWN_S} s it was down are missing from it).
The outcome is the mission's exit status (firas-decision) and the verdict
firas-summary reads from the log; contacts, the smallest margin to a joint
limit, the plant's watchdog ticks and the ticks missing from the log (no
ARM_STATE recorded) are from the log's ARM_STATEs; left running: processes
still alive after the stop.

$rows

What the table does not see: a restarted plant draws a new run id and
starts its ticks at 0 with its arm at the scenario's start (it keeps no
state); execution, strategic and the log's reader follow it once the old
plant has been silent 0.2 s. The arm's jump back to its start is not a
figure of this table. A restarted execution is a new controller: the
plant grants it the arm only once the arm is braked and the old holder
has been silent for the watchdog time, hence its rows' watchdog ticks.
A restarted strategic or decision is a new instance too: execution takes
its tasks, strategic its actions, and the plant and the log's reader its
MISSION_STATUS, once the old one has been silent 1 s (it republishes
every 250 ms); the restarted decision resumes from its journal.
The recorder's restart: its first log ends where the SIGKILL
cut it (its buffered tail lost), hence more missing ticks than the
${DOWN_S} s it was down.
<!-- fault_matrix.sh: end -->"
echo "$section"
if [ -n "$results" ]; then
  python3 - "$results" "$section" <<'PY'
import sys
path, section = sys.argv[1], sys.argv[2]
begin, end = "<!-- fault_matrix.sh: begin", "<!-- fault_matrix.sh: end -->"
try:
    text = open(path).read()
except FileNotFoundError:
    text = ""
a, b = text.find(begin), text.find(end)
if a >= 0 and b > a:
    text = text[:a] + section + text[b + len(end):]
else:
    text = text.rstrip("\n") + ("\n\n" if text else "") + section + "\n"
open(path, "w").write(text)
print(f"fault_matrix.sh: wrote {path}", file=sys.stderr)
PY
fi
