#!/usr/bin/env bash
# A scenario with the goal-aware repulsion off (control.goal_radius = 0),
# the strategic level with its unlocking and no global replanning
# (--no-replan: the decision level's plan, postures at each via-point,
# does reach this goal): the mission must fail, LOCKED,
# held by OBJECT short of the goal (beyond its tolerance, within 5 cm),
# judged from the log; run.SCENARIO shows the same run with it on reaching
# the goal. Run inside tools/netns.sh.
# usage: without_goal_aware.sh BUILD_DIR SCENARIO OBJECT
set -euo pipefail
build=$1 scenario=$2 object=$3
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-nogoal.XXXXXX")
trap 'rm -rf "$out"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
python3 - "$scenario" "$out/no_goal_aware.json" <<'PY'
import json, sys
sc = json.load(open(sys.argv[1]))
sc["control"]["goal_radius"] = 0
json.dump(sc, open(sys.argv[2], "w"))
PY
status=0
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --no-replan --watchdog-ms 500 \
  --out "$out/run" "$out/no_goal_aware.json" || status=$?
if [ "$status" != 1 ]; then
  echo "expected the mission to fail (status 1), got $status; its process logs:"
  tail -n 20 "$out"/run/*.txt
  exit 1
fi
"$build/tests/bin/test_run" "$out/no_goal_aware.json" "$out/run/run.lcmlog" --expect-short "$object"
