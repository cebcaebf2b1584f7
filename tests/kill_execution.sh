#!/usr/bin/env bash
# Kills the execution process mid-run (real-time plant), restarts it, and
# judges the log. Run inside tools/netns.sh. usage: kill_execution.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
bin=$build/bin
# Not the 20 ms default: on a 2-core machine running the suite in parallel a
# real-time controller can be late by 20 ms without being dead.
watchdog_ms=100
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-kill.XXXXXX")
pids=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
"$bin/firas-logger" "$out/run.lcmlog" 2>/dev/null & logger=$!
sleep 0.3
"$bin/firas-plant" --scenario "$scenario" --watchdog-ms "$watchdog_ms" 2>"$out/plant.txt" & pids+=($!)
"$bin/firas-execution" --scenario "$scenario" 2>"$out/exec1.txt" & exec1=$!
"$bin/firas-plan" --scenario "$scenario" --wall-timeout 30 >"$out/plan.txt" 2>&1 & plan=$!
sleep 0.6
kill -KILL "$exec1"
wait "$exec1" 2>/dev/null || true
sleep 0.7
"$bin/firas-execution" --scenario "$scenario" 2>"$out/exec2.txt" & pids+=($!)
status=0
wait "$plan" || status=$?
kill "${pids[@]}" 2>/dev/null || true
wait "${pids[@]}" 2>/dev/null || true
pids=()
sleep 0.2
kill -INT "$logger"; wait "$logger" || true
if [ "$status" != 0 ]; then
  echo "plan failed ($status)"; cat "$out"/*.txt; exit 1
fi
"$bin/test_fault" "$scenario" "$out/run.lcmlog" "$watchdog_ms"
