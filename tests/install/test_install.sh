#!/usr/bin/env bash
# cmake --install into a temporary prefix, then what a user of the
# installed copy does: build tests/install/consumer (another project) with
# find_package(firas) and with `pkg-config --cflags --libs firas`, run both
# on an installed scenario, and compare their output with the same program
# built in this tree. Also: P/bin holds the user binaries of build/bin and
# nothing else, each answering --version; the model's private dependencies
# (Eigen) reach no consumer's compile line; the installed Python types
# decode the C encoder's bytes.
# usage: test_install.sh BUILD REFERENCE-CONSUMER
set -euo pipefail
build=$1 reference=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" >"$tmp/install.txt" 2>&1 ||
  fail "cmake --install: $(tail -3 "$tmp/install.txt")"

# The binaries: exactly build/bin's, one version.
want=$(cd "$build/bin" && ls | sort)
got=$(cd "$prefix/bin" && ls | sort)
[ "$got" = "$want" ] || fail "P/bin differs from build/bin: $(diff <(echo "$want") <(echo "$got") | tr '\n' ' ')"
version=$("$root/firas" --version)
for b in "$prefix"/bin/*; do
  [ "$("$b" --version)" = "$version" ] || fail "installed $(basename "$b") --version is not '$version'"
done
scenario=$prefix/share/firas/scenarios/theta4.json
"$prefix/bin/firas-scenario-check" "$scenario" >/dev/null || fail "installed firas-scenario-check refuses $scenario"
for f in lcmtypes/arm_state_t.lcm python/firas/arm_state_t.py docs/README.md; do
  [ -f "$prefix/share/firas/$f" ] || fail "share/firas/$f is not installed"
done

"$reference" "$scenario" >"$tmp/reference.txt" || fail "the build tree's consumer failed"

# find_package(firas), from a separate CMake project.
cmake -S "$here/consumer" -B "$tmp/cmake" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$tmp/configure.txt" 2>&1 ||
  fail "find_package(firas): $(grep -m3 -iE 'error|could not' "$tmp/configure.txt")"
cmake --build "$tmp/cmake" >"$tmp/cmake-build.txt" 2>&1 ||
  fail "the CMake consumer does not build: $(grep -m3 -E 'error' "$tmp/cmake-build.txt")"
[ -s "$tmp/cmake/compile_commands.json" ] || fail "the CMake consumer left no compile_commands.json"
! grep -qi eigen "$tmp/cmake/compile_commands.json" ||
  fail "firas::model leaks Eigen into a consumer's compile line"
"$tmp/cmake/consumer" "$scenario" >"$tmp/cmake.txt" || fail "the CMake consumer failed"
diff "$tmp/reference.txt" "$tmp/cmake.txt" >&2 || fail "the CMake consumer's output differs from the build tree's"

# pkg-config --cflags --libs firas.
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}
flags=$(pkg-config --cflags --libs firas) || fail "pkg-config firas: not found under $prefix"
! grep -qi eigen <<<"$flags" || fail "firas.pc leaks Eigen: $flags"
# shellcheck disable=SC2086 # the flags are words
cc -std=c11 -o "$tmp/pc-consumer" "$here/consumer/consumer.c" $flags \
  -Wl,-rpath,"$prefix/lib" 2>"$tmp/pc-build.txt" ||
  fail "the pkg-config consumer does not build: $(grep -m3 error "$tmp/pc-build.txt")"
"$tmp/pc-consumer" "$scenario" >"$tmp/pc.txt" || fail "the pkg-config consumer failed"
diff "$tmp/reference.txt" "$tmp/pc.txt" >&2 || fail "the pkg-config consumer's output differs from the build tree's"
# lcm-gen's installed Python types read the C encoder's bytes.
hex=$(sed -n 's/^arm_state_t //p' "$tmp/reference.txt")
PYTHONPATH=$prefix/share/firas/python python3 -c '
import sys
from firas import arm_state_t
m = arm_state_t.decode(bytes.fromhex(sys.argv[1]))
print("python: arm_state_t tick %d, q %s" % (m.tick, " ".join("%.17g" % v for v in m.q)))
' "$hex" >"$tmp/python.txt" || fail "the installed Python types cannot decode the C encoder's ARM_STATE"
q=$(sed -n 's/^ARM_STATE .* q //p' "$tmp/reference.txt")
grep -qx "python: arm_state_t tick 1, q $q" "$tmp/python.txt" ||
  fail "Python decoded '$(cat "$tmp/python.txt")', the C consumer encoded q $q"
grep -v '^arm_state_t ' "$tmp/reference.txt"
cat "$tmp/python.txt"
echo "ok"
