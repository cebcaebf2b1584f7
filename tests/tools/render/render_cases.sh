#!/usr/bin/env bash
# The renderer's tests on fixed logs written by render_make_log (generated
# here, never committed). Judged from the PNG files firas-render writes.
# usage: render_cases.sh BUILD_DIR CASE
#   setup      the logs and the reference frames (theta4, 1 s, 30 fps)
#   twice      the same log rendered again gives byte-identical frames
#   count      frame count = floor(duration * fps) + 1, named by k
#   pixels     the tool (and goal) where the state says (test_render)
#   fallback   a log without SCENARIO: exit 2 alone, --scenario FILE works
#   mp4        no ffmpeg: said once, PNGs kept; with ffmpeg: an MP4
#   errors     user errors: one line, exit 2
#   logplayer  lcm-logplayer into the live renderer = file:// (in netns)
set -euo pipefail
build=$1 case=$2
bin=$build/bin
tbin=$build/tests/bin # the test programs
root=$(cd "$(dirname "$0")/../../.." && pwd)
work=$build/render_test
theta4=$root/scenarios/theta4.json
obstacles=$root/tests/data/render/theta4_obstacles.json
render=$bin/firas-render

hashes() { (cd "$1" && sha256sum ./*.png); }
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-render.XXXXXX")
pid=
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT

case $case in
setup)
  rm -rf "$work"
  mkdir -p "$work"
  "$tbin/render_make_log" "$theta4" "$work/fixed.lcmlog" 1.0
  "$tbin/render_make_log" "$theta4" "$work/short.lcmlog" 0.25
  "$tbin/render_make_log" "$theta4" "$work/noscn.lcmlog" 1.0 --no-scenario
  "$tbin/render_make_log" "$obstacles" "$work/obstacles.lcmlog" 1.0
  "$render" --log "$work/fixed.lcmlog" --out "$work/ref"
  "$render" --log "$work/obstacles.lcmlog" --out "$work/obstacles" --envelopes
  ;;
twice)
  "$render" --log "$work/fixed.lcmlog" --out "$tmp/a" >/dev/null
  diff <(hashes "$work/ref") <(hashes "$tmp/a") || fail "frames differ between two renders"
  "$render" --log "$work/obstacles.lcmlog" --out "$tmp/b" --envelopes >/dev/null
  diff <(hashes "$work/obstacles") <(hashes "$tmp/b") || fail "obstacle frames differ"
  # not trivially equal: the arm moves, frames differ from one another
  n=$(hashes "$work/ref" | awk '{print $1}' | sort -u | wc -l)
  [ "$n" -eq 31 ] || fail "only $n distinct frames of 31"
  echo "31 frames identical twice (theta4 and obstacles with envelopes)"
  ;;
count)
  # log from utime 0 to 1 s: frames k = 0 .. floor(1 * fps), t = 0 included
  for fps in 30 25 7 1; do
    "$render" --log "$work/fixed.lcmlog" --out "$tmp/c$fps" --fps "$fps" --size 160x120 >/dev/null
    n=$(ls "$tmp/c$fps" | wc -l)
    [ "$n" -eq $((fps + 1)) ] || fail "fps $fps: $n frames, expected $((fps + 1))"
    expected=$(for k in $(seq 0 "$fps"); do printf 'frame_%06d.png\n' "$k"; done)
    [ "$(ls "$tmp/c$fps")" = "$expected" ] || fail "fps $fps: frame names"
  done
  # 0.25 s at 30 fps: floor(7.5) + 1 = 8 frames
  "$render" --log "$work/short.lcmlog" --out "$tmp/s" --size 160x120 --frame-prefix f- >/dev/null
  [ "$(ls "$tmp/s" | wc -l)" -eq 8 ] || fail "0.25 s at 30 fps: $(ls "$tmp/s" | wc -l) frames, expected 8"
  [ -f "$tmp/s/f-000007.png" ] || fail "--frame-prefix"
  echo "frame counts: 31, 26, 8, 2 for 1 s at 30, 25, 7, 1 fps; 8 for 0.25 s at 30 fps"
  ;;
pixels)
  "$tbin/test_render" pixels "$theta4" "$work/fixed.lcmlog" "$work/ref" 30
  "$tbin/test_render" pixels "$obstacles" "$work/obstacles.lcmlog" "$work/obstacles" 30
  ;;
fallback)
  set +e
  "$render" --log "$work/noscn.lcmlog" --out "$tmp/n" 2>"$tmp/err" >/dev/null
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "no SCENARIO and no --scenario: exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "expected one line, got: $(cat "$tmp/err")"
  grep -q -- "--scenario" "$tmp/err" || fail "the message does not say --scenario"
  "$render" --log "$work/noscn.lcmlog" --out "$tmp/f" --scenario "$theta4" >/dev/null
  diff <(hashes "$work/ref") <(hashes "$tmp/f") || fail "--scenario frames differ from the self-contained log's"
  echo "no SCENARIO: '$(cat "$tmp/err")'; with --scenario: the same 31 frames"
  ;;
mp4)
  PATH=/nonexistent "$render" --log "$work/short.lcmlog" --out "$tmp/m" --fps 5 \
    --size 160x120 --mp4 >/dev/null 2>"$tmp/err" || fail "--mp4 without ffmpeg failed"
  [ "$(grep -c ffmpeg "$tmp/err")" -eq 1 ] || fail "expected ffmpeg named once, got: $(cat "$tmp/err")"
  [ "$(ls "$tmp/m"/*.png | wc -l)" -eq 2 ] || fail "PNGs not kept"
  if command -v ffmpeg >/dev/null; then
    "$render" --log "$work/fixed.lcmlog" --out "$tmp/v" --fps 10 --size 320x240 --mp4 >/dev/null
    [ -s "$tmp/v/frame.mp4" ] || fail "no MP4 although ffmpeg is installed"
    echo "MP4 written"
  else
    echo "ffmpeg absent: '$(cat "$tmp/err")'"
  fi
  ;;
errors)
  check() {
    set +e
    "$render" "$@" >/dev/null 2>"$tmp/err"
    local rc=$?
    set -e
    [ "$rc" -eq 2 ] || fail "$*: exit $rc, expected 2"
    [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$*: expected one line, got: $(cat "$tmp/err")"
    echo "$*: $(cat "$tmp/err")"
  }
  check --log "$work/fixed.lcmlog"
  check --log "$work/fixed.lcmlog" --out "$tmp/e" --fps 0
  check --log "$work/fixed.lcmlog" --out "$tmp/e" --size 10x10
  check --log "$tmp/missing.lcmlog" --out "$tmp/e"
  check --out "$tmp/e"
  check --log "$work/fixed.lcmlog" --live --out "$tmp/e"
  printf 'not a log' >"$tmp/bad.lcmlog"
  check --log "$tmp/bad.lcmlog" --out "$tmp/e"
  ;;
logplayer)
  [ "${FIRAS_IN_NETNS:-}" = 1 ] || fail "run inside tools/netns.sh"
  command -v lcm-logplayer >/dev/null || fail "lcm-logplayer not installed (liblcm-bin)"
  "$render" --live --out "$tmp/live" --idle 1.5 >"$tmp/live.out" 2>"$tmp/live.err" &
  pid=$!
  for _ in $(seq 100); do
    grep -q listening "$tmp/live.err" && break
    sleep 0.05
  done
  grep -q listening "$tmp/live.err" || fail "the live renderer did not start: $(cat "$tmp/live.err")"
  lcm-logplayer "$work/fixed.lcmlog"
  wait "$pid" || { pid=; fail "live renderer: $(cat "$tmp/live.err")"; }
  pid=
  diff <(hashes "$work/ref") <(hashes "$tmp/live") || fail "lcm-logplayer -> live frames differ from file:// frames"
  # Stopped by SIGTERM (as the run command does) instead of --idle: it
  # still renders every frame received, and exits 0.
  "$render" --live --out "$tmp/term" >"$tmp/term.out" 2>"$tmp/term.err" &
  pid=$!
  for _ in $(seq 100); do
    grep -q listening "$tmp/term.err" && break
    sleep 0.05
  done
  lcm-logplayer "$work/fixed.lcmlog"
  sleep 0.5
  kill -TERM "$pid"
  wait "$pid" || { pid=; fail "SIGTERM: exit status $?: $(cat "$tmp/term.err")"; }
  pid=
  diff <(hashes "$work/ref") <(hashes "$tmp/term") || fail "frames after SIGTERM differ from file:// frames"
  echo "lcm-logplayer into the live renderer (stopped by --idle, then by SIGTERM): the same $(ls "$tmp/live" | wc -l) frames as file://"
  ;;
*)
  echo "unknown case $case" >&2
  exit 2
  ;;
esac
