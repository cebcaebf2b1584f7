#!/bin/sh
# Every fuzzer for SECONDS each (the ctests fuzz.*: 20 s; e.g. 600 for the
# note's 10-minute figures), one after the other; one line each
# (executions, corpus, finding or not). Exit 0: no finding; 1: one or more
# (each kept in its temporary folder, its path printed).
#   tests/fuzz/fuzz_all.sh SECONDS [BUILD]   (BUILD default: build)
set -u
[ $# -ge 1 ] && [ $# -le 2 ] || { echo "usage: fuzz_all.sh SECONDS [BUILD]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
secs=$1 build=${2:-$src/build}
bin=$build/tests/bin
[ -x "$bin/fuzz_decode" ] || { echo "fuzz_all.sh: no $bin/fuzz_decode (clang, libclang-rt-dev; ./firas build)" >&2; exit 2; }
found=0
for t in exec_task exec_status action action_status scenario_msg arm_state arm_command \
    objects world mission_status scenario_request; do
  sh "$here/run_fuzz.sh" "$bin/fuzz_decode" "$t" "$secs" "$src/tests/data/fuzz" || found=1
done
if [ -x "$bin/fuzz_scenario" ]; then
  sh "$here/run_fuzz_scenario.sh" "$bin/fuzz_scenario" "$secs" "$src" || found=1
fi
exit "$found"
