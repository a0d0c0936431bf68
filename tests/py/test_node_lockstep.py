"""Lockstep (issue 5): the node publishes tick k, waits for a command stamped >= tick k,
then integrates. A wrench moves the vessel as M nu_dot = tau says, and a closed loop is
deterministic: the same seed gives the same trajectory, bit for bit."""

import time

import numpy as np

import ros_types as rt
import vessel_files
from conftest import COLLECT_QOS, LockstepController, Peer, scenario_yaml, stamp_ns

NS = "/otter"
STEP_NS = 10_000_000  # 100 Hz


def _run(sim, law, ticks, **kw):
    node = sim(scenario_yaml(mode="lockstep", rate_hz=100, **kw))
    ctl = LockstepController(node.peer, NS, law)
    odoms = ctl.run(ticks)
    node.stop()
    return odoms, ctl.accels


def test_wrench_accelerates_the_hull_as_m_nu_dot_equals_tau(sim):
    # Run A: no force. Run B: 60 N ahead from tick 20 on. Lockstep makes the two runs
    # identical up to tick 20, so the difference in nu_dot right after is M^-1 * tau.
    x_n = 60.0
    k_on = 20
    zero = lambda o: ((0, 0, 0), (0, 0, 0))  # noqa: E731
    push = lambda o: ((x_n, 0, 0) if stamp_ns(o.header.stamp) // STEP_NS >= k_on else (0, 0, 0), (0, 0, 0))  # noqa: E731
    oa, aa = _run(sim, zero, 30)
    ob, ab = _run(sim, push, 30)
    ta = [stamp_ns(o.header.stamp) for o in oa]
    # Tick 0 may be offered more than once before the controller's first answer.
    oa = [o for i, o in enumerate(oa) if i == 0 or o.header.stamp != oa[i - 1].header.stamp]
    ob = [o for i, o in enumerate(ob) if i == 0 or o.header.stamp != ob[i - 1].header.stamp]
    ta = [stamp_ns(o.header.stamp) for o in oa]
    n = min(len(oa), len(ob))
    assert n >= 26
    assert ta[:n] == [stamp_ns(o.header.stamp) for o in ob][:n] == [k * STEP_NS for k in range(n)], "one tick per answer, from t = 0"
    for k in range(k_on + 1):
        assert oa[k].pose == ob[k].pose and oa[k].twist == ob[k].twist, f"runs agree up to tick {k}"
    acc = lambda msgs: {stamp_ns(m.header.stamp) // STEP_NS: m.accel for m in msgs}  # noqa: E731
    a, b = acc(aa), acc(ab)
    d = lambda k: np.array([b[k].linear.x - a[k].linear.x, b[k].linear.y - a[k].linear.y, b[k].linear.z - a[k].linear.z,  # noqa: E731
                            b[k].angular.x - a[k].angular.x, b[k].angular.y - a[k].angular.y, b[k].angular.z - a[k].angular.z])
    # Extrapolate the first ticks under force back to the instant the force came on. The
    # accel of tick k is nu_dot over the step k-1 -> k (its mean: mid-step, k - 1/2).
    ks = np.arange(k_on + 1, k_on + 5)
    diffs = np.array([d(k) for k in ks])
    fit = np.polyfit(ks - k_on - 0.5, diffs, 1)[1]
    # Expected, from the vessel file: M^-1 tau in FRD, then FLU (y and z flip).
    m = vessel_files.mass_matrix("otter")
    expect_frd = np.linalg.solve(m, np.array([x_n, 0, 0, 0, 0, 0]))
    flip = np.array([1, -1, -1, 1, -1, -1])
    expect = expect_frd * flip
    assert abs(fit[0] - expect[0]) < 0.003 * abs(expect[0]), (fit, expect)
    # The CG sits above CO, so a surge force also pitches the hull (M's coupling terms).
    assert abs(fit[4] - expect[4]) < 0.01 * abs(expect[4]), (fit, expect)
    assert abs(fit[2] - expect[2]) < 0.03 * abs(expect[2]), (fit, expect)
    assert abs(fit[1]) < 1e-9 and abs(fit[5]) < 1e-9, "no sway or yaw from a symmetric surge force"
    # And the surge speed grows by about a_x * t.
    assert ob[-1].twist.twist.linear.x - oa[-1].twist.twist.linear.x > 0.8 * expect[0] * 9 * 0.01


YAW_SET_RAD = 0.5  # ENU


def _yaw(o):
    q = o.pose.pose.orientation
    return np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y**2 + q.z**2))


def heading_law(o):
    # A PD yaw controller toward ENU yaw 0.5 rad, and a constant push.
    r = o.twist.twist.angular.z
    return (40.0, 0.0, 0.0), (0.0, 0.0, 30.0 * np.sin(YAW_SET_RAD - _yaw(o)) - 10.0 * r)


