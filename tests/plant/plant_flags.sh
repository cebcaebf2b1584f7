#!/bin/sh
# firas-plant: every bad flag or scenario gives one clear line and exit 2.
# usage: plant_flags.sh PLANT SCENARIO
plant=$1 scen=$2
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
printf '{"name": "broken", "gravity": [0, 0, "down"]}\n' >"$tmp/bad.json"
fail=0
expect2() {
  "$plant" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  lines=$(wc -l <"$tmp/err")
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -q '^firas-plant: ' "$tmp/err"; then
    echo "FAIL: firas-plant $*: exit $rc, $lines stderr lines:"; cat "$tmp/err"
    fail=1
  else
    echo "ok: firas-plant $*: $(cat "$tmp/err")"
  fi
}
expect2
expect2 --bogus
expect2 --scenario "$scen" --bogus
expect2 --scenario
expect2 --scenario "$scen" extra-arg
expect2 --scenario "$tmp/missing.json"
expect2 --scenario "$tmp/bad.json"
expect2 --scenario "$scen" --watchdog-ms 0
expect2 --scenario "$scen" --watchdog-ms abc
expect2 --scenario "$scen" --watchdog-ms nan
expect2 --scenario "$scen" --silence-limit 0
expect2 --scenario "$scen" --silence-limit -5
expect2 --scenario "$scen" --silence-limit 5s
expect2 --scenario "$scen" --duration -1
expect2 --scenario "$scen" --duration 1s
expect2 --scenario "$scen" --prefix "$(printf '%0200d' 0)"
"$plant" --help >"$tmp/out" 2>&1 && grep -q -- '--lockstep' "$tmp/out" || {
  echo "FAIL: --help"; fail=1; }
exit $fail
