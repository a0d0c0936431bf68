"""Commands over DDS: the thrusters deliver f = K n|n| from the vessel file, NaN/Inf or
wrong-length commands are dropped and counted, and the watchdog zeroes thrust and tau."""

import math
import time

import ros_types as rt
import vessel_files
from conftest import COLLECT_QOS, Peer, scenario_yaml, stamp_ns

NS = "/otter"


def _diag(p):
    return p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)


def _values(d):
    return {kv.key: kv.value for kv in d.status[0].values}


def _hold(write, reader, pred, timeout=10.0):
    """Repeat `write()` every 50 ms, as a 20 Hz controller would, until the newest sample on
    `reader` satisfies `pred`; returns it (fails with the last sample seen at the timeout)."""
    deadline = time.monotonic() + timeout
    last = None
    while True:
        write()
        got = reader.take(N=1000)
        last = got[-1] if got else last
        if last is not None and pred(last):
            return last
        assert time.monotonic() < deadline, f"not reached within {timeout} s; last sample {last}"
        time.sleep(0.05)


def _next_report(diag, pred=lambda v: True, timeout=5.0):
    """The first /diagnostics report published from now on whose values satisfy `pred` (the
    queue is drained first: a report from before says nothing about what followed)."""
    while diag.take(N=1000):
        pass
    return Peer.take_until(diag, lambda d: pred(_values(d)), timeout=timeout)[0]


def test_thruster_commands_deliver_the_thrust_curve(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    p = node.peer
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    arr = p.writer(f"{NS}/thrusters/cmd", rt.Float64MultiArray)
    port = p.writer(f"{NS}/thrusters/port/cmd", rt.Float64)
    stbd = p.writer(f"{NS}/thrusters/starboard/cmd", rt.Float64)
    for e in (thrust, arr, port, stbd):
        Peer.wait_matched(e)
    th = {t["name"]: t for t in vessel_files.thrusters("otter")}
    k = th["port"]["thrust"]["k_ahead"]
    y_port, y_stbd = th["port"]["position_m"][1], th["starboard"]["position_m"][1]

    # Both ahead at 60 rad/s through the array (vessel file order): the shafts converge
    # (time constant 0.1 s) to f = K n^2 each, and stay there.
    f = 2 * k * 60.0**2
    _hold(lambda: arr.write(rt.Float64MultiArray(data=[60.0, 60.0])), thrust,
          lambda m: abs(m.wrench.force.x - f) < 1e-3 * f)
    for m in Peer.take_until(thrust, count=5):
        assert abs(m.wrench.force.x - f) < 1e-3 * f and abs(m.wrench.torque.z) < 1e-9

    # Differential through the per-thruster topics: yaw moment N = -(y_p f_p + y_s f_s) in
    # FRD (r x f, z component, f along x), and FLU's z axis is FRD's -z.
    f_p, f_s = k * 80.0**2, k * 40.0**2
    n_frd = -(y_port * f_p + y_stbd * f_s)
    w = _hold(lambda: (port.write(rt.Float64(80.0)), stbd.write(rt.Float64(40.0))), thrust,
              lambda m: abs(m.wrench.torque.z - (-n_frd)) < 1e-3 * abs(n_frd)).wrench
    assert abs(w.force.x - (f_p + f_s)) < 1e-3 * (f_p + f_s)
    assert abs(w.torque.z - (-n_frd)) < 1e-3 * abs(n_frd)
    assert w.torque.z < 0, "port faster than starboard turns the bow to starboard: negative yaw in FLU"


def test_nan_and_wrong_length_commands_are_dropped_and_counted(sim):
    # A 30 s watchdog: the valid command must hold without being repeated while we wait.
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, ros_extra="command_timeout_s: 30.0"))
    p = node.peer
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    diag = _diag(p)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    arr = p.writer(f"{NS}/thrusters/cmd", rt.Float64MultiArray)
    for e in (thrust, odom, diag, cmd, arr):
        Peer.wait_matched(e)
    cmd.write(rt.Wrench(force=rt.Vector3(25.0, 0, 0)))
    assert Peer.take_until(thrust, lambda m: m.wrench.force.x == 25.0, timeout=5)
    # Nothing dropped yet: the count below is ours.
    assert int(_values(_next_report(diag))["commands_dropped"]) == 0
    bad = [
        rt.Wrench(force=rt.Vector3(math.nan, 0, 0)),
        rt.Wrench(torque=rt.Vector3(0, 0, math.inf)),
        rt.Wrench(force=rt.Vector3(0, -math.inf, 0)),
    ]
    for m in bad:
        cmd.write(m)
    arr.write(rt.Float64MultiArray(data=[10.0, 10.0, 10.0]))  # three values for two thrusters
    arr.write(rt.Float64MultiArray(data=[10.0, math.nan]))
    # Wait until the node has seen all five (counted), then look at what it integrated.
    d = _next_report(diag, lambda v: int(v["commands_dropped"]) >= 5)
    v = _values(d)
    assert int(v["commands_dropped"]) == 5
    assert int(v["commands_received"]) >= 1
    t_report = stamp_ns(d.header.stamp)
    after = Peer.take_until(thrust, lambda m: stamp_ns(m.header.stamp) > t_report, count=3)
    for m in after:
        w = m.wrench
        assert w.force.x == 25.0 and w.force.y == 0.0 and w.torque.z == 0.0, "the last valid command still applies"
    o = Peer.latest(odom)
    assert all(math.isfinite(v) for v in (o.pose.pose.position.x, o.twist.twist.linear.x, o.twist.twist.angular.z))
    assert int(_values(_next_report(diag))["commands_dropped"]) == 5, "and no more"


