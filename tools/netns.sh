#!/usr/bin/env bash
# Runs a command on a private LCM bus: a fresh network namespace with only
# loopback up and a multicast route on it, and LCM_DEFAULT_URL at ttl=0, so
# no packet leaves the machine and parallel tests never hear each other.
set -euo pipefail
if [ $# -eq 0 ]; then
  echo "usage: netns.sh COMMAND [ARGS...]" >&2
  exit 2
fi
if [ "${FIRAS_IN_NETNS:-}" != 1 ]; then
  # Root keeps its real capabilities (the run raises lcm-logger's priority);
  # anyone else becomes root of a user namespace of their own.
  userns=--map-root-user
  [ "$(id -u)" -eq 0 ] && userns=
  exec unshare --net $userns -- env FIRAS_IN_NETNS=1 "$0" "$@"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
# A large receive buffer: lcm-logger must not drop a lockstep run's bursts
# (the kernel caps it at net.core.rmem_max). Same URL as ./firas uses.
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
exec "$@"
