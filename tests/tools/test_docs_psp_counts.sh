#!/usr/bin/env bash
# docs/scenarios.md's PSP counts of the shipped arms ("The shipped arms get
# N (NAME...), ...") are the loader's: firas-scenario-check --json places
# as many. usage: test_docs_psp_counts.sh CHECK ROOT
set -uo pipefail
check=$1 root=$2
line=$(sed -n '/^The shipped arms get /,/PSPs/p' "$root/docs/scenarios.md" | tr '\n' ' ')
[ -n "$line" ] || { echo "FAIL: no 'The shipped arms get' line in docs/scenarios.md"; exit 1; }
pairs=$(printf '%s\n' "$line" | grep -oE '[0-9]+ \(([a-z0-9]+)' | tr -d '(')
[ -n "$pairs" ] || { echo "FAIL: no count in: $line"; exit 1; }
while read -r n arm; do
  got=$("$check" --json "$root/scenarios/$arm.json" |
    python3 -c 'import json, sys; print(len(json.load(sys.stdin)["psps"]))') ||
    { echo "FAIL: $arm: no dump"; exit 1; }
  echo "$arm: the docs say $n PSPs, the loader places $got"
  [ "$n" = "$got" ] || { echo "FAIL: docs/scenarios.md is out of date for $arm"; exit 1; }
done <<<"$pairs"
echo ok
