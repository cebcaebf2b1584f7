#!/usr/bin/env bash
# An evolving world end to end, judged from the log: the run as shipped
# (test_run: every goal reached, no contact, ...; test_evolving_world: the truth is
# the scenario's motion, the field followed WORLD within a few ticks), then
# the same run with execution ignoring WORLD (--ignore-world: the field
# stays at the scenario's geometry), which must make the arm touch OBJECT:
# what shows the first run's success is the field's doing. Run inside
# tools/netns.sh.
# usage: moving_world.sh BUILD_DIR SCENARIO OBJECT
set -euo pipefail
build=$1 scenario=$2 object=$3
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-moving.XXXXXX")
trap 'rm -rf "$out"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
run() { # DIR [env...]: ./firas run into DIR
  local dir=$1; shift
  env "$@" FIRAS_BUILD_DIR="$build" "$root/firas" run --no-render --watchdog-ms 500 \
    --out "$dir" "$scenario" || true
  test -s "$dir/run.lcmlog" || { echo "no log in $dir"; tail -n 20 "$dir"/*.txt; exit 1; }
}
run "$out/world"
"$build/tests/bin/test_run" "$scenario" "$out/world/run.lcmlog"
"$build/tests/bin/test_evolving_world" "$scenario" "$out/world/run.lcmlog"
"$build/bin/firas-world-latency" "$out/world/run.lcmlog"
run "$out/ignored" RUN_EXECUTION_ARGS=--ignore-world
"$build/tests/bin/test_evolving_world" "$scenario" "$out/ignored/run.lcmlog" --expect-contact "$object"
