"""The Otter and REMUS example nodes on their sensors (`use_sensors:=true`) instead of the
ground truth, in lockstep on their example scenarios, as the README runs them. The
thresholds hold against the ground truth (`odom`, recorded by an observer of the test's own);
beside it the test prints the error the controller believed it had (from the node's own
`estimate`) and the estimation error (estimate against truth at the same stamp). Both runs
at once, each on its own simulator and domain."""

import dataclasses
import math
import time

import numpy as np
from nav_msgs.msg import Odometry

from conftest import distro, stamp_ns
from test_rclpy_examples import DEEP, EXAMPLES, Loop, _completeness, _series, heading_ned_rad, wrap_deg

SENSOR_ARGS = {
    # The example scenario's declination (3.9 deg East, Trondheimsfjorden).
    "otter_autopilot": ("-p", "use_sensors:=true", "-p", "declination_deg:=3.9"),
    "remus_autopilot": ("-p", "use_sensors:=true"),
}


class SensorLoop(Loop):
    """A `Loop` whose controller runs on the sensors, its estimate recorded as well."""

    def __init__(self, sim, ros, example, name):
        ex = EXAMPLES[name]
        ex = dataclasses.replace(ex, ros_args=ex.ros_args + SENSOR_ARGS[name])
        self.estimates = []
        super().__init__(sim, ros, example, ex, "lockstep")
        # The controller publishes an estimate only once it has heard the sensors (and the
        # simulator waits for it), long after this reader is matched: none is missed.
        self.peer.node.create_subscription(Odometry, f"{ex.namespace}/estimate", self.estimates.append, DEEP)


def _settled(loop):
    """(t, truth odometry, estimate or None) per tick after settling, by stamp."""
    t, odom, t0 = _series(loop)
    _completeness(loop, t, 20.0)
    est = {stamp_ns(e.header.stamp): e for e in loop.estimates}
    keep = t >= loop.ex.settled_s
    rows = [(ti, o, est.get(stamp_ns(o.header.stamp))) for ti, o, k in zip(t, odom, keep) if k]
    missing = sum(e is None for *_, e in rows)
    assert missing == 0, f"{missing} ticks of {len(rows)} without an estimate"
    return rows, odom


def rms(x):
    return math.sqrt(float(np.mean(np.square(x))))


def check_otter(loop):
    rows, odom = _settled(loop)
    psi_d = 60.0
    truth = np.array([wrap_deg(math.degrees(heading_ned_rad(o.pose.pose.orientation)) - psi_d) for _, o, _ in rows])
    believed = np.array([wrap_deg(math.degrees(heading_ned_rad(e.pose.pose.orientation)) - psi_d) for *_, e in rows])
    u_truth = np.array([o.twist.twist.linear.x for _, o, _ in rows])
    u_est = np.array([e.twist.twist.linear.x for *_, e in rows])
    first = wrap_deg(math.degrees(heading_ned_rad(odom[0].pose.pose.orientation)) - psi_d)
    assert abs(first) > 50.0, "it really had to turn"
    figures = (f"RMS heading error on truth {rms(truth):.3f} deg, on its estimate {rms(believed):.3f} deg, "
               f"estimation error {rms(wrap_deg(believed - truth)):.3f} deg RMS (mean {np.mean(believed - truth):+.3f}); "
               f"mean surge {u_truth.mean():.3f} m/s (estimate {u_est.mean():.3f}, error {rms(u_est - u_truth):.3f} RMS)")
    assert rms(truth) < 2.0, figures
    assert abs(u_truth.mean() - 1.5) < 0.1, figures
    # The filter follows the truth: a compass sign, a declination or a gyro sign wrong
    # gives degrees here.
    assert rms(wrap_deg(believed - truth)) < 0.5, figures
    return figures


def check_remus(loop):
    rows, odom = _settled(loop)
    psi_d, z_d = 90.0, 15.0
    head = np.array([wrap_deg(math.degrees(heading_ned_rad(o.pose.pose.orientation)) - psi_d) for _, o, _ in rows])
    head_est = np.array([wrap_deg(math.degrees(heading_ned_rad(e.pose.pose.orientation)) - psi_d) for *_, e in rows])
    depth = np.array([-o.pose.pose.position.z for _, o, _ in rows])
    depth_est = np.array([-e.pose.pose.position.z for *_, e in rows])
    assert abs(-odom[0].pose.pose.position.z - 10.0) < 0.1, "it really had to dive"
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
    loops = [SensorLoop(sim, ros, example, name) for name in CHECKS]
    t_wall = time.monotonic()
    deadline = t_wall + 600.0
    while not all(lp.finished() for lp in loops):
        for lp in loops:
            lp.spin()
        assert time.monotonic() < deadline, "lockstep loops on sensors not finished within 600 s"
    wall_s = time.monotonic() - t_wall
    for lp in loops:
        lp.close()
    failures = []
    for lp in loops:
        try:
            figures = CHECKS[lp.ex.name](lp)
        except AssertionError as e:
            failures.append(f"{lp.ex.name}: {e}")
            continue
        summary = lp.sim.summary()
        print(f"{distro()} lockstep on sensors {lp.ex.name}: {figures}; {summary.get('sim_time_s')} s simulated "
              f"({wall_s:.1f} s wall, both at once)")
        assert summary.get("lockstep_timeouts") == 0, summary
    assert not failures, failures
