#!/usr/bin/env bash
# On a terminal (a pseudo-terminal from script(1)), ./firas run rewrites one
# progress line in place (carriage return + erase line) instead of printing
# a line per update. Inside tools/netns.sh. Skipped (77) without script(1).
# usage: test_ux_tty.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
command -v script >/dev/null || { echo "no script(1): skipped"; exit 77; }
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-tty.XXXXXX")
trap 'rm -rf "$out"' EXIT
script -qec "$(printf '%q ' "$root/firas" run --no-render --out "$out/run" "$scenario")" \
  "$out/typescript" </dev/null >/dev/null || fail "./firas run on a terminal failed"
cat -v "$out/typescript" | tail -n 20
n=$(grep -o $'\r\e\\[Ksim ' "$out/typescript" | wc -l)
echo "in-place updates: $n"
[ "$n" -ge 2 ] || fail "no progress line rewritten in place"
grep -q 'task 1 MOVING' "$out/typescript" || fail "no progress of the task"
grep -q 'run stopped: mission done' "$out/typescript" || fail "no outcome"
left=$(leftovers)
[ -z "$left" ] || fail "left running: $left"
echo "ok"
