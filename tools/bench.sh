#!/usr/bin/env bash
# The benchmark table, on a private bus (run through tools/netns.sh):
# execution tick compute time, lockstep loop rate against a bare LCM
# ping-pong between two processes, real-time deadline misses over 10 s.
set -euo pipefail
build=$1
bin=$build/bin
root=$(cd "$(dirname "$0")/.." && pwd)
scenarios=("$root"/scenarios/theta4.json "$root"/scenarios/rotheta2.json "$root"/scenarios/ram.json)
# A run's processes (plant, execution, plan), their arguments and stop order.
source "$root/tools/run_processes.sh"
RUN_BIN=$bin RUN_WALL_TIMEOUT=20
trap run_kill_all EXIT

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
"$bin/firas-bench" pong 6 & pong=$!
sleep 0.3
echo "bare LCM ping-pong (ARM_STATE-sized, 2 processes): $("$bin/firas-bench" ping 3) round trips/s"
wait $pong 2>/dev/null || true

printf '%-10s %3s %12s %12s %16s %22s\n' scenario n "tick_med_ns" "tick_p99_ns" "lockstep_ticks/s" "realtime_misses/10s"
for s in "${scenarios[@]}"; do
  read -r name n med p99 < <("$bin/firas-bench" control "$s" 20000)
  # Lockstep: plant, execution and the plan's task; rate read off ARM_STATE.
  RUN_SCENARIO=$s RUN_PLANT_MODE=--lockstep
  run_start_all plant execution plan
  read -r rate _ _ < <("$bin/firas-bench" watch 2)
  run_stop_all
  # Real time: 10 s on the wall clock.
  RUN_PLANT_MODE=""
  run_start_all plant execution plan
  read -r _ misses ticks < <("$bin/firas-bench" watch 10)
  run_stop_all
  printf '%-10s %3s %12s %12s %16s %15s of %s\n' "$name" "$n" "$med" "$p99" "$rate" "$misses" "$ticks"
done

read -r name n med p99 nobj npsp < <("$bin/firas-bench" field "$root/scenarios/ram.json" 5000)
echo "execution tick among obstacles ($name, $nobj primitives x $npsp PSPs): median $med ns, p99 $p99 ns"
"$bin/firas-render" --bench
