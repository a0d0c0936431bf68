"""Two controllers at once: the crossing encounter of examples/scenarios/otter_crossing.yaml,
each Otter steered by its own examples/otter_autopilot/node.py (real rclpy) in its own
namespace, one simulator in lockstep waiting for both. An observer node of the test's own
records both odometries and /diagnostics; the figures come from those messages alone."""

import math
import re
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from conftest import REPO, distro, next_domain, stamp_ns

DEEP = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
STAMP_LABEL = re.compile(r"stamp=(\d+)\.(\d{9})")
SETPOINTS = {"alpha": 130.0, "bravo": 0.0}  # NED heading, deg: alpha gives way to starboard


def heading_ned_deg(q):
    yaw_enu = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return math.degrees(math.pi / 2.0 - yaw_enu)


def wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


def test_two_autopilots_pass_clear_in_a_crossing_in_lockstep(sim, ros, example):
    domain = next_domain()
    node = sim((REPO / "examples/scenarios/otter_crossing.yaml").read_text(), domain=domain)
    peer = ros(domain, name="observer")
    odom = {n: [] for n in SETPOINTS}
    commands = {n: [] for n in SETPOINTS}
    diagnostics = []
    for n in SETPOINTS:
        peer.node.create_subscription(Odometry, f"/{n}/odom", odom[n].append, DEEP)
        peer.node.create_subscription(Float64MultiArray, f"/{n}/thrusters/cmd", commands[n].append, DEEP)
    peer.node.create_subscription(DiagnosticArray, "/diagnostics", diagnostics.append, DEEP)
    peer.spin_until(lambda: all(odom.values()), timeout=20.0, what="both odometries")
    controllers = [
        example("otter_autopilot/node.py", "-r", f"__ns:=/{n}", "-r", f"__node:={n}_autopilot",
                "-p", f"heading_deg:={h}", "-p", "speed_mps:=1.5", "-p", "use_sim_time:=true", domain=domain)
        for n, h in SETPOINTS.items()
    ]
    t_wall = time.monotonic()
    while node.alive():
        peer.executor.spin_once(timeout_sec=0.002)
        assert time.monotonic() - t_wall < 600.0, "the crossing did not finish within 600 s"
    wall_s = time.monotonic() - t_wall
    peer.spin_for(1.0)
    for c in controllers:
        rc = c.stop()
        assert rc == 0 and "Traceback" not in c.log(), c.log()[-3000:]

    series = {}
    for n, msgs in odom.items():
        by_stamp = {}
        for o in msgs:
            by_stamp.setdefault(stamp_ns(o.header.stamp), o)
        series[n] = by_stamp
    common = sorted(set(series["alpha"]) & set(series["bravo"]))
    t = np.array([(k - common[0]) * 1e-9 for k in common])
    # Every published tick (20 Hz) of the 90 s run was seen, for both, and each answered.
    assert len(common) >= 0.99 * (90 * 20 + 1), len(common)
    for n in SETPOINTS:
        stamps = set()
        for c in commands[n]:
            m = STAMP_LABEL.fullmatch(c.layout.dim[0].label)
            stamps.add(int(m.group(1)) * 1_000_000_000 + int(m.group(2)))
        assert len(stamps) >= 0.95 * len(common), f"{n}: {len(stamps)} answers for {len(common)} ticks"
    pos = {n: np.array([(series[n][k].pose.pose.position.x, series[n][k].pose.pose.position.y) for k in common])
           for n in SETPOINTS}
    dist = np.hypot(*(pos["alpha"] - pos["bravo"]).T)
    figures = []
    for n, h in SETPOINTS.items():
        err = np.array([wrap_deg(heading_ned_deg(series[n][k].pose.pose.orientation) - h) for k in common])
        settled = t >= 45.0
        rms = math.sqrt(np.mean(err[settled] ** 2))
        figures.append(f"{n} RMS heading error {rms:.2f} deg (mean {err[settled].mean():.2f}, after 60 s "
                       f"{math.sqrt(np.mean(err[t >= 60.0] ** 2)):.2f})")
        # The single Otter's bound (tests/py/test_closed_loop_otter_vessels.py: 1.3 deg on a
        # 60 deg course, waves from 30 deg) widened for beam seas: alpha's 130 deg course
        # takes the waves from 30 deg on the beam (measured 1.97 deg, bravo's 1.24 deg).
        assert rms < 3.0, f"{n}: RMS heading error {rms:.3f} deg"
        assert abs(err[settled].mean()) < 0.5, f"{n}: mean heading error {err[settled].mean():.3f} deg"
    assert abs(wrap_deg(heading_ned_deg(series["alpha"][common[0]].pose.pose.orientation) - 90.0)) < 1.0
    # On the first courses they would have met at the origin; the give-way turn keeps them
    # apart (closest approach by the odometry, and no hull overlap by the simulator's count).
    k = int(np.argmin(dist))
    figures.append(f"closest {dist[k]:.1f} m at t = {t[k]:.1f} s")
    assert dist.min() > 20.0, figures
    assert pos["alpha"][-1][0] > 0.0 and pos["bravo"][-1][1] > 0.0, "both went on past the crossing point"
    last = diagnostics[-1]
    values = {s.name.rsplit(" ", 1)[-1]: {kv.key: kv.value for kv in s.values} for s in last.status}
    assert values["loop"]["hull_overlaps"] == "0"
    assert values["alpha"]["lockstep_timeouts"] == values["bravo"]["lockstep_timeouts"] == "0"
    print(f"{distro()} lockstep crossing: {'; '.join(figures)}; 90 s simulated in {wall_s:.1f} s wall")
