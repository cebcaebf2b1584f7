#!/bin/sh
# Fuzzes one guarded decoder for SECONDS of wall time over a copy of its
# seed corpus (tests/data/fuzz/seeds/TYPE and the regression files
# tests/data/fuzz/crashes/TYPE-*), in a temporary folder. Exit 0: no
# finding; else libFuzzer's status, the finding saved in the temporary
# folder (its path printed) and kept.
#   run_fuzz.sh FUZZER TYPE SECONDS DATA     (the ctests: 20 s each)
#   e.g. tests/fuzz/run_fuzz.sh build/tests/bin/fuzz_decode exec_task 600 tests/data/fuzz
set -eu
[ $# -eq 4 ] || { echo "usage: run_fuzz.sh FUZZER TYPE SECONDS DATA" >&2; exit 2; }
fuzzer=$1 type=$2 secs=$3 data=$4
work=$(mktemp -d "${TMPDIR:-/tmp}/firas-fuzz-$type.XXXXXX")
mkdir "$work/corpus"
cp "$data/seeds/$type/"* "$work/corpus/"
for f in "$data/crashes/$type"-*; do [ -e "$f" ] && cp "$f" "$work/corpus/"; done
set +e
FIRAS_FUZZ_TYPE=$type "$fuzzer" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" >"$work/log" 2>&1
rc=$?
set -e
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log")
time=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log")
if [ "$rc" -ne 0 ]; then
  tail -n 40 "$work/log"
  echo "fuzz $type: FINDING after ${runs:-?} executions (exit $rc); kept in $work" >&2
  exit "$rc"
fi
echo "fuzz $type: ${runs:-?} executions in $secs s (${time:-?}/s), corpus $(ls "$work/corpus" | wc -l) inputs, no finding"
rm -rf "$work"
