#!/usr/bin/env bash
# Kills the decision level mid-mission (real-time plant) and restarts it
# (it resumes from its journal), then does the same to the strategic level
# (it resumes from decision's republished ACTION); the mission must
# complete. Judged from the log by test_mission_fault. Run inside
# tools/netns.sh.
# usage: kill_decision.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
source "$(dirname "$0")/../../tools/run_processes.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-kill-decision.XXXXXX")
cleanup() { run_kill_all; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_LOG=$out/run.lcmlog RUN_ERR_DIR=$out
RUN_WATCHDOG_MS=100 RUN_WALL_TIMEOUT=120 RUN_JOURNAL=$out/decision.journal
now_us() { date +%s%6N; }
# kill_restart NAME AFTER_S DEAD_S: NAME killed (SIGKILL) AFTER_S s from
# now, restarted DEAD_S s later; KILL_US and RESTART_US: when (the
# logger's clock: us since the epoch).
kill_restart() {
  local name=$1 pid
  sleep "$2"
  pid=$(run_pid "$name")
  KILL_US=$(now_us)
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
  sleep "$3"
  RESTART_US=$(now_us)
  run_start "$name" "$out/${name}2.txt"
}
run_start_all logger plant execution strategic decision
# decision dies during op 2 (the path), strategic later in it (both mid-motion)
kill_restart decision 6 1.5
dk=$KILL_US dr=$RESTART_US
kill_restart strategic 4 0.7
sk=$KILL_US sr=$RESTART_US
status=0
run_wait decision || status=$?
run_stop_all
if [ "$status" != 0 ]; then
  echo "mission failed ($status)"; tail -n 20 "$out"/*.txt; exit 1
fi
grep -q "resumed from $out/decision.journal" "$out/decision2.txt" ||
  { echo "decision did not say it resumed"; cat "$out/decision2.txt"; exit 1; }
"$build/tests/bin/test_mission_fault" "$scenario" "$out/run.lcmlog" "$dk" "$dr" "$sk" "$sr"
