#!/usr/bin/env bash
# ./firas replay re-renders a run from its log alone (a folder holding only
# run.lcmlog), frame for frame the same as the run rendered. Inside
# tools/netns.sh. Skipped (77) while firas-render is not built.
# usage: test_ux_replay.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
[ -x "$build/bin/firas-render" ] || { echo "firas-render is not built: skipped"; exit 77; }
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-replay.XXXXXX")
trap 'rm -rf "$out"' EXIT
"$root/firas" run --watchdog-ms "$UX_WATCHDOG_MS" --out "$out/run" "$scenario" >"$out/stdout.txt" 2>&1 ||
  { cat "$out/stdout.txt"; fail "./firas run failed"; }
mkdir "$out/alone"
cp "$out/run/run.lcmlog" "$out/alone/"
"$root/firas" replay "$out/alone/run.lcmlog" || fail "./firas replay failed"
a=$(count_pngs "$out/run/frames") b=$(count_pngs "$out/alone/frames")
echo "frames: run $a, replay $b"
[ "$a" -gt 0 ] && [ "$a" = "$b" ] || fail "frame counts differ or are zero"
(cd "$out/run/frames" && sha256sum -- *.png) >"$out/a.sum"
(cd "$out/alone/frames" && sha256sum -- *.png) >"$out/b.sum"
cmp -s "$out/a.sum" "$out/b.sum" || fail "the replayed frames differ from the run's"
# --out elsewhere, and options passed on to firas-render (small and few).
"$root/firas" replay --out "$out/other" "$out/alone/run.lcmlog" -- --fps 5 --size 160x120 \
  >/dev/null || fail "replay --out"
c=$(count_pngs "$out/other")
[ "$c" -gt 0 ] && [ "$c" -lt "$a" ] || fail "replay --out -- --fps 5: $c frames"
echo "ok"