def test_watchdog_zeroes_thrust_after_the_timeout(sim):
    # 4x real time: the 1 s (simulation time) timeout passes in 0.25 s of wall time.
    node = sim(scenario_yaml(mode="faster_than_realtime", factor=4.0, rate_hz=50))
    p = node.peer
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    diag = _diag(p)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    for e in (thrust, diag, cmd):
        Peer.wait_matched(e)
    thrust.take(N=1000)
    cmd.write(rt.Wrench(force=rt.Vector3(30.0, 0, 0), torque=rt.Vector3(0, 0, 5.0)))
    got = Peer.collect({"t": thrust}, 1.0)["t"]
    on = [m for m in got if m.wrench.force.x == 30.0]
    off = [m for m in got if m.wrench.force.x == 0.0 and m.wrench.torque.z == 0.0]
    assert on and off, "the command applied, then the watchdog zeroed it"
    t_on = max(m.header.stamp.to_sec() for m in on)
    t_first = min(m.header.stamp.to_sec() for m in on)
    # Zeroed once the newest command is older than 1 s of simulation time.
    assert 0.95 <= t_on - t_first + 0.02 <= 1.1, t_on - t_first
    assert min(m.header.stamp.to_sec() for m in off if m.header.stamp.to_sec() > t_on) - t_first < 1.1
    d = Peer.take_until(diag, lambda d: _values(d)["watchdog"] == "tripped", timeout=3)[0]
    assert d.status[0].level == 1 and int(_values(d)["watchdog_trips"]) == 1
    assert node.log().count("thrust and tau set to zero") == 1, "logged once"
    # A new command clears it.
    cmd.write(rt.Wrench(force=rt.Vector3(10.0, 0, 0)))
    assert Peer.take_until(thrust, lambda m: m.wrench.force.x == 10.0, timeout=2)


def test_azimuth_thruster_angle_turns_the_thrust_and_its_frame(sim, tmp_path):
    # The Otter with its port propeller on an azimuth mount (90 deg/s).
    text = (vessel_files.REPO / "config" / "vessels" / "otter.yaml").read_text()
    first = text.index("    direction: [1.0, 0.0, 0.0]")
    text = text[:first] + "    azimuth: {rate_limit_deg_s: 90.0}" + text[first + len("    direction: [1.0, 0.0, 0.0]"):]
    vessel = tmp_path / "otter_azimuth.yaml"
    vessel.write_text(text)
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, vessel=str(vessel)))
    p = node.peer
    assert len(p.wait_remote("sub", f"rt{NS}/thrusters/port/angle", 1)) == 1
    assert p.remote("sub", f"rt{NS}/thrusters/starboard/angle") == []
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    tf = p.reader("/tf", rt.TFMessage, qos=COLLECT_QOS)
    speed = p.writer(f"{NS}/thrusters/port/cmd", rt.Float64)
    angle = p.writer(f"{NS}/thrusters/port/angle", rt.Float64)
    for e in (thrust, tf, speed, angle):
        Peer.wait_matched(e)
    a = 0.5  # rad, FLU: toward port
    k = vessel_files.thrusters("otter")[0]["thrust"]["k_ahead"]
    f = k * 80.0**2
    # The mount turns at 90 deg/s (0.5 rad in 0.32 s), the shaft with its 0.1 s lag.
    w = _hold(lambda: (speed.write(rt.Float64(80.0)), angle.write(rt.Float64(a))), thrust,
              lambda m: abs(m.wrench.force.y - f * math.sin(a)) < 1e-3 * f and abs(m.wrench.force.x - f * math.cos(a)) < 1e-3 * f).wrench
    assert abs(w.force.x - f * math.cos(a)) < 1e-3 * f and abs(w.force.y - f * math.sin(a)) < 1e-3 * f
    frames = [t for m in Peer.collect({"t": tf}, 0.3)["t"] for t in m.transforms if t.child_frame_id == "otter/thruster_port"]
    assert frames and frames[-1].header.frame_id == "otter/base_link"
    q = frames[-1].transform.rotation
    assert abs(2 * math.atan2(q.z, q.w) - a) < 1e-6
