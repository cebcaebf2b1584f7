#!/bin/sh
# The skeleton's real-time hygiene (firas_proc_realtime) on a process:
# --rt-priority 0 does nothing; applied (as root): SCHED_FIFO at the
# priority, the one CPU, memory locked, no warning, stderr whole and in
# order through the off-tick ring with no allocation; refused (no
# capability, no RLIMIT_MEMLOCK / RLIMIT_RTPRIO, no such CPU): exactly one
# warning line naming each refusal, exit 0, stderr still whole.
# usage: realtime.sh PROG
prog=$1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail=0
seq 0 999 | awk '{printf "line %d of 1000: %g\n", $1, $1 * 0.5}' >"$tmp/want"
check() { # NAME EXPECTED-STDOUT-LINE-1 EXPECTED-WARNING-REGEX|none CMD...
  name=$1 want=$2 warn=$3
  shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  got=$(head -n 1 "$tmp/out")
  grep -v '^realtime-prog: warning: ' "$tmp/err" >"$tmp/lines"
  nwarn=$(grep -c '^realtime-prog: warning: ' "$tmp/err")
  ok=1
  [ "$rc" -eq 0 ] && [ "$got" = "$want" ] || ok=0
  cmp -s "$tmp/lines" "$tmp/want" || ok=0
  grep -qx 'allocations 0' "$tmp/out" || ok=0
  if [ "$warn" = none ]; then
    [ "$nwarn" -eq 0 ] || ok=0
  else
    [ "$nwarn" -eq 1 ] && head -n 1 "$tmp/err" | grep -Eq "$warn" || ok=0
  fi
  if [ $ok = 1 ]; then
    echo "ok: $name: $got; $(head -n 1 "$tmp/err")"
  else
    echo "FAIL: $name: exit $rc, stdout:"; cat "$tmp/out"
    echo "stderr ($(wc -l <"$tmp/err") lines) starts:"; head -n 3 "$tmp/err"
    fail=1
  fi
}
ncpu=$(nproc --all)
check "off" "status ok policy other priority 0 cpus $ncpu cpu0 1 locked 0" none \
  "$prog" --rt-priority 0
if [ "$(id -u)" -eq 0 ] && [ "$(cat /proc/self/uid_map | awk '{print $2}')" = 0 ]; then
  check "applied" "status ok policy fifo priority 41 cpus 1 cpu0 1 locked 1" none \
    "$prog" --rt-priority 41 --cpu 0
else
  echo "skipped: applied (needs root of the initial user namespace)"
fi
check "refused" "status refused policy other priority 0 cpus $ncpu cpu0 1 locked 0" \
  '^realtime-prog: warning: real time: mlockall: .*; --cpu 1000: Invalid argument; SCHED_FIFO priority 40: Operation not permitted \(needs root, or CAP_SYS_NICE and CAP_IPC_LOCK\); going on without it$' \
  prlimit --memlock=0:0 --rtprio=0:0 unshare --user --map-root-user "$prog" --cpu 1000
"$prog" --rt-priority 100 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "^realtime-prog: --rt-priority: expected an integer 0..99, got '100'$" "$tmp/err" ||
  { echo "FAIL: --rt-priority 100:"; cat "$tmp/err"; fail=1; }
exit $fail
