"""The Otter and REMUS example nodes on their sensors (`use_sensors:=true`) instead of the
ground truth, in lockstep on their example scenarios, as docs/controllers.md runs them. The
thresholds hold against the ground truth (`odom`, recorded by an observer of the test's own);
beside it the test prints the error the controller believed it had (from the node's own
`estimate`) and the estimation error (estimate against truth at the same stamp). Four runs
at once, each on its own simulator and domain: the Otter on ENU/FLU and on NED/FRD (the same
run, tick by tick), the REMUS, and the Otter through a 30 s GNSS outage."""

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

    def __init__(self, sim, ros, example, name, ned=False, extra_yaml="", **values):
        ex = EXAMPLES[name]
        args = ex.ros_args + SENSOR_ARGS[name]
        text = scenario(name, **values) + extra_yaml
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
        # One Python observer for four fast lockstep runs falls seconds behind on a loaded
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
        self.late = "came after the tick" in self.controller.log()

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
    # The truth is complete (the simulator's writers wait for the observer); the controller's
    # estimate writer keeps the last 100, and one Python observer of four fast runs on a
    # loaded machine can lose some: the figures on the estimate are over those received.
    seen = [r for r in rows if r[2] is not None]
    assert len(seen) >= 0.9 * len(rows), f"estimates on {len(seen)} of {len(rows)} ticks"
    loop.estimates_seen = f"{len(seen)} of {len(rows)}"
    return rows, odom


def rms(x):
    return math.sqrt(float(np.mean(np.square(x))))


def require(ok, figures, what="bound"):
    """An assertion whose message is what failed and the run's figures."""
    if not ok:
        raise AssertionError(f"{what}: {figures}")


def check_otter(loop):
    rows, odom = _settled(loop)
    psi_d = 60.0
    truth = np.array([wrap_deg(loop.heading_deg(o) - psi_d) for _, o, _ in rows])
    u_truth = np.array([o.twist.twist.linear.x for _, o, _ in rows])
    pairs = [(o, e) for _, o, e in rows if e is not None]
    truth_e = np.array([wrap_deg(loop.heading_deg(o) - psi_d) for o, _ in pairs])
    believed = np.array([wrap_deg(loop.heading_deg(e) - psi_d) for _, e in pairs])
    u_truth_e = np.array([o.twist.twist.linear.x for o, _ in pairs])
    u_est = np.array([e.twist.twist.linear.x for _, e in pairs])
    # Horizontal position of CO (either convention: the distance is the same).
    pos_err = np.array([math.hypot(e.pose.pose.position.x - o.pose.pose.position.x,
                                   e.pose.pose.position.y - o.pose.pose.position.y) for o, e in pairs])
    travelled = math.hypot(odom[-1].pose.pose.position.x, odom[-1].pose.pose.position.y)
    first = wrap_deg(loop.heading_deg(odom[0]) - psi_d)
    assert abs(first) > 50.0, "it really had to turn"
    figures = (f"RMS heading error on truth {rms(truth):.3f} deg, on its estimate {rms(believed):.3f} deg, "
               f"estimation error {rms(wrap_deg(believed - truth_e)):.3f} deg RMS (mean {np.mean(believed - truth_e):+.3f}); "
               f"mean surge {u_truth.mean():.3f} m/s (estimate {u_est.mean():.3f}, error {rms(u_est - u_truth_e):.3f} RMS); "
               f"position error {rms(pos_err):.2f} m RMS, {pos_err.max():.2f} m max over {travelled:.0f} m; "
               f"estimates seen on {loop.estimates_seen} ticks")
    loop.series = np.array([truth, u_truth])
    require(rms(truth) < 2.0, figures)
    require(abs(u_truth.mean() - 1.5) < 0.1, figures)
    # The filter follows the truth: a compass sign, a declination or a gyro sign wrong
    # gives degrees here.
    require(rms(wrap_deg(believed - truth_e)) < 0.5, figures)
    # The receiver's error (1.27 m per axis: 0.4 m white, 1.2 m Gauss-Markov) is what remains.
    require(travelled > 150.0 and rms(pos_err) < 5.0, figures)
    return figures


def check_remus(loop):
    rows, odom = _settled(loop)
    psi_d, z_d = 90.0, 15.0
    head = np.array([wrap_deg(loop.heading_deg(o) - psi_d) for _, o, _ in rows])
    depth = np.array([loop.depth_m(o) for _, o, _ in rows])
    pairs = [(o, e) for _, o, e in rows if e is not None]
    head_est = np.array([wrap_deg(loop.heading_deg(e) - psi_d) for _, e in pairs])
    depth_e = np.array([loop.depth_m(o) for o, _ in pairs])
    depth_est = np.array([loop.depth_m(e) for _, e in pairs])
    assert abs(loop.depth_m(odom[0]) - 10.0) < 0.1, "it really had to dive"
    figures = (f"RMS heading error on truth {rms(head):.4f} deg, on its estimate {rms(head_est):.4f} deg; "
               f"RMS depth error on truth {rms(depth - z_d):.4f} m, on its estimate {rms(depth_est - z_d):.4f} m, "
               f"estimation error mean {np.mean(depth_est - depth_e):+.4f} m, std {np.std(depth_est - depth_e):.4f} m; "
               f"estimates seen on {loop.estimates_seen} ticks")
    require(rms(head) < 2.0, figures)
    require(rms(depth - z_d) < 0.3, figures)
    # The depth sensor's turn-on bias (1000 Pa, 0.1 m, data sheet) is what remains.
    require(abs(np.mean(depth_est - depth_e)) < 0.3 and np.std(depth_est - depth_e) < 0.01, figures)
    return figures


