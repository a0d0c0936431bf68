#!/usr/bin/env bash
# The command flood benchmark inside a private network namespace with only loopback (as root).
# usage: tests/bench/run_flood.sh [RATE [PHASE_S [CYCLES [REALTIME_PRIORITY]]]]
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
py="${VESSEL_SIM_VENV:-$repo/.venv}/bin/python"
cargo build --release --manifest-path "$repo/Cargo.toml"
exec bash "$repo/tests/netns.sh" "$py" "$repo/tests/bench/flood.py" "$@"
