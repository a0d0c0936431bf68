#!/usr/bin/env bash
# The real-rclpy tests (tests/rclpy), once per distribution venv (.venv-<distro>, made by
# tests/run_all.sh from requirements-<distro>.txt), the distributions side by side: each
# test takes DDS domains of its own, and most of a run is the real-time loops' wall clock.
# Run it inside the loopback-only namespace, as tests/run_all.sh does. Exit code 0 only when
# every distribution's run passed.
#   bash tests/rclpy/run.sh [DISTRO ...] [-- PYTEST ARGS]     (default: jazzy kilted)
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$repo"
distros=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do distros+=("$1"); shift; done
[ $# -gt 0 ] && shift
[ ${#distros[@]} -gt 0 ] || distros=(jazzy kilted)

pids=()
logs=()
for d in "${distros[@]}"; do
  log="$(mktemp "/tmp/vessel-sim-rclpy-$d.XXXXXX")"
  RMW_IMPLEMENTATION=rmw_fastrtps_cpp "$repo/.venv-$d/bin/python" -m pytest -q -s -p no:cacheprovider --durations=8 \
    tests/rclpy "$@" >"$log" 2>&1 &
  pids+=("$!")
  logs+=("$log")
done
rc=0
for i in "${!distros[@]}"; do
  if wait "${pids[$i]}"; then status=0; else status=$?; rc=1; fi
  echo "== tests/rclpy on ROS 2 ${distros[$i]} (rclpy from PyPI, rmw_fastrtps_cpp): pytest exit $status"
  cat "${logs[$i]}"
  rm -f "${logs[$i]}"
done
exit "$rc"
