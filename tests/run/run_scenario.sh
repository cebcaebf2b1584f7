#!/usr/bin/env bash
# A shipped scenario end to end through the README's run command, then
# judged from its log. Run inside tools/netns.sh (a private bus).
# usage: run_scenario.sh BUILD_DIR SCENARIO [test_run options]
# The verdict comes first in the output (the run's own console after it),
# so that a failure's cause is in the first lines a CI report keeps.
set -euo pipefail
build=$1 scenario=$2
shift 2
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-run.XXXXXX")
trap 'rm -rf "$out"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
# A generous watchdog: these runs judge the motion, and on a loaded 2-core
# machine a process can be late by 20 ms without being dead (the watchdog
# itself is tested by plant.watchdog_* and run.kill_execution).
status=0
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --watchdog-ms 500 --out "$out" "$scenario" \
  > "$out/console.out" 2>&1 || status=$?
if [ "$status" -ne 0 ]; then
  echo "run failed (status $status); the end of its console:"
  tail -n 15 "$out/console.out"
  echo "its process logs:"
  tail -n 20 "$out"/*.txt
  exit 1
fi
test -s "$out/summary.json"
status=0
"$build/tests/bin/test_run" "$scenario" "$out/run.lcmlog" "$@" > "$out/judge.out" 2>&1 || status=$?
if [ "$status" -ne 0 ]; then
  echo "judged from the log: FAILED"
  grep -E ':[FE]:' "$out/judge.out" || true
  echo "--- the judge's whole output:"; cat "$out/judge.out"
  echo "--- lcm-logger said:"; cat "$out/logger.txt"
  echo "--- UDP counters of this bus:"; grep "^Udp:" /proc/net/snmp
  echo "--- the run's console:"; cat "$out/console.out"
  exit 1
fi
cat "$out/judge.out" "$out/console.out"
