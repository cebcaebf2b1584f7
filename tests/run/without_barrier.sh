#!/usr/bin/env bash
# The saturation scenario without its joint-limit barrier (eta_q = 0):
# the same run must then drive JOINT onto its end stop, which shows that it
# is the barrier that keeps it inside in run.saturation. Inside tools/netns.sh.
# usage: without_barrier.sh BUILD SCENARIO JOINT
set -euo pipefail
build=$1 scenario=$2 joint=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-nobarrier.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
python3 - "$scenario" "$tmp/no_barrier.json" <<'PY'
import json, sys
sc = json.load(open(sys.argv[1]))
sc["control"]["eta_q"] = 0
json.dump(sc, open(sys.argv[2], "w"))
PY
"$(dirname "$0")/run_scenario.sh" "$build" "$tmp/no_barrier.json" --expect-limit "$joint"
