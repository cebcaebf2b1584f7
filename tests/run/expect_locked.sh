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
  --out "$out" "$scenario" || status=$?
if [ "$status" != 1 ]; then
  echo "expected the mission to fail (status 1), got $status; its process logs:"
  tail -n 20 "$out"/*.txt
  exit 1
fi
"$build/tests/bin/test_run" "$scenario" "$out/run.lcmlog" \
  "--expect-locked${where:+-$where}" "$object"
