#!/usr/bin/env bash
# ./firas run as a user runs it (stdout not a terminal): progress lines,
# a complete log (judged by test_ux_log), frames if firas-render is built, a
# summary, and nothing left running. Inside tools/netns.sh.
# usage: test_ux_run.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-run.XXXXXX")
trap 'rm -rf "$out"' EXIT
status=0
"$root/firas" run --watchdog-ms "$UX_WATCHDOG_MS" --out "$out/run" "$scenario" >"$out/stdout.txt" 2>&1 || status=$?
cat "$out/stdout.txt"
[ "$status" = 0 ] || fail "./firas run exited $status"
# Progress: plain lines (not a terminal), the task moving, then reached.
grep -q $'\r' "$out/stdout.txt" && fail "a carriage return in the output of a run not on a terminal"
grep -Eq '^sim +[0-9.]+ s  task 1 MOVING +distance [0-9.]+ m' "$out/stdout.txt" ||
  fail "no progress line with the task moving"
grep -Eq '^sim +[0-9.]+ s  task 1 REACHED' "$out/stdout.txt" || fail "no progress line for REACHED"
grep -q '^run stopped: mission done' "$out/stdout.txt" || fail "no outcome line"
# The log, from the bus, with the log reader.
"$build/tests/bin/test_ux_log" "$scenario" "$out/run/run.lcmlog" done || fail "the log is not complete"
# The summary, computed from that log.
test -s "$out/run/summary.json" || fail "no summary.json"
grep -q '"tasks"' "$out/run/summary.json" || fail "summary.json has no tasks"
grep -q '^run ' "$out/stdout.txt" || fail "no summary printed"
cmp -s "$scenario" "$out/run/scenario.json" || fail "scenario.json is not the scenario run"
# Frames.
if [ -x "$build/bin/firas-render" ]; then
  n=$(count_pngs "$out/run/frames") || fail "bad frame"
  [ "$n" -gt 0 ] || fail "firas-render is built but the run left no frame"
  echo "frames: $n"
else
  grep -q 'firas-render is not built' "$out/stdout.txt" || fail "no word on the missing renderer"
  echo "firas-render is not built: frames not checked"
fi
left=$(leftovers)
[ -z "$left" ] || fail "left running: $left"
echo "ok"
