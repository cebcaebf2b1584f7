#!/usr/bin/env bash
# A scenario run by the execution level alone (the strategic level without
# unlocking): the mission must fail, LOCKED and held by OBJECT, judged from
# the log. Run inside tools/netns.sh.
# usage: expect_locked.sh BUILD_DIR SCENARIO OBJECT [inside]
# (inside: the tool must also have stalled within OBJECT's box)
set -euo pipefail
build=$1 scenario=$2 object=$3 where=${4:-}
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-locked.XXXXXX")
trap 'rm -rf "$out"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
status=0
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --no-unlock --watchdog-ms 500 \
  --out "$out/run" "$scenario" >"$out/stdout.txt" 2>&1 || status=$?
cat "$out/stdout.txt"
if [ "$status" != 1 ]; then
  echo "expected the mission to fail (status 1), got $status; its process logs:"
  tail -n 20 "$out"/run/*.txt
  exit 1
fi
# A time never reached says so ("never", null), not -1.
grep -q 'time to tolerance never, settled never' "$out/stdout.txt" ||
  { echo "the summary does not say the tolerance was never reached"; exit 1; }
grep -q '"time_to_tolerance_s":	null' "$out/run/summary.json" ||
  { echo "summary.json: time_to_tolerance_s is not null"; exit 1; }
# The stall's cause in words, last: the object that holds the arm.
tail -n 1 "$out/stdout.txt" | grep -q "^result:  failed: stalled: object \"$object\" pushes back on PSP [0-9]* (link " ||
  { echo "the last line does not name object \"$object\" as what holds the arm"; exit 1; }
"$build/tests/bin/test_run" "$scenario" "$out/run/run.lcmlog" \
  "--expect-locked${where:+-$where}" "$object"
