#!/bin/sh
# Fuzzes the scenario loader (fuzz_scenario) for SECONDS of wall time, as
# run_fuzz.sh fuzzes a decoder: a temporary folder with the seed corpus
# (every scenario of SOURCE/scenarios and SOURCE/tests/data, the URDF ones
# included, and the regression files SOURCE/tests/data/fuzz/crashes/
# scenario-*) and the scratch folder the harness parses in (copies of the
# URDFs and meshes those scenarios name: scenarios/robots and
# tests/data/urdf/bad's URDFs; a seed's "../../../scenarios/robots" package
# path becomes "robots", inside it). Exit 0: no finding; else the
# finding's path is printed and kept.
#   run_fuzz_scenario.sh FUZZER SECONDS SOURCE   (the ctest: 20 s)
set -eu
[ $# -eq 3 ] || { echo "usage: run_fuzz_scenario.sh FUZZER SECONDS SOURCE" >&2; exit 2; }
fuzzer=$1 secs=$2 src=$3
here=$(cd "$(dirname "$0")" && pwd)
data=$(mktemp -d "${TMPDIR:-/tmp}/firas-fuzz-scenario-data.XXXXXX")
trap 'rm -rf "$data"' EXIT
mkdir -p "$data/seeds/scenario" "$data/crashes" "$data/scratch"
cp -R "$src/scenarios/robots" "$data/scratch/robots"
cp "$src/tests/data/urdf/bad/"*.urdf "$data/scratch/"
n=0
for f in "$src"/scenarios/*.json "$src"/tests/data/*.json "$src"/tests/data/bad/*.json \
    "$src"/tests/data/urdf/*.json "$src"/tests/data/urdf/bad/*.json; do
  n=$((n + 1))
  sed 's#"\.\./\.\./\.\./scenarios/robots"#"robots"#' "$f" >"$data/seeds/scenario/$n-$(basename "$f")"
done
for f in "$src/tests/data/fuzz/crashes/scenario"-*; do [ -e "$f" ] && cp "$f" "$data/crashes/"; done
FIRAS_FUZZ_SCRATCH=$data/scratch
export FIRAS_FUZZ_SCRATCH
sh "$here/run_fuzz.sh" "$fuzzer" scenario "$secs" "$data"
