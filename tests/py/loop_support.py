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
