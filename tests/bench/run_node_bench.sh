#!/usr/bin/env bash
# The node benchmark inside a private network namespace with only loopback (as root).
# usage: tests/bench/run_node_bench.sh [DURATION_S]   (default 300 s of real time)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
py="${VESSEL_SIM_VENV:-$repo/.venv}/bin/python"
cargo build --release --manifest-path "$repo/Cargo.toml"
exec unshare -n bash -c '
  ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
  exec "$0" "$1" "$2"' "$py" "$repo/tests/bench/node_bench.py" "${1:-300}"
