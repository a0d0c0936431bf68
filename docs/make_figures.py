#!/usr/bin/env python3
"""Regenerate the figures in docs/figures from real closed-loop runs.

    bash tests/netns.sh .venv/bin/python docs/make_figures.py

For each example (Otter autopilot, supply DP): start the simulator in lockstep with the
example's scenario, recording its own bag (`vessel-sim run --record`: what it publishes and
the commands it receives, on the simulation clock), run the control law over cyclonedds
(the closed-loop tests' harness), stop the node, plot the bag with tools/plot.py.
"""

import math
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "py"))

import conftest  # noqa: E402,F401  (Cyclone pinned to loopback)
import loop_support as ls  # noqa: E402
from conftest import start_node  # noqa: E402

OUT = REPO / "docs" / "figures"
BAGS = Path(os.environ.get("BAG_DIR", "/tmp/vessel-sim-docs-bags"))


def recorded_start(bag):
    """A `start` for the loop whose node records its own bag to `bag`."""

    def start(text, domain, peer):
        return start_node(text, domain=domain, peer=peer, extra_args=["--record", str(bag)])

    return start


class Sim:
    """What the `sim` fixture is, outside pytest."""

    def __init__(self, start):
        self.start, self.nodes = start, []

    def __call__(self, text, domain, peer):
        node = self.start(text, domain, peer)
        self.nodes.append(node)
        return node


def run(kind):
    bag = BAGS / f"{kind}.mcap"
    bag.parent.mkdir(parents=True, exist_ok=True)
    bag.unlink(missing_ok=True)
    sim = Sim(recorded_start(bag))
    if kind == "otter":
        r = ls.otter_autopilot_loop(sim, heading_deg=60.0, speed_mps=1.5)
        e = r.extra[r.t >= 45.0, 0]
        print(f"otter: RMS heading error after 45 s {math.degrees(math.sqrt((e ** 2).mean())):.2f} deg, "
              f"{r.speed_up:.0f}x real time")
        args = ["--heading-setpoint-deg", "60", "--speed-setpoint-mps", "1.5", "--namespace", "otter", "--thruster-names", "port", "starboard",
                "--title", "Otter autopilot, Hs 1.25 m, 8 m/s wind, 0.4 m/s current:"]
    else:
        r = ls.supply_dp_loop(sim)
        d = (r.ned[:, 0] ** 2 + r.ned[:, 1] ** 2) ** 0.5
        print(f"supply: max position error after 120 s {d[r.t >= 120].max():.2f} m, {r.speed_up:.0f}x real time")
        args = ["--heading-setpoint-deg", "0", "--position-setpoint", "0", "0", "--namespace", "supply",
                "--title", "Supply DP, Hs 2.5 m, 10 m/s wind, 0.5 m/s current:"]
    for n in sim.nodes:
        n.stop()
    out = OUT / kind
    subprocess.run([sys.executable, str(REPO / "tools" / "plot.py"), str(bag), "--out", str(out), "--dpi", "80", *args],
                   check=True)


if __name__ == "__main__":
    for kind in sys.argv[1:] or ["otter", "supply"]:
        run(kind)
