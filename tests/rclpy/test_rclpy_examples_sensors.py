"""The Otter and REMUS example nodes on their sensors (`use_sensors:=true`) instead of the
ground truth, in lockstep on their example scenarios, as the README runs them. The
thresholds hold against the ground truth (`odom`, recorded by an observer of the test's own);
beside it the test prints the error the controller believed it had (from the node's own
`estimate`) and the estimation error (estimate against truth at the same stamp). Three runs
at once, each on its own simulator and domain: the Otter on ENU/FLU and on NED/FRD, the REMUS."""

import dataclasses
import math
import re
import sys
import time

import numpy as np
from nav_msgs.msg import Odometry

from conftest import REPO, distro, next_domain, stamp_ns
from test_rclpy_examples import DEEP, EXAMPLES, Loop, Observed, heading_ned_rad, wrap_deg

sys.path.insert(0, str(REPO / "tests" / "py"))
from loop_support import scenario  # noqa: E402

SENSOR_ARGS = {
    # The example scenario's origin and declination (Trondheimsfjorden, 3.9 deg East).
    "otter_autopilot": ("-p", "use_sensors:=true", "-p", "declination_deg:=3.9",
                        "-p", "origin_lat_deg:=63.44", "-p", "origin_lon_deg:=10.40"),
    "remus_autopilot": ("-p", "use_sensors:=true"),
}


class SensorLoop(Loop):
    """A `Loop` whose controller runs on the sensors, its estimate recorded as well; with
    `ned`, simulator and controller on `ned_frd` / `frames:=ned`."""

    def __init__(self, sim, ros, example, name, ned=False, **values):
        ex = EXAMPLES[name]
        args = ex.ros_args + SENSOR_ARGS[name]
        text = scenario(name, **values)
        if ned:
            text = text.replace("\nros:\n", "\nros:\n  frames: ned_frd\n", 1)
            args += ("-p", "frames:=ned")
        self.ex, self.mode, self.ned = dataclasses.replace(ex, ros_args=args), "lockstep", ned
        domain = next_domain()
        self.sim_scenario = text
        self.sim = sim(text, domain=domain)
        self.peer = ros(domain, name="observer")
        self.seen = Observed()
        self.estimates = []
        ns = ex.namespace
        self.peer.node.create_subscription(Odometry, f"{ns}/odom", self.seen.odom.append, DEEP)
        self.peer.node.create_subscription(Odometry, f"{ns}/estimate", self.estimates.append, DEEP)
        self.peer.spin_until(lambda: self.seen.odom, timeout=20.0, what=f"{ns}/odom")
        self.controller = example(f"{ex.name}/node.py", *self.ex.ros_args, domain=domain)

    def close(self):
        # One Python observer for three fast lockstep runs falls seconds behind on a loaded
        # machine; what it has not taken waits in its DDS reader (depth 5000): take it all.
        deadline = time.monotonic() + 60.0
        seen = -1
        quiet_since = time.monotonic()
        while time.monotonic() - quiet_since < 1.0:
            assert time.monotonic() < deadline, f"{self.ex.name}: the observer still taking after 60 s"
            self.peer.executor.spin_once(timeout_sec=0.05)
            n = len(self.seen.odom) + len(self.estimates)
            if n != seen:
                seen, quiet_since = n, time.monotonic()
        super().close()

    def heading_deg(self, odometry):
        """NED heading of an odometry message in this loop's convention."""
        q = odometry.pose.pose.orientation
        if self.ned:
            return math.degrees(math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z)))
        return math.degrees(heading_ned_rad(q))

    def depth_m(self, odometry):
        z = odometry.pose.pose.position.z
        return z if self.ned else -z


def _settled(loop):
    """(t, truth odometry, estimate) per tick after settling, t from tick 0 (which lockstep
    offers until the first answer, so the observer has it and the controller answers it
    first), and the odometry from tick 0."""
    by_stamp = {}
    for o in loop.seen.odom:
        by_stamp.setdefault(stamp_ns(o.header.stamp), o)
    t0 = min(by_stamp)
    odom = [by_stamp[k] for k in sorted(by_stamp)]
    t = np.array([(k - t0) * 1e-9 for k in sorted(by_stamp)])
    # Every tick of the whole run observed (that each was answered: no lockstep timeout).
    duration_s = float(re.search(r"duration_s: *([0-9.]+)", loop.sim_scenario).group(1))
    assert abs(t[-1] - duration_s) < 1e-9 and len(t) == round(duration_s * 20.0) + 1, (t[-1], len(t))
    est = {stamp_ns(e.header.stamp): e for e in loop.estimates}
    rows = [(ti, o, est.get(stamp_ns(o.header.stamp))) for ti, o in zip(t, odom) if ti >= loop.ex.settled_s]
    missing = sum(e is None for *_, e in rows)
    assert missing == 0, f"{missing} ticks of {len(rows)} without an estimate"
    return rows, odom


def rms(x):
    return math.sqrt(float(np.mean(np.square(x))))


