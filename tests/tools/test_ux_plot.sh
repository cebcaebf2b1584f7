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
# For a paper: PDF and SVG beside a PNG at a chosen resolution.
"$root/firas" plot --format png,pdf,svg --dpi 200 --out "$out/paper" "$out/run/run.lcmlog" >"$out/paper.txt" 2>&1 ||
  { cat "$out/paper.txt"; fail "./firas plot --format png,pdf,svg failed"; }
for p in trajectory distance_speed joints torques clearance mission; do
  head -c 5 "$out/paper/$p.pdf" | grep -q '^%PDF-' || fail "$p.pdf is not a PDF"
  grep -q '<svg' "$out/paper/$p.svg" || fail "$p.svg is not an SVG"
done
# PNG width in pixels (IHDR, bytes 17-20) scales with --dpi: 200 against 100.
width() { od -An -tu1 -j16 -N4 "$1" | awk '{print $1*16777216+$2*65536+$3*256+$4}'; }
w1=$(width "$out/plots/joints.png") w2=$(width "$out/paper/joints.png")
echo "joints.png: $w1 px wide at 100 dpi, $w2 px at 200 dpi"
[ "$w2" -eq $((2 * w1)) ] || fail "--dpi 200 did not double the PNG's width ($w1 -> $w2)"
for bad in "--format gif" "--dpi 0"; do
  st=0
  # shellcheck disable=SC2086
  "$root/firas" plot $bad --out "$out/bad" "$out/run/run.lcmlog" >"$out/bad.txt" 2>&1 || st=$?
  cat "$out/bad.txt"
  [ "$st" = 2 ] && [ "$(wc -l <"$out/bad.txt")" = 1 ] && grep -q -- "${bad%% *}" "$out/bad.txt" ||
    fail "plot $bad: expected one line naming ${bad%% *} and exit 2, got status $st"
done
echo "ok"
