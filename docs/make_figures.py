#!/usr/bin/env python3
"""Regenerate the figures in docs/figures from real closed-loop runs.

    unshare -n bash -c 'ip link set lo up; ip link set lo multicast on;
        ip route add 224.0.0.0/4 dev lo; .venv/bin/python docs/make_figures.py'

For each example (Otter autopilot, supply DP): start the simulator in lockstep with the
example's scenario, start tools/record.py on every topic, run the control law over
cyclonedds (the closed-loop tests' harness), paced so that the Python recorder keeps up
(unpaced lockstep runs at 100-400x real time, faster than it can write), stop the recorder,
plot the bag with tools/plot.py.
"""

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "py"))

import conftest  # noqa: E402,F401  (Cyclone pinned to loopback)
import loop_support as ls  # noqa: E402
from conftest import start_node  # noqa: E402

OUT = REPO / "docs" / "figures"
BAGS = Path(os.environ.get("BAG_DIR", "/tmp/vessel-sim-docs-bags"))


def recorded_start(name, ns, bag):
    """A `start` for the loop that also starts the recorder and waits until it listens."""
    procs = []

    def start(text, domain, peer):
        node = start_node(text, domain=domain, peer=peer)
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
        procs.append(subprocess.Popen(
            [sys.executable, str(REPO / "tools" / "record.py"), str(bag), "-a", "--storage", "mcap", "--use-sim-time"],
            env=env))
        deadline = time.monotonic() + 30
        while len(peer.remote("sub", f"rt{ns}/odom")) < 1:
            assert time.monotonic() < deadline, "recorder not subscribed"
            time.sleep(0.1)
        time.sleep(1.0)
        return node

    return start, procs


class Sim:
    """What the `sim` fixture is, outside pytest."""

    def __init__(self, start):
        self.start, self.nodes = start, []

    def __call__(self, text, domain, peer):
        node = self.start(text, domain, peer)
        self.nodes.append(node)
        return node


def run(kind):
    ns = {"otter": "/otter", "supply": "/supply"}[kind]
    bag = BAGS / kind
    subprocess.run(["rm", "-rf", str(bag)], check=True)
    bag.parent.mkdir(parents=True, exist_ok=True)
    start, procs = recorded_start(kind, ns, bag)
    sim = Sim(start)
    if kind == "otter":
        r = ls.otter_autopilot_loop(sim, heading_deg=60.0, speed_mps=1.5, max_speed_up=10.0)
        e = r.extra[r.t >= 45.0, 0]
        print(f"otter: RMS heading error after 45 s {math.degrees(math.sqrt((e ** 2).mean())):.2f} deg, "
              f"{r.speed_up:.0f}x real time")
        args = ["--heading-setpoint-deg", "60", "--speed-setpoint-mps", "1.5", "--namespace", "otter", "--thruster-names", "port", "starboard",
                "--title", "Otter autopilot, Hs 1.25 m, 8 m/s wind, 0.4 m/s current:"]
    else:
        r = ls.supply_dp_loop(sim, max_speed_up=40.0)
        d = (r.ned[:, 0] ** 2 + r.ned[:, 1] ** 2) ** 0.5
        print(f"supply: max position error after 120 s {d[r.t >= 120].max():.2f} m, {r.speed_up:.0f}x real time")
        args = ["--heading-setpoint-deg", "0", "--position-setpoint", "0", "0", "--namespace", "supply",
                "--title", "Supply DP, Hs 2.5 m, 10 m/s wind, 0.5 m/s current:"]
    for n in sim.nodes:
        n.stop()
    for p in procs:
        p.send_signal(signal.SIGINT)
        p.wait(30)
    out = OUT / kind
    subprocess.run([sys.executable, str(REPO / "tools" / "plot.py"), str(bag), "--out", str(out), "--dpi", "80", *args],
                   check=True)


if __name__ == "__main__":
    for kind in sys.argv[1:] or ["otter", "supply"]:
        run(kind)
