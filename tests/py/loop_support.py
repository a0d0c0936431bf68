"""Support for the loop engineer's tests: paths, plants for the control-law tests, and the
closed-loop harness over cyclonedds (a controller that runs the examples' control laws)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
TOOLS = REPO / "tools"
for p in (EXAMPLES, TOOLS):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))


def shared_dir() -> Path:
    """VESSEL_SIM_SHARED, else <repo>/../shared, else /work/shared."""
    env = os.environ.get("VESSEL_SIM_SHARED")
    if env:
        return Path(env)
    beside = REPO.parent / "shared"
    if beside.is_dir():
        return beside
    return Path("/work/shared")


def rk4(f, x, dt):
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


# ---------------------------------------------------------------- closed loop over DDS

def stamp_s(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


class TickInputs:
    """Groups the simulator's samples by header stamp, so that a controller answers tick k
    with tick k's odometry *and* tick k's other inputs (e.g. the wind wrench), whatever order
    DDS delivers them in: the controller's input is then a function of the tick alone."""

    def __init__(self, readers: dict):
        self.readers = readers  # name -> DataReader of a stamped type
        self._pending: dict[int, dict] = {}

    def poll(self):
        """Complete ticks (stamp_ns, {name: sample}) in stamp order."""
        for name, reader in self.readers.items():
            for s in reader.take(N=1000):
                ns = s.header.stamp.sec * 1_000_000_000 + s.header.stamp.nanosec
                self._pending.setdefault(ns, {})[name] = s
        done = sorted(k for k, v in self._pending.items() if len(v) == len(self.readers))
        out = [(k, self._pending.pop(k)) for k in done]
        # A tick whose partner never came is dropped once a later tick completes.
        if done:
            for k in [k for k in self._pending if k < done[-1]]:
                del self._pending[k]
        return out


def odom_to_ned(odom):
    import marine_frames

    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    lin, ang = odom.twist.twist.linear, odom.twist.twist.angular
    conv = marine_frames.state_from_ned_frd if odom.header.frame_id.endswith("_ned") else marine_frames.state_from_enu_flu
    return conv((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))
