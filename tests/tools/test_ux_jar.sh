#!/usr/bin/env bash
# firas_lcmtypes.jar holds every message of lcmtypes/, found by LCM's Java
# class discovery (lcm.util.ClassDiscoverer, what lcm-spy uses).
# usage: test_ux_jar.sh LCM_JAR FIRAS_JAR LCMTYPES_DIR
set -euo pipefail
lcmjar=$1 jar=$2 types=$3
found=$(java -cp "$lcmjar:$jar" lcm.util.ClassDiscoverer 2>&1 | grep -o 'class firas\.[a-z_]*' | sort -u)
echo "$found"
for f in "$types"/*.lcm; do
  t=$(basename "$f" .lcm)
  grep -qx "class firas.$t" <<<"$found" || { echo "FAIL: firas.$t not in $jar"; exit 1; }
done
echo "ok"
