#!/usr/bin/env bash
# Kills the decision level mid-mission and restarts it WITHOUT its journal
# (a new mission from op 1): its action ids start below the one strategic
# runs, which strategic refuses as older; the new decision sees a status of
# a higher action before any of its own and goes on above it
# (decision/mission_node.c, rebase_above), so the mission completes. Judged
# from the log (firas-summary: the last MISSION_STATUS). Run inside
# tools/netns.sh.  usage: restart_decision_fresh.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
source "$(dirname "$0")/../../tools/run_processes.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-restart-decision.XXXXXX")
cleanup() { run_kill_all; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_LOG=$out/run.lcmlog RUN_ERR_DIR=$out
RUN_WALL_TIMEOUT=90 RUN_JOURNAL=""
run_start_all logger plant execution strategic decision
sleep 6 # op 2 (the path) under way: strategic runs action 2001
pid=$(run_pid decision)
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
RUN_PID[decision]=""
sleep 0.5
run_start decision "$out/decision2.txt"
status=0
run_wait decision || status=$?
run_stop_all
grep -h 'dropped action\|action ids go on' "$out/strategic.txt" "$out/decision2.txt" | head -3 || true
[ "$status" = 0 ] || { echo "FAIL: the restarted decision exited $status"; tail -n 5 "$out/decision2.txt"; exit 1; }
"$build/bin/firas-summary" --scenario "$scenario" --log "$out/run.lcmlog" --json "$out/summary.json" >/dev/null || true
grep -q '"outcome":	"done"' "$out/summary.json" || { echo "FAIL: the log's mission is not done"; exit 1; }
echo "ok: the restarted decision's mission done, from the log"
