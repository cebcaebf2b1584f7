#!/usr/bin/env bash
# ./firas soak, short (MINUTES 0.34: 21 s): the report's lines (its format,
# not its figures: a 21 s soak's warm-up is too short to judge memory), a
# memory sample of every process of the run, and nothing left running:
# no PID the samples name is still alive afterwards. Inside tools/netns.sh.
# usage: test_soak.sh ROOT [MINUTES]
set -uo pipefail
root=$1 minutes=${2:-0.34}
fail() { echo "test_soak: $*" >&2; exit 1; }
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-soak.XXXXXX")
trap 'rm -rf "$out"' EXIT
status=0
"$root/firas" soak --out "$out/soak" "$minutes" >"$out/stdout.txt" 2>&1 || status=$?
cat "$out/stdout.txt"
[ "$status" -le 1 ] || fail "./firas soak exited $status"
r=$out/soak/report.txt
cmp -s "$r" "$out/stdout.txt" || fail "report.txt is not what was printed"
grep -Eq '^soak: [0-9.]+ min of mission.json \(plan: .*, [0-9]+ ops\), run exit [0-9]+' "$r" || fail "no soak line"
grep -Eq '^log: [0-9]+ ARM_STATE \(ticks [0-9]+\.\.[0-9]+ over [0-9.]+ s of wall time\), [0-9]+ ticks missing, [0-9]+ out of order; [0-9]+ MISSION_STATUS \(sequence [0-9]+\.\.[0-9]+\), [0-9]+ sequences missing$' "$r" || fail "no log line"
grep -Eq '^plant: [0-9]+ deadline misses \([0-9.]+ % of ticks\), [0-9]+ watchdog ticks \(and [0-9]+ waiting for a first command\), [0-9]+ commands dropped, [0-9]+ applied, [0-9]+ ticks with contact$' "$r" || fail "no plant line"
grep -Eq '^mission: 28 ops, [0-9]+ done, [0-9]+ failed' "$r" || fail "no mission line (28 ops: mission.json's 4, 2 back and a hold, 4 times)"
grep -Eq '^rss KB at( +[0-9]+s){11}$' "$r" || fail "no RSS table header"
for p in firas-logger firas-plant firas-execution firas-strategic firas-decision firas-progress; do
  grep -Eq "^$p( +[0-9]+){11}\$" "$r" || fail "no RSS row of $p"
  grep -Eq "^rss growth $p: [+-][0-9]+ KB after [0-9]+ s of warm-up .*: (flat|GREW|TOO FEW SAMPLES|RESTARTED)\$" "$r" ||
    fail "no RSS growth line of $p"
  [ "$(awk -v p="$p" '$2 == p' "$out/soak/rss.tsv" | wc -l)" -ge 5 ] || fail "fewer than 5 samples of $p in rss.tsv"
done
grep -Eq '^verdict: (complete|INCOMPLETE) log, (flat|GROWING) memory \(6 processes; tolerance 256 KB\)$' "$r" || fail "no verdict line"
grep -q '^left running: 0$' "$r" || fail "the soak says something was left running"
for pid in $(awk '{print $3}' "$out/soak/rss.tsv" | sort -u); do
  case $(cat "/proc/$pid/comm" 2>/dev/null) in firas-*) fail "process $pid ($(cat "/proc/$pid/comm")) still running" ;; esac
done
# A bad MINUTES: one line, exit 2, nothing made.
"$root/firas" soak --out "$out/bad" 0 >"$out/bad.txt" 2>&1 && fail "MINUTES 0 accepted"
[ $? -eq 2 ] || fail "MINUTES 0: not exit 2"
[ ! -e "$out/bad" ] || fail "MINUTES 0 left a folder"
echo "test_soak: ok"
