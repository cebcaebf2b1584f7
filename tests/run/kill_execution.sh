#!/usr/bin/env bash
# Kills the execution process mid-run (real-time plant), restarts it, and
# judges the log. Run inside tools/netns.sh. usage: kill_execution.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
# A run's processes, their arguments and stop order.
source "$(dirname "$0")/../../tools/run_processes.sh"
# Not the 20 ms default: on a 2-core machine running the suite in parallel a
# real-time controller can be late by 20 ms without being dead.
watchdog_ms=100
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-kill.XXXXXX")
cleanup() { run_kill_all; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_LOG=$out/run.lcmlog RUN_ERR_DIR=$out
RUN_WATCHDOG_MS=$watchdog_ms RUN_WALL_TIMEOUT=30
run_start_all logger plant execution strategic decision
sleep 0.6
exec1=$(run_pid execution)
kill -KILL "$exec1"
wait "$exec1" 2>/dev/null || true
sleep 0.7
run_start execution "$out/exec2.txt"
status=0
run_wait decision || status=$?
run_stop_all
if [ "$status" != 0 ]; then
  echo "mission failed ($status)"; cat "$out"/*.txt; exit 1
fi
"$build/tests/bin/test_fault" "$scenario" "$out/run.lcmlog" "$watchdog_ms"
# The summary says the run was degraded: the mission done, the plant braked
# while execution was dead (its watchdog ticks, counted from ARM_STATE).
"$build/bin/firas-summary" --scenario "$scenario" --log "$out/run.lcmlog" \
  --json "$out/summary.json" >"$out/summary.txt" || { cat "$out/summary.txt"; exit 1; }
grep -E '^outcome: plan done, degraded: [0-9]+ watchdog ticks?' "$out/summary.txt" ||
  { cat "$out/summary.txt"; echo "the summary does not say the run was degraded"; exit 1; }
grep -q '"degraded":	true' "$out/summary.json" || { echo "summary.json: no \"degraded\": true"; exit 1; }
n=$(sed -n 's/^\t"watchdog_ticks":\t\([0-9]*\),$/\1/p' "$out/summary.json")
grep -q "degraded: $n watchdog tick" "$out/summary.txt" && [ "$n" -gt 0 ] ||
  { echo "the verdict's count is not summary.json's watchdog_ticks ($n)"; exit 1; }
