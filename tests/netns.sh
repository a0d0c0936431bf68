#!/usr/bin/env bash
# Runs a command inside a private network namespace that has only loopback (up, multicast on,
# the multicast route on lo), so that DDS discovery and traffic never leave this machine.
# Needs root (unshare -n).
#   bash tests/netns.sh COMMAND [ARGS...]
set -euo pipefail
exec unshare -n bash -c '
  set -e
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  exec "$@"
' netns "$@"
