#!/bin/sh
# firas-plant --lockstep takes --cpu (every thread of it on that CPU, the
# LCM thread included) and never --rt-priority (lockstep has no deadline:
# its policy stays SCHED_OTHER); without --cpu it may run on any CPU.
# Read from /proc while the plant waits for its first command.
# usage: lockstep_cpu.sh PLANT SCENARIO   (on a private bus: tools/netns.sh)
plant=$1 scen=$2
tmp=$(mktemp -d) || exit 1
pid=""
trap '[ -z "$pid" ] || kill -KILL "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT
fail=0
all=$(awk '/^Cpus_allowed_list/ { print $2 }' /proc/self/status)
# NAME WANT-CPUS WANT-POLICY PLANT-FLAGS...: each thread's CPUs and policy
check() {
  name=$1 want_cpus=$2 want_policy=$3
  shift 3
  "$plant" --scenario "$scen" --lockstep --silence-limit 30 "$@" 2>"$tmp/err" & pid=$!
  i=0 # up once it has said its channels (after its LCM thread started)
  until grep -q 'lockstep (no brake' "$tmp/err" 2>/dev/null || [ $i -ge 100 ]; do sleep 0.1; i=$((i + 1)); done
  got=""
  for t in /proc/"$pid"/task/*; do
    cpus=$(awk '/^Cpus_allowed_list/ { print $2 }' "$t/status")
    policy=$(chrt -p "${t##*/}" | sed -n 's/.*scheduling policy: //p')
    got="$got ${t##*/}:$cpus:$policy"
  done
  n=$(ls /proc/"$pid"/task | wc -l)
  kill -TERM "$pid"; wait "$pid" 2>/dev/null; pid=""
  bad=$(echo "$got" | tr ' ' '\n' | grep . | grep -v ":$want_cpus:$want_policy\$")
  if [ "$n" -ge 2 ] && [ -z "$bad" ]; then
    echo "ok: $name: $n threads on CPUs $want_cpus, $want_policy"
  else
    echo "FAIL: $name: want CPUs $want_cpus, $want_policy in every thread (2 or more), got:$got"
    head -n 5 "$tmp/err"
    fail=1
  fi
}
check "no --cpu" "$all" SCHED_OTHER
check "--cpu 0 --rt-priority 41" 0 SCHED_OTHER --cpu 0 --rt-priority 41
exit $fail
