#!/usr/bin/env bash
# The soak inside a private network namespace with only loopback (as root).
# usage: tests/bench/run_soak.sh [SIM_HOURS [--check]]   (default 24 h of simulated time)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
py="${VESSEL_SIM_VENV:-$repo/.venv}/bin/python"
cargo build --release --manifest-path "$repo/Cargo.toml"
exec bash "$repo/tests/netns.sh" "$py" "$repo/tests/bench/soak.py" "${1:-24}" ${2:+"$2"}
