#!/usr/bin/env bash
# The recorder killed and restarted (tools/fault_matrix.sh --process
# logger): at both moments the joined log still judges the mission done,
# and reports the ticks that crossed while the recorder was down.
# usage: fault_recorder.sh SOURCE_DIR BUILD
set -euo pipefail
src=$1 build=$2
rows=$("$src/tools/fault_matrix.sh" --process logger "$build" | grep '^| logger |')
echo "$rows"
[ "$(echo "$rows" | wc -l)" = 2 ] || { echo "FAIL: expected 2 rows"; exit 1; }
# Columns: killed, at, outcome, contacts, margin, watchdog, missing, left.
echo "$rows" | awk -F' [|] ' '
  $3 !~ /^done; log: done/ { print "FAIL: not done from the log: " $3; bad = 1 }
  $4 != 0 { print "FAIL: contacts " $4; bad = 1 }
  $7 + 0 <= 0 { print "FAIL: no missing ticks reported for the recorder down"; bad = 1 }
  $8 + 0 != 0 { print "FAIL: processes left running"; bad = 1 }
  END { exit bad }'
