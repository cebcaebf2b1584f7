#!/usr/bin/env bash
# A shipped scenario end to end through the README's run command, then
# judged from its log. Run inside tools/netns.sh (a private bus).
# usage: run_scenario.sh BUILD_DIR SCENARIO [test_run options]
set -euo pipefail
build=$1 scenario=$2
shift 2
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-run.XXXXXX")
trap 'rm -rf "$out"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
# A generous watchdog: these runs judge the motion, and on a loaded 2-core
# machine a process can be late by 20 ms without being dead (the watchdog
# itself is tested by plant.watchdog_* and run.kill_execution).
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --watchdog-ms 500 --out "$out" "$scenario" || {
  echo "run failed (status $?); its process logs:"
  tail -n 20 "$out"/*.txt
  exit 1
}
test -s "$out/summary.json"
"$build/tests/bin/test_run" "$scenario" "$out/run.lcmlog" "$@" || {
  echo "lcm-logger said:"; cat "$out/logger.txt"
  echo "UDP counters of this bus:"; grep "^Udp:" /proc/net/snmp
  exit 1
}
