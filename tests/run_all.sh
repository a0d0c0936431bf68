#!/usr/bin/env bash
# The whole test suite, on a fresh machine: installs what the tests need (a venv with the
# cyclonedds and rosbags peers, and one per ROS 2 distribution with rclpy from PyPI), builds
# once in release, runs the Rust tests, then the DDS integration tests (tests/py, then
# tests/rclpy) inside a private network namespace with only loopback.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"

# The network namespace needs `ip` (iproute2); install it where a fresh machine lacks it.
if ! command -v ip >/dev/null 2>&1; then
  apt-get update -qq && apt-get install -y -qq iproute2
fi

venv="${VESSEL_SIM_VENV:-$repo/.venv}"
rclpy_distros="${VESSEL_SIM_RCLPY_DISTROS:-jazzy kilted}"
# The Python installs wait on downloads, the builds on the CPU: they run side by side, and no
# test starts before both are done.
install_log="$(mktemp)"
(
  set -e
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  "$venv/bin/pip" install -q -r tests/requirements.txt
  # Real ROS 2 clients (tests/rclpy): rclpy from PyPI, a venv per distribution (the wheels of
  # two distributions cannot share one).
  for d in $rclpy_distros; do
    [ -x "$repo/.venv-$d/bin/python" ] || python3 -m venv "$repo/.venv-$d"
    "$repo/.venv-$d/bin/pip" install -q -r "tests/rclpy/requirements-$d.txt"
  done
) >"$install_log" 2>&1 &
install_pid=$!

cargo build --release --locked
cargo test --release --locked --no-run
# The Humble build (24-byte GIDs), in its own target dir so that target/release keeps the
# default (Jazzy) binary; tested below.
CARGO_TARGET_DIR="$repo/target/humble" cargo build --release --locked --no-default-features --features ros,humble
# The fuzz targets (cargo-fuzz, no sanitizer), smoke-run at the end.
bash fuzz/run.sh --build-only
if ! wait "$install_pid"; then
  cat "$install_log" >&2
  echo "run_all.sh: installing the Python peers failed" >&2
  exit 1
fi
rm -f "$install_log"

cargo test --release --locked

if [ "$(id -u)" -ne 0 ]; then
  echo "run_all.sh: the DDS tests need root for 'unshare -n' (a private network namespace)" >&2
  exit 1
fi
# Everything DDS runs in a namespace that has only loopback: nothing reaches a real network.
VESSEL_SIM_RCLPY_DISTROS="$rclpy_distros" unshare -n bash -c '
  set -e
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  rc=0
  "$0" -m pytest -q -p no:cacheprovider tests/py "${@:1}" || rc=$?
  # The rclpy tests of every distribution (a failing run fails the script).
  bash tests/rclpy/run.sh $VESSEL_SIM_RCLPY_DISTROS || rc=$?
  exit $rc
' "$venv/bin/python" "$@"

# The Humble binary built above: a subset of the DDS tests against it, which also checks that
# the GIDs on the wire are Humble's (test_node_distro.py).
VESSEL_SIM_BIN="$repo/target/humble/release/vessel-sim" VESSEL_SIM_DISTRO=humble unshare -n bash -c '
  set -e
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  exec "$0" -m pytest -q -p no:cacheprovider tests/py/test_node_distro.py tests/py/test_node_raw_cdr.py \
    tests/py/test_node_topics.py tests/py/test_node_services.py tests/py/test_node_params.py tests/py/test_node_loads.py
' "$venv/bin/python"

# Hardening: a short soak (one simulated hour in as_fast_as_possible with every topic
# subscribed: RSS flat within 2 MB, last /clock = ticks x step, no overrun), then a bounded
# smoke run of each fuzz target (12 s each; cargo-fuzz 0.13.1 installed if missing, about a
# minute; no sanitizer, the toolchain being stable).
unshare -n bash -c '
  set -e
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  exec "$0" tests/bench/soak.py 1 --check
' "$venv/bin/python"
bash fuzz/run.sh 12
