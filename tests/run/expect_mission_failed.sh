#!/usr/bin/env bash
# A scenario whose mission must fail: ./firas run must exit 1 (the run's
# verdict, from the log's MISSION_STATUS) with every process alive to the
# end (status 3 otherwise), then the log is judged. Run inside
# tools/netns.sh.
# usage: expect_mission_failed.sh BUILD_DIR SCENARIO [test_run options]
set -euo pipefail
build=$1 scenario=$2
shift 2
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-failed.XXXXXX")
trap 'rm -rf "$out"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
status=0
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --watchdog-ms 500 --out "$out" \
  "$scenario" >"$out/run.txt" 2>&1 || status=$?
if [ "$status" != 1 ]; then
  echo "expected the mission to fail (status 1), got $status"; cat "$out/run.txt"
  tail -n 20 "$out"/*.txt
  exit 1
fi
python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); sys.exit(s["outcome"] != "failed" or s["judged_by"] != "mission")' \
  "$out/summary.json" || { echo "summary.json: not failed, judged by the mission"; exit 1; }
"$build/tests/bin/test_run" "$scenario" "$out/run.lcmlog" "$@"
