#!/usr/bin/env bash
# The node benchmark inside a private network namespace with only loopback (as root).
# usage: tests/bench/run_node_bench.sh [DURATION_S [PRIORITY]]   (default 300 s of real time;
#        PRIORITY: the scenario's simulation.realtime_priority, SCHED_FIFO 1-99)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
py="${VESSEL_SIM_VENV:-$repo/.venv}/bin/python"
cargo build --release --manifest-path "$repo/Cargo.toml"
exec bash "$repo/tests/netns.sh" "$py" "$repo/tests/bench/node_bench.py" "${1:-300}" ${2:+"$2"}