OUTAGE = (60.0, 30.0)  # GNSS outage: start, duration (s)
OUTAGE_YAML = f"""timeline:
  - at_s: {OUTAGE[0]}
    sensor_faults: [{{sensor: gnss, fault: outage, duration_s: {OUTAGE[1]}}}]
"""


def check_otter_outage(loop):
    """The Otter through a 30 s GNSS outage: the compass keeps the heading, the speed loop
    holds its thrust (its speed is stale after 1 s), the position is dead-reckoned with the
    mean GNSS velocity."""
    rows, _ = _settled(loop)
    t0, t1 = OUTAGE[0], OUTAGE[0] + OUTAGE[1]
    inside = [(t, o, e) for t, o, e in rows if t0 <= t < t1]
    assert len(inside) == round(OUTAGE[1] * 20.0), len(inside)
    psi = np.array([wrap_deg(loop.heading_deg(o) - 60.0) for _, o, _ in inside])
    u = np.array([o.twist.twist.linear.x for _, o, _ in inside])
    inside_e = [(t, o, e) for t, o, e in inside if e is not None]
    u_est = np.array([e.twist.twist.linear.x for *_, e in inside_e])
    stale = [(round(t - t0, 3), e.twist.covariance[0] == -1.0) for t, _, e in inside_e]

    def horizontal_error(o, e):
        return math.hypot(e.pose.pose.position.x - o.pose.pose.position.x, e.pose.pose.position.y - o.pose.pose.position.y)

    drift = [horizontal_error(o, e) for _, o, e in inside_e]
    after = [horizontal_error(o, e) for t, o, e in rows if t1 + 5.0 <= t and e is not None]
    figures = (f"in the outage RMS heading error on truth {rms(psi):.3f} deg, surge {u.mean():.3f} m/s "
               f"({u.min():.3f}-{u.max():.3f}; its estimate held at {u_est[-1]:.3f}, stale on "
               f"{sum(s for _, s in stale)} ticks), dead-reckoned position error {drift[0]:.2f} -> {drift[-1]:.2f} m, "
               f"after it {rms(after):.2f} m RMS; estimates seen on {loop.estimates_seen} ticks")
    # Stale once the last velocity (stamped 59.8 s: the one at 60 s is the first lost) is
    # more than 1 s old: from the tick at 60.85 s on.
    require(all(s == (dt >= 0.85) for dt, s in stale), figures, "stale speed")
    require(rms(psi) < 2.0, figures, "heading")
    require(abs(u.mean() - 1.5) < 0.15, figures, "surge")
    require(max(drift) < 10.0, figures, "dead reckoning")
    require(rms(after) < 5.0, figures, "position after the outage")
    return figures


CHECKS = {"otter_autopilot": check_otter, "remus_autopilot": check_remus}


def test_examples_on_their_sensors_close_their_loops_in_lockstep(sim, ros, example):
    # The Otter twice: REP 103 (ENU/FLU) and ned_frd with `frames:=ned`. The same seed in
    # lockstep: the two conventions must give the same run (to round-off).
    runs = [("otter_autopilot", False, ""), ("otter_autopilot", True, ""), ("remus_autopilot", False, ""),
            ("otter_autopilot", False, OUTAGE_YAML)]
    loops = [SensorLoop(sim, ros, example, name, ned, extra) for name, ned, extra in runs]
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
        if lp.sim_scenario.endswith(OUTAGE_YAML):
            frames, check = "enu_flu, GNSS outage", check_otter_outage
        else:
            check = CHECKS[lp.ex.name]
        try:
            figures[lp.ex.name, frames] = check(lp)
        except AssertionError as e:
            failures.append(f"{lp.ex.name} ({frames}): {e}")
            continue
        summary = lp.sim.summary()
        print(f"{distro()} lockstep on sensors {lp.ex.name} ({frames}): {figures[lp.ex.name, frames]}; "
              f"{summary.get('sim_time_s')} s simulated ({wall_s:.1f} s wall, the four at once)")
        assert summary.get("lockstep_timeouts") == 0, summary
    assert not failures, failures
    # Lockstep on the sensors is deterministic only if every sample reached the controller
    # before the tick that used it (the node warns otherwise).
    assert not [lp.ex.name for lp in loops if lp.late], "a sensor sample came after the tick that was to use it"
    enu, ned = (lp.series for lp in loops[:2])
    diff = np.abs(enu - ned).max(axis=1)
    print(f"{distro()} the Otter on ENU/FLU and on NED/FRD: heading and surge differ by at most "
          f"{diff[0]:.1e} deg, {diff[1]:.1e} m/s")
    assert diff[0] < 1e-6 and diff[1] < 1e-8, diff