def test_closed_loop_in_lockstep_is_deterministic(sim):
    first, _ = _run(sim, heading_law, 150, seed=7)
    second, _ = _run(sim, heading_law, 150, seed=7)
    assert len(first) == len(second) == 150
    for a, b in zip(first, second):
        assert a.header.stamp == b.header.stamp
        assert a.pose == b.pose and a.twist == b.twist
    # ...and the loop did something: the push made way, and the heading moved from North
    # (ENU yaw pi/2) toward its set-point of 0.5 rad, turning clockwise all the way.
    assert first[-1].twist.twist.linear.x > 0.3
    yaws = np.array([_yaw(o) for o in first])
    print(f"lockstep: yaw {yaws[0]:.4f} -> {yaws[-1]:.4f} rad (set-point {YAW_SET_RAD}), yaw rate at the end "
          f"{first[-1].twist.twist.angular.z:.4f} rad/s")
    assert abs(yaws[0] - np.pi / 2) < 1e-9, "starts heading North"
    assert abs(YAW_SET_RAD - yaws[-1]) < 0.85 * abs(YAW_SET_RAD - yaws[0]), "closer to the set-point by 15 % in 1.5 s"
    assert np.all(np.diff(yaws[10:]) < 0) and first[-1].twist.twist.angular.z < -0.1, "turning toward it"


def test_lockstep_waits_for_its_controller_then_times_out_and_counts(sim):
    node = sim(scenario_yaml(mode="lockstep", rate_hz=100, lockstep_timeout_s=0.05))
    p = node.peer
    clock = p.reader("/clock", rt.Clock, qos=COLLECT_QOS)
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    Peer.wait_matched(clock)
    # No controller yet: the clock holds at tick 0 (offered again for late joiners).
    held = Peer.collect({"c": clock}, 0.5)["c"]
    assert held and {stamp_ns(c.clock) for c in held} == {0}
    # A controller answers tick 0 once, then falls silent: one tick per timeout (50 ms).
    ctl = LockstepController(p, NS, lambda o: ((0, 0, 0), (0, 0, 0)))
    ctl.run(1)
    got = Peer.collect({"c": clock, "d": diag}, 2.2)
    stamps = sorted({stamp_ns(c.clock) for c in got["c"]})
    assert 20 <= len(stamps) <= 46, len(stamps)
    assert all(b - a == STEP_NS for a, b in zip(stamps, stamps[1:]))
    values = {kv.key: kv.value for kv in got["d"][-1].status[0].values}
    assert values["mode"] == "lockstep" and int(values["lockstep_timeouts"]) >= 10


def test_scenario_commands_and_timeline_run_under_the_ros_commands(sim):
    # The scenario holds both propellers at 50 rad/s; at 0.2 s a 20 N sway wrench (FRD +y,
    # to starboard) comes on for 0.2 s; at 0.3 s the starboard propeller fails. The
    # controller adds 10 N ahead: ROS tau adds to the scenario's.
    text = scenario_yaml(mode="lockstep", rate_hz=100) + """commands:
  thruster_speed: {port: 50.0, starboard: 50.0}
timeline:
  - at_s: 0.2
    wrench: {tau: {y_n: 20.0}, duration_s: 0.2}
  - at_s: 0.3
    fail_thrusters: [starboard]
"""
    node = sim(text)
    ctl = LockstepController(node.peer, NS, lambda o: ((10.0, 0, 0), (0, 0, 0)))
    thrust = node.peer.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    Peer.wait_matched(thrust)
    ctl.run(80)
    # Up to tick 75's loads (the last checked), however late they arrive.
    by_t = {}
    deadline = time.monotonic() + 10
    while 75 not in by_t:
        assert time.monotonic() < deadline, f"wrench/thrust up to tick {max(by_t, default=None)}"
        by_t.update({round(stamp_ns(m.header.stamp) / STEP_NS): m.wrench for m in thrust.take(N=1000)})
        time.sleep(0.01)
    assert all(t in by_t for t in range(15, 76)), sorted(by_t)
    k = vessel_files.thrusters("otter")[0]["thrust"]["k_ahead"]
    w = by_t[15]
    assert w.force.y == 0.0 and w.torque.z == 0.0
    assert 10.0 < w.force.x < 10.0 + 2 * k * 50.0**2 + 1e-9
    assert all(abs(by_t[t].force.y + 20.0) < 1e-9 for t in range(22, 39)), "the wrench, FLU y = -FRD y"
    assert all(by_t[t].force.y == 0.0 for t in range(42, 75))
    # After the failure only the port propeller pushes: a yaw moment to starboard (FLU -z).
    assert by_t[70].torque.z < 0 and by_t[25].torque.z == 0.0
