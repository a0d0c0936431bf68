"""The three example controllers (examples/*/node.py) run as docs/controllers.md runs them, with real
rclpy, against the simulator on its example scenarios: in lockstep, and in real time (the same
scenario with `simulation.mode: realtime`). The thresholds are those of the cyclonedds
closed-loop tests (tests/py/test_closed_loop_*.py, the examples' control laws over another
transport), in both modes; the REMUS loop is tested here only. An observer node of the test's own records odometry, the
controller's commands and the wind load, and the figures are computed from those messages
alone (heading and depth from the odometry quaternion and position, REP 103 -> NED here)."""

import dataclasses
import math
import re
import signal
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import pytest
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from conftest import REPO, distro, next_domain, stamp_ns

sys.path.insert(0, str(REPO / "tests" / "py"))
from loop_support import scenario  # noqa: E402

# Deep enough that the observer never drops a sample it was sent.
DEEP = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
STAMP_LABEL = re.compile(r"stamp=(\d+)\.(\d{9})")


def label_stamp_ns(msg):
    m = STAMP_LABEL.fullmatch(msg.layout.dim[0].label)
    assert m, f"command without a stamp label: {msg.layout.dim[0].label!r}"
    return int(m.group(1)) * 1_000_000_000 + int(m.group(2))


def heading_ned_rad(q):
    """NED heading (clockwise from North) from an ENU/FLU orientation quaternion."""
    yaw_enu = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return math.pi / 2.0 - yaw_enu


def wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


@dataclass
class Example:
    name: str  # examples/<name>/node.py and examples/scenarios/<name>.yaml
    namespace: str
    ros_args: tuple  # as docs/controllers.md passes them
    command_type: type
    command_topic: str
    settled_s: float  # after the first command
    realtime_duration_s: float  # a shorter run in real time: the first command comes ~1-2 s in
    wind: bool = False
    realtime_settled_s: float = None  # settling in real time, if shorter (default: settled_s)


EXAMPLES = {
    "otter_autopilot": Example(
        "otter_autopilot", "/otter",
        ("-r", "__ns:=/otter", "-p", "heading_deg:=60.0", "-p", "speed_mps:=1.5", "-p", "use_sim_time:=true"),
        Float64MultiArray, "thrusters/cmd", settled_s=45.0, realtime_duration_s=80.0),
    "supply_dp": Example(
        "supply_dp", "/supply",
        ("-r", "__ns:=/supply", "-p", "north_m:=0.0", "-p", "east_m:=0.0", "-p", "heading_deg:=0.0",
         "-p", "use_sim_time:=true"),
        WrenchStamped, "cmd_wrench_stamped", settled_s=120.0, realtime_duration_s=110.0, wind=True,
        realtime_settled_s=60.0),
    "remus_autopilot": Example(
        "remus_autopilot", "/remus",
        ("-r", "__ns:=/remus", "-p", "depth_m:=15.0", "-p", "heading_deg:=90.0", "-p", "use_sim_time:=true"),
        Float64MultiArray, "fins/cmd", settled_s=60.0, realtime_duration_s=95.0),
}


@dataclass
class Observed:
    odom: list = field(default_factory=list)
    commands: list = field(default_factory=list)
    wind: list = field(default_factory=list)

    def command_stamps_ns(self):
        return [stamp_ns(c.header.stamp) if isinstance(c, WrenchStamped) else label_stamp_ns(c) for c in self.commands]


class Loop:
    """One simulator, one example node, one observer, on a domain of their own."""

    def __init__(self, sim, ros, example, ex: Example, mode):
        domain = next_domain()
        values = {} if mode == "lockstep" else {"mode": "realtime", "duration_s": ex.realtime_duration_s}
        if mode == "realtime" and ex.realtime_settled_s is not None:
            ex = dataclasses.replace(ex, settled_s=ex.realtime_settled_s)
        self.ex, self.mode = ex, mode
        self.sim = sim(scenario(ex.name, **values), domain=domain)
        self.peer = ros(domain, name="observer")
        self.seen = Observed()
        ns = ex.namespace
        self.peer.node.create_subscription(Odometry, f"{ns}/odom", self.seen.odom.append, DEEP)
        self.peer.node.create_subscription(ex.command_type, f"{ns}/{ex.command_topic}", self.seen.commands.append, DEEP)
        if ex.wind:
            self.peer.node.create_subscription(WrenchStamped, f"{ns}/wrench/wind", self.seen.wind.append, DEEP)
        # The observer hears the simulator before the controller starts (lockstep offers tick
        # 0 until the first answer), so it sees the whole run.
        self.peer.spin_until(lambda: self.seen.odom, timeout=20.0, what=f"{ns}/odom")
        self.controller = example(f"{ex.name}/node.py", *ex.ros_args, domain=domain)

    def spin(self):
        self.peer.executor.spin_once(timeout_sec=0.002)

    def finished(self):
        return not self.sim.alive()

    def close(self):
        self.peer.spin_for(1.0)  # what the last ticks left in flight
        self.sim.wait(5.0)
        rc = self.controller.stop(signal.SIGINT)
        log = self.controller.log()
        assert rc == 0 and "Traceback" not in log, f"{self.ex.name} ended with {rc}:\n{log[-3000:]}"


