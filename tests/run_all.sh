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

# Each phase's start, with the time since the script began, so that a log shows where the
# minutes go.
phase() { echo "== run_all.sh at $((SECONDS / 60)) min $((SECONDS % 60)) s: $*"; }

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
# cargo-fuzz (pinned) for the fuzz targets, compiled beside the builds where it is missing.
fuzz_install_log="$(mktemp)"
(cargo fuzz --version >/dev/null 2>&1 || cargo install -q cargo-fuzz --version 0.13.1 --locked) \
  >"$fuzz_install_log" 2>&1 &
fuzz_install_pid=$!

# The release build, then the test binaries. (One `cargo test --no-run` for both costs more:
# the dev-dependencies unify other features into the shared crates, which the builds without
# them below then compile again.)
phase "release build"
cargo build --release --locked
phase "test build"
cargo test --release --locked --no-run
# The Humble build (24-byte GIDs), tested below. In the same target dir, so that only
# ros2-client and this crate are compiled again; its binary is kept as target/humble/vessel-sim
# and the default (Jazzy) build is put back in place (fresh: nothing is compiled).
phase "Humble build"
cargo build --release --locked --no-default-features --features ros,humble
mkdir -p target/humble
cp target/release/vessel-sim target/humble/vessel-sim
cargo build --release --locked
# The fuzz targets (cargo-fuzz, no sanitizer, 16 codegen units: a quicker build), smoke-run at
# the end.
export FUZZ_CODEGEN_UNITS=16
phase "fuzz build"
if ! wait "$fuzz_install_pid"; then
  cat "$fuzz_install_log" >&2
  echo "run_all.sh: installing cargo-fuzz failed" >&2
  exit 1
fi
rm -f "$fuzz_install_log"
bash fuzz/run.sh --build-only
phase "waiting for the Python installs"
if ! wait "$install_pid"; then
  cat "$install_log" >&2
  echo "run_all.sh: installing the Python peers failed" >&2
  exit 1
fi
rm -f "$install_log"

# Every phase from here on runs; the script fails at the end if any failed.
rc=0
phase "Rust tests"
cargo test --release --locked --no-fail-fast || rc=1

if [ "$(id -u)" -ne 0 ]; then
  echo "run_all.sh: the DDS tests need root for 'unshare -n' (a private network namespace)" >&2
  exit 1
fi
# Everything DDS runs in a namespace that has only loopback (tests/netns.sh): nothing reaches
# a real network.
# A sweep as a real Slurm job array (slurmctld, slurmd and munge from Debian's packages,
# installed where missing), one task requeued part-way, the merge against one machine's run.
phase "Slurm job array"
bash tests/cluster/test_slurm_array.sh || rc=1
phase "tests/py"
bash tests/netns.sh "$venv/bin/python" -m pytest -q -p no:cacheprovider --durations=15 tests/py "$@" || rc=1
# The rclpy tests of every distribution, side by side.
phase "tests/rclpy: $rclpy_distros"
bash tests/netns.sh bash tests/rclpy/run.sh $rclpy_distros || rc=1

# The Humble binary built above: a subset of the DDS tests against it, which also checks that
# the GIDs on the wire are Humble's (test_node_distro.py).
phase "Humble subset"
VESSEL_SIM_BIN="$repo/target/humble/vessel-sim" VESSEL_SIM_DISTRO=humble bash tests/netns.sh \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider tests/py/test_node_distro.py tests/py/test_node_raw_cdr.py \
  tests/py/test_node_topics.py tests/py/test_node_services.py tests/py/test_node_params.py tests/py/test_node_loads.py \
  || rc=1

# Hardening: a short soak (one simulated hour in as_fast_as_possible with every topic
# subscribed: RSS flat within 2 MB, last /clock = ticks x step, no overrun), then a bounded
# smoke run of each fuzz target (12 s each).
phase "soak"
bash tests/netns.sh "$venv/bin/python" tests/bench/soak.py 1 --check || rc=1
phase "fuzz smoke"
bash fuzz/run.sh 12 || rc=1
phase "done, exit $rc"
exit $rc