def check_otter(loop):
    rows, odom = _settled(loop)
    psi_d = 60.0
    truth = np.array([wrap_deg(loop.heading_deg(o) - psi_d) for _, o, _ in rows])
    believed = np.array([wrap_deg(loop.heading_deg(e) - psi_d) for *_, e in rows])
    u_truth = np.array([o.twist.twist.linear.x for _, o, _ in rows])
    u_est = np.array([e.twist.twist.linear.x for *_, e in rows])
    # Horizontal position of CO (either convention: the distance is the same).
    pos_err = np.array([math.hypot(e.pose.pose.position.x - o.pose.pose.position.x,
                                   e.pose.pose.position.y - o.pose.pose.position.y) for _, o, e in rows])
    travelled = math.hypot(odom[-1].pose.pose.position.x, odom[-1].pose.pose.position.y)
    first = wrap_deg(loop.heading_deg(odom[0]) - psi_d)
    assert abs(first) > 50.0, "it really had to turn"
    figures = (f"RMS heading error on truth {rms(truth):.3f} deg, on its estimate {rms(believed):.3f} deg, "
               f"estimation error {rms(wrap_deg(believed - truth)):.3f} deg RMS (mean {np.mean(believed - truth):+.3f}); "
               f"mean surge {u_truth.mean():.3f} m/s (estimate {u_est.mean():.3f}, error {rms(u_est - u_truth):.3f} RMS); "
               f"position error {rms(pos_err):.2f} m RMS, {pos_err.max():.2f} m max over {travelled:.0f} m")
    assert rms(truth) < 2.0, figures
    assert abs(u_truth.mean() - 1.5) < 0.1, figures
    # The filter follows the truth: a compass sign, a declination or a gyro sign wrong
    # gives degrees here.
    assert rms(wrap_deg(believed - truth)) < 0.5, figures
    # The receiver's error (1.27 m per axis: 0.4 m white, 1.2 m Gauss-Markov) is what remains.
    assert travelled > 150.0 and rms(pos_err) < 5.0, figures
    return figures


def check_remus(loop):
    rows, odom = _settled(loop)
    psi_d, z_d = 90.0, 15.0
    head = np.array([wrap_deg(loop.heading_deg(o) - psi_d) for _, o, _ in rows])
    head_est = np.array([wrap_deg(loop.heading_deg(e) - psi_d) for *_, e in rows])
    depth = np.array([loop.depth_m(o) for _, o, _ in rows])
    depth_est = np.array([loop.depth_m(e) for *_, e in rows])
    assert abs(loop.depth_m(odom[0]) - 10.0) < 0.1, "it really had to dive"
    figures = (f"RMS heading error on truth {rms(head):.4f} deg, on its estimate {rms(head_est):.4f} deg; "
               f"RMS depth error on truth {rms(depth - z_d):.4f} m, on its estimate {rms(depth_est - z_d):.4f} m, "
               f"estimation error mean {np.mean(depth_est - depth):+.4f} m, std {np.std(depth_est - depth):.4f} m")
    assert rms(head) < 2.0, figures
    assert rms(depth - z_d) < 0.3, figures
    # The depth sensor's turn-on bias (1000 Pa, 0.1 m, data sheet) is what remains.
    assert abs(np.mean(depth_est - depth)) < 0.3 and np.std(depth_est - depth) < 0.01, figures
    return figures


CHECKS = {"otter_autopilot": check_otter, "remus_autopilot": check_remus}


def test_examples_on_their_sensors_close_their_loops_in_lockstep(sim, ros, example):
    # The Otter twice: REP 103 (ENU/FLU) and ned_frd with `frames:=ned`. The same seed in
    # lockstep: the two conventions must give the same run (to round-off).
    runs = [("otter_autopilot", False), ("otter_autopilot", True), ("remus_autopilot", False)]
    loops = [SensorLoop(sim, ros, example, name, ned) for name, ned in runs]
    t_wall = time.monotonic()
    deadline = t_wall + 600.0
    while not all(lp.finished() for lp in loops):
        for lp in loops:
            lp.spin()
        assert time.monotonic() < deadline, "lockstep loops on sensors not finished within 600 s"
    wall_s = time.monotonic() - t_wall
    for lp in loops:
        lp.close()
    failures, figures = [], {}
    for lp in loops:
        frames = "ned_frd" if lp.ned else "enu_flu"
        try:
            figures[lp.ex.name, frames] = CHECKS[lp.ex.name](lp)
        except AssertionError as e:
            failures.append(f"{lp.ex.name} ({frames}): {e}")
            continue
        summary = lp.sim.summary()
        print(f"{distro()} lockstep on sensors {lp.ex.name} ({frames}): {figures[lp.ex.name, frames]}; "
              f"{summary.get('sim_time_s')} s simulated ({wall_s:.1f} s wall, the three at once)")
        assert summary.get("lockstep_timeouts") == 0, summary
    assert not failures, failures
    assert figures["otter_autopilot", "enu_flu"] == figures["otter_autopilot", "ned_frd"]
