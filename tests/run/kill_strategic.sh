#!/usr/bin/env bash
# Kills the strategic level mid-action (real-time plant), restarts it, and
# judges the log (and, with bind_judge, that execution took the new
# instance's tasks after the old one's silence). Run inside tools/netns.sh.
# usage: kill_strategic.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
source "$(dirname "$0")/../../tools/run_processes.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-kill-strategic.XXXXXX")
cleanup() { run_kill_all; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_LOG=$out/run.lcmlog RUN_ERR_DIR=$out
RUN_WATCHDOG_MS=100 RUN_WALL_TIMEOUT=60
run_start_all logger plant execution strategic decision
sleep 0.8
# The wall clock of the kill and of the restart, as the logger stamps its
# events (us since the epoch): the judge looks at what crossed the bus
# between them.
kill_us=$(date +%s%6N)
strategic1=$(run_pid strategic)
kill -KILL "$strategic1"
wait "$strategic1" 2>/dev/null || true
sleep 0.7
restart_us=$(date +%s%6N)
run_start strategic "$out/strategic2.txt"
status=0
run_wait decision || status=$?
run_stop_all
if [ "$status" != 0 ]; then
  echo "mission failed ($status)"; tail -n 20 "$out"/*.txt; exit 1
fi
"$build/tests/bin/test_strategic_fault" "$scenario" "$out/run.lcmlog" "$kill_us" "$restart_us"
# the takeover through the instance id: execution's task holder changed
# once, to the restarted strategic's (after the first's silence)
"$build/tests/bin/bind_judge" takeover "$out/run.lcmlog"
