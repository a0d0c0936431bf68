#!/usr/bin/env bash
# The repository as a ROS 2 package in a colcon workspace, on a machine without ROS: installs
# colcon with colcon-ros-cargo (build type ament_cargo) into a venv of its own and
# cargo-ament-build (crates.io) if missing, links the repository into WORKSPACE/src, builds
# with `colcon build --cargo-args --release --features ros`, then finds the executable the way
# `ros2 run vessel-sim vessel-sim` does (the ament index on AMENT_PREFIX_PATH, then
# lib/<package>/<executable>, with ament_index_python from .venv-jazzy) and runs it (`check`
# of an installed example scenario), and finds the launch file in the package's share.
#   bash tools/colcon_check.sh [WORKSPACE]      (default: a new temporary folder)
# colcon-ros-cargo builds into WORKSPACE/build/<package>: linked to this repository's target/,
# so a tree already built with `cargo build --release` only relinks (seconds to 2 minutes);
# the first cargo-ament-build install takes about 2 minutes.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
ws="${1:-$(mktemp -d /tmp/vessel-sim-colcon.XXXXXX)}"
mkdir -p "$ws/src" "$ws/build"
if [ ! -x "$ws/.colcon-venv/bin/colcon" ]; then
  python3 -m venv "$ws/.colcon-venv"
  "$ws/.colcon-venv/bin/pip" install -q colcon-core==0.21.3 colcon-ros==0.5.0 colcon-cargo==0.2.0 colcon-ros-cargo==0.2.0
fi
command -v cargo-ament-build >/dev/null || cargo install cargo-ament-build --version 0.1.11 --locked
ln -sfn "$repo" "$ws/src/vessel-sim"
ln -sfn "$repo/target" "$ws/build/vessel-sim"
(cd "$ws" && PATH="$ws/.colcon-venv/bin:$PATH" colcon build --cargo-args --release --features ros >"$ws/colcon.log" 2>&1) \
  || { tail -30 "$ws/colcon.log"; exit 1; }
set +u
# shellcheck disable=SC1091
. "$ws/install/setup.sh"
set -u
"$repo/.venv-jazzy/bin/python" - <<'PY'
import os, pathlib, subprocess
from ament_index_python.packages import get_package_prefix, get_package_share_directory

prefix = pathlib.Path(get_package_prefix("vessel-sim"))
exe = prefix / "lib" / "vessel-sim" / "vessel-sim"
share = pathlib.Path(get_package_share_directory("vessel-sim"))
assert exe.is_file() and os.access(exe, os.X_OK), exe
assert (share / "launch" / "vessel_sim.launch.py").is_file() and (share / "package.xml").is_file()
out = subprocess.run([str(exe), "check", str(share / "examples" / "scenarios" / "otter_autopilot.yaml")],
                     capture_output=True, text=True, check=True).stdout
assert out.strip().endswith("ok"), out
print(f"ros2 run vessel-sim vessel-sim -> {exe}\nlaunch file -> {share / 'launch' / 'vessel_sim.launch.py'}\n{out.strip()}")
PY
echo "colcon build OK in $ws"
