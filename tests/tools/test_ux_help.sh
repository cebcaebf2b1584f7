#!/usr/bin/env bash
# Every level starts alone from a shell: --help describes its flags (exit
# 0), a wrong flag is one line and exit 2; the same for ./firas's commands.
# usage: test_ux_help.sh BUILD
build=$1
source "$(dirname "$0")/test_ux_lib.sh"
tmp=$(mktemp "${TMPDIR:-/tmp}/firas-ux-help.XXXXXX")
trap 'rm -f "$tmp"' EXIT
for tool in firas-plant firas-execution firas-strategic firas-decision firas-progress firas-render firas-summary \
    firas-scenario-check firas-logger firas-bench firas-certify firas-world-latency firas-soak-report; do
  bin=$build/bin/$tool
  if [ ! -x "$bin" ]; then
    [ "$tool" = firas-render ] && { echo "$tool not built: skipped"; continue; }
    fail "$tool is not built"
  fi
  "$bin" --help >"$tmp" 2>&1 || fail "$tool --help exited $?"
  grep -q -- '--' "$tmp" || fail "$tool --help lists no flag"
  st=0
  "$bin" --no-such-flag >"$tmp" 2>&1 || st=$?
  [ "$st" = 2 ] || fail "$tool --no-such-flag exited $st, expected 2"
done
for cmd in run replay plot suite soak setup build demo test results; do
  out=$("$root/firas" "$cmd" --help) || fail "./firas $cmd --help exited $?"
  grep -q "usage: firas $cmd" <<<"$out" || fail "./firas $cmd --help: $out"
done
# build/bin is the user's: the firas-* tools only (the test programs are
# in build/tests/bin).
others=$(cd "$build/bin" && ls | grep -v '^firas-' || true)
[ -z "$others" ] || fail "build/bin holds more than the firas-* tools: $others"
# One version everywhere: ./firas's and every binary's.
v=$("$root/firas" --version)
[[ $v =~ ^firas\ [0-9]+\.[0-9]+ ]] || fail "./firas --version: '$v'"
# Every binary of build/bin, by what is there (a new tool is checked too;
# the --help loop above already failed on one of its tools not built).
for bin in "$build"/bin/firas-*; do
  st=0
  got=$("$bin" --version 2>&1) || st=$?
  [ "$st" = 0 ] && [ "$got" = "$v" ] || fail "$(basename "$bin") --version: status $st, '$got', expected '$v'"
done
st=0
err=$("$root/firas" run --timeout soon x.json 2>&1) || st=$?
[ "$st" = 2 ] && [ "$(echo "$err" | wc -l)" = 1 ] || fail "bad --timeout: status $st, '$err'"
st=0
err=$("$root/firas" replay /nonexistent/run.lcmlog 2>&1) || st=$?
[ "$st" = 2 ] && [ "$(echo "$err" | wc -l)" = 1 ] || fail "missing log: status $st, '$err'"
# Bad values, not only bad flags: exit 2 and a line naming the fault, never
# a crash, a hang on a FIFO or a device, or a file left behind.
dir=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-bad.XXXXXX")
trap 'rm -f "$tmp"; rm -rf "$dir"' EXIT
mkfifo "$dir/fifo"
expect_refused() { # WHAT-TO-FIND COMMAND...: exit 2, stderr has WHAT-TO-FIND
  local want=$1 st=0
  shift
  timeout 20 "$@" >"$tmp" 2>&1 || st=$?
  [ "$st" = 2 ] && grep -q -- "$want" "$tmp" || fail "$* exited $st: $(head -c 300 "$tmp")"
}
expect_refused "not a valid regular expression" "$build/bin/firas-logger" --channel '(' "$dir/x.lcmlog"
[ ! -e "$dir/x.lcmlog" ] || fail "firas-logger left a log behind after a bad --channel"
for f in "$dir/fifo" /dev/zero "$dir"; do
  expect_refused "not a regular file" "$build/bin/firas-scenario-check" "$f"
done
expect_refused "cannot make a writable folder" "$root/firas" run --out /proc/firas/run "$root/scenarios/theta4.json"
for p in 101 -1 10.5 x ""; do
  expect_refused "drop-percent: expected a whole number 0..100" "$root/firas" run --drop-percent "$p" "$root/scenarios/theta4.json"
done
expect_refused "only on the run's private bus" env -u FIRAS_IN_NETNS "$root/firas" run --host-bus --drop-percent 10 --out "$dir/hostbus" "$root/scenarios/theta4.json"
echo '{}' >"$dir/bad.json"
expect_refused "name: expected" "$root/firas" run --out "$dir/refused" "$dir/bad.json"
[ ! -e "$dir/refused" ] || fail "./firas run left an empty --out folder for a refused scenario"
expect_refused "not a regular file" "$build/bin/firas-summary" --log "$dir"
expect_refused "not a regular file" "$build/bin/firas-summary" --log /dev/null
expect_refused "not an LCM log" "$build/bin/firas-summary" --log "$root/README.md"
echo "ok"
