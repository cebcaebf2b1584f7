#!/usr/bin/env bash
# ./firas plot draws its five PNGs from a run's log, with the arm where the
# execution level says it is (the plot's kinematics against EXEC_STATUS's
# tool point). Needs build/venv, which ./firas test creates from PyPI before
# the suite (the test itself does not go online). Inside tools/netns.sh.
# usage: test_ux_plot.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
[ -x "$build/venv/bin/python" ] || { echo "no $build/venv: run ./firas test (or ./firas plot) to create it"; exit 1; }
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-plot.XXXXXX")
trap 'rm -rf "$out"' EXIT
"$root/firas" run --watchdog-ms "$UX_WATCHDOG_MS" --no-render --out "$out/run" "$scenario" >"$out/stdout.txt" 2>&1 ||
  { cat "$out/stdout.txt"; fail "./firas run failed"; }
rm "$out/run/scenario.json"  # the scenario must come from the log
"$root/firas" plot --out "$out/plots" "$out/run/run.lcmlog" >"$out/plot.txt" 2>&1 ||
  { cat "$out/plot.txt"; fail "./firas plot failed"; }
cat "$out/plot.txt"
grep -q warning "$out/plot.txt" && fail "the plot's kinematics disagree with EXEC_STATUS"
for p in trajectory distance_speed joints torques clearance mission; do
  test -s "$out/plots/$p.png" || fail "no $p.png"
done
[ "$(count_pngs "$out/plots")" = 6 ] || fail "expected 6 PNGs"
echo "ok"
