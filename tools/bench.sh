#!/usr/bin/env bash
# The benchmark table, on a private bus (run through tools/netns.sh):
# execution tick compute time, lockstep loop rate against a bare LCM
# ping-pong between two processes, real-time deadline misses over 10 s.
set -euo pipefail
build=$1
bin=$build/bin
root=$(cd "$(dirname "$0")/.." && pwd)
scenarios=("$root"/scenarios/theta4.json "$root"/scenarios/rotheta2.json "$root"/scenarios/ram.json)

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
"$bin/firas-bench" pong 6 & pong=$!
sleep 0.3
echo "bare LCM ping-pong (ARM_STATE-sized, 2 processes): $("$bin/firas-bench" ping 3) round trips/s"
wait $pong 2>/dev/null || true

printf '%-10s %3s %12s %12s %16s %22s\n' scenario n "tick_med_ns" "tick_p99_ns" "lockstep_ticks/s" "realtime_misses/10s"
for s in "${scenarios[@]}"; do
  read -r name n med p99 < <("$bin/firas-bench" control "$s" 20000)
  # Lockstep: plant, execution and the plan's task; rate read off ARM_STATE.
  "$bin/firas-plant" --scenario "$s" --lockstep 2>/dev/null & plant=$!
  "$bin/firas-execution" --scenario "$s" 2>/dev/null & exec=$!
  "$bin/firas-plan" --scenario "$s" --wall-timeout 20 >/dev/null 2>&1 & plan=$!
  read -r rate _ _ < <("$bin/firas-bench" watch 2)
  kill "$plant" "$exec" "$plan" 2>/dev/null || true
  wait "$plant" "$exec" "$plan" 2>/dev/null || true
  # Real time: 10 s on the wall clock.
  "$bin/firas-plant" --scenario "$s" 2>/dev/null & plant=$!
  "$bin/firas-execution" --scenario "$s" 2>/dev/null & exec=$!
  "$bin/firas-plan" --scenario "$s" --wall-timeout 20 >/dev/null 2>&1 & plan=$!
  read -r _ misses ticks < <("$bin/firas-bench" watch 10)
  kill "$plant" "$exec" "$plan" 2>/dev/null || true
  wait "$plant" "$exec" "$plan" 2>/dev/null || true
  printf '%-10s %3s %12s %12s %16s %15s of %s\n' "$name" "$n" "$med" "$p99" "$rate" "$misses" "$ticks"
done

read -r name n med p99 nobj npsp < <("$bin/firas-bench" field "$root/scenarios/ram.json" 5000)
echo "execution tick among obstacles ($name, $nobj primitives x $npsp PSPs): median $med ns, p99 $p99 ns"
"$bin/firas-render" --bench