def run_loops(sim, ros, example, names, mode, timeout_s):
    loops = [Loop(sim, ros, example, EXAMPLES[n], mode) for n in names]
    t_wall = time.monotonic()
    deadline = t_wall + timeout_s
    while not all(lp.finished() for lp in loops):
        for lp in loops:
            lp.spin()
        assert time.monotonic() < deadline, f"{mode} loops {names} not finished within {timeout_s} s"
    wall_s = time.monotonic() - t_wall
    for lp in loops:
        lp.close()
    return loops, wall_s


def _series(loop):
    """Time from the run's start (s), and the odometry rows after it, in stamp order. In
    lockstep the run starts at tick 0, which the node offers until the controller's first
    answer (the observer, matched to the node before the controller starts, sees it; it may
    match the controller's command writer a little later and miss its first commands). In
    real time it starts at the first command."""
    seen = loop.seen
    assert seen.commands, f"{loop.ex.name}: no command"
    first_command = min(loop.seen.command_stamps_ns())
    # Lockstep offers tick 0 again until the first answer: one sample per stamp.
    by_stamp = {}
    for o in seen.odom:
        by_stamp.setdefault(stamp_ns(o.header.stamp), o)
    t0 = min(by_stamp) if loop.mode == "lockstep" else first_command
    odom = [by_stamp[k] for k in sorted(by_stamp) if k >= t0]
    loop.first_command_s = (first_command - min(by_stamp)) * 1e-9
    loop.t0_ns = t0
    t = np.array([(stamp_ns(o.header.stamp) - t0) * 1e-9 for o in odom])
    return t, odom, t0


def _completeness(loop, t, rate_hz):
    """Every published tick was observed, and answered once from the first command the
    observer saw (lockstep: exactly; real time: all but a few the controller answered after
    the next tick)."""
    n_expected = int(round(t[-1] * rate_hz)) + 1
    stamps = loop.seen.command_stamps_ns()
    first_s = (min(stamps) - loop.t0_ns) * 1e-9
    n_answers = int(round((t[-1] - first_s) * rate_hz)) + 1
    assert first_s < 0.2 * t[-1], f"the first command seen came {first_s:.1f} s into a {t[-1]:.0f} s run"
    assert len(t) >= 0.99 * n_expected, f"observed {len(t)} of {n_expected} ticks"
    assert len(set(stamps)) >= 0.95 * n_answers, f"{len(set(stamps))} commands for {n_answers} ticks"
    assert np.all(np.diff(t) > 0)


def check_otter(loop, rate_hz=20.0):
    t, odom, _ = _series(loop)
    _completeness(loop, t, rate_hz)
    err = np.array([wrap_deg(math.degrees(heading_ned_rad(o.pose.pose.orientation)) - 60.0) for o in odom])
    u = np.array([o.twist.twist.linear.x for o in odom])
    # It really had to turn: the heading the observer saw before the controller started (in
    # real time the observer may match the controller's writer late and miss its first
    # commands, by when the craft has turned part of the way).
    start = wrap_deg(math.degrees(heading_ned_rad(loop.seen.odom[0].pose.pose.orientation)) - 60.0)
    assert abs(start) > 50.0, f"heading error {start:.1f} deg before the controller started"
    settled = t >= loop.ex.settled_s
    rms = math.sqrt(np.mean(err[settled] ** 2))
    # tests/py/test_closed_loop_otter_vessels.py's bound for otter_consistent.
    assert rms < 1.3, f"RMS heading error {rms:.3f} deg"
    assert abs(u[settled].mean() - 1.5) < 0.1, f"mean surge {u[settled].mean():.3f} m/s"
    return f"RMS heading error {rms:.3f} deg after {loop.ex.settled_s:.0f} s, mean surge {u[settled].mean():.3f} m/s"


def check_supply(loop, rate_hz=5.0):
    t, odom, t0 = _series(loop)
    _completeness(loop, t, rate_hz)
    north = np.array([o.pose.pose.position.y for o in odom])
    east = np.array([o.pose.pose.position.x for o in odom])
    psi = np.array([wrap_deg(math.degrees(heading_ned_rad(o.pose.pose.orientation))) for o in odom])
    dist = np.hypot(north, east)
    settled = t >= loop.ex.settled_s
    wind_y = np.array([abs(w.wrench.force.y) for w in loop.seen.wind if stamp_ns(w.header.stamp) >= t0])
    assert wind_y.mean() > 1e4, "the wind does push"
    assert dist.max() > 0.05, "the vessel moved"
    assert dist[settled].max() < 2.0, f"max distance {dist[settled].max():.3f} m"
    assert np.abs(psi[settled]).max() < 2.0, f"max heading error {np.abs(psi[settled]).max():.3f} deg"
    return (f"max distance {dist[settled].max():.3f} m after {loop.ex.settled_s:.0f} s, "
            f"max heading error {np.abs(psi[settled]).max():.3f} deg")


def check_remus(loop, rate_hz=20.0):
    t, odom, _ = _series(loop)
    _completeness(loop, t, rate_hz)
    err = np.array([wrap_deg(math.degrees(heading_ned_rad(o.pose.pose.orientation)) - 90.0) for o in odom])
    depth = np.array([-o.pose.pose.position.z for o in odom])
    fins = np.array([list(c.data) for c in loop.seen.commands])
    # It had to turn and dive (in real time it ran on neutral fins while the node started).
    limits = (80.0, 0.1) if loop.mode == "lockstep" else (60.0, 1.0)
    assert abs(err[0]) > limits[0] and abs(depth[0] - 10.0) < limits[1], (err[0], depth[0])
    settled = t >= loop.ex.settled_s
    rms_head = math.sqrt(np.mean(err[settled] ** 2))
    rms_depth = math.sqrt(np.mean((depth[settled] - 15.0) ** 2))
    # The bounds of the cyclonedds loop this test replaced (reached then: 3.8e-5 deg, 0.0171 m,
    # 0.52 m; now, with the hull's lift: 3.3e-5 deg, < 1e-4 m, 0.59 m), with room for a
    # changed environment draw and for real time's command latency.
    assert rms_head < 1e-3, f"RMS heading error {rms_head:.2e} deg"
    assert rms_depth < 0.025, f"RMS depth error {rms_depth:.4f} m"
    overshoot = depth.max() - 15.0
    assert 0.0 < overshoot < 0.7, f"depth overshoot {overshoot:.3f} m"
    # The fins did the steering: both used, within their 15 deg limit. The observer may match
    # the controller's writer late (up to a fifth into the run, _completeness) and miss the
    # dive's stern-plane peak: from 0 / 10 / 24 s on, the largest stern-plane command is 15 /
    # 0.44 / 0.15 deg, so its bound is what trimming at depth still needs.
    assert np.degrees(np.abs(fins[:, 0]).max()) > 5.0 and np.degrees(np.abs(fins[:, 1]).max()) > 0.1
    assert np.abs(fins).max() <= math.radians(15.0) + 1e-12
    return (f"RMS heading error {rms_head:.2e} deg, RMS depth error {rms_depth:.4f} m after {loop.ex.settled_s:.0f} s, "
            f"depth overshoot {overshoot:.3f} m")


CHECKS = {"otter_autopilot": check_otter, "supply_dp": check_supply, "remus_autopilot": check_remus}


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_example_node_closes_its_loop_in_lockstep(sim, ros, example, name):
    (loop,), wall_s = run_loops(sim, ros, example, [name], "lockstep", timeout_s=600.0)
    figures = CHECKS[name](loop)
    summary = loop.sim.summary()
    print(f"{distro()} lockstep {name}: {figures}; {summary.get('sim_time_s')} s simulated in {wall_s:.1f} s wall")
    assert summary.get("lockstep_timeouts") == 0, summary


def test_example_nodes_close_their_loops_in_real_time(sim, ros, example):
    # All three at once, each on its own simulator and domain: real time costs wall time, not CPU.
    loops, wall_s = run_loops(sim, ros, example, list(EXAMPLES), "realtime", timeout_s=300.0)
    failures = []
    for lp in loops:
        try:
            figures = CHECKS[lp.ex.name](lp)
        except AssertionError as e:
            failures.append(f"{lp.ex.name}: {e}")
            continue
        s = lp.sim.summary()
        print(f"{distro()} real time {lp.ex.name}: {figures}; first command {lp.first_command_s:.1f} s after "
              f"start-up, real-time factor {s.get('real_time_factor')}, "
              f"{s.get('overruns')} overruns of {s.get('ticks')} ticks")
        assert s.get("mode") == "realtime" and abs(s.get("real_time_factor") - 1.0) < 0.02, s
    assert not failures, failures
