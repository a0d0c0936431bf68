"""Fins over DDS: the REMUS 100's rudder and stern planes, commanded on `fins/<name>/cmd`
and `fins/cmd` (rad, positive as the vessel file's lift_direction), deliver the lift the
vessel file gives (on wrench/thrust, in FLU), turn the vehicle, and NaN or wrong-length
fin commands are dropped and counted."""

import math
import time

import ros_types as rt
import vessel_files
from conftest import COLLECT_QOS, Peer, scenario_yaml

NS = "/remus"
CRUISE = "initial: {nu: {u_mps: 1.5}}\ncommands:\n  thruster_speed: {propeller: 125}\n"


def _stamp(h):
    return h.stamp.sec * 1_000_000_000 + h.stamp.nanosec


def test_rudder_lift_turns_the_remus_and_bad_fin_commands_are_dropped(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, vessel="remus100", namespace=NS) + CRUISE)
    p = node.peer
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    tf = p.reader("/tf", rt.TFMessage, qos=COLLECT_QOS)
    rudder = p.writer(f"{NS}/fins/rudder/cmd", rt.Float64)
    both = p.writer(f"{NS}/fins/cmd", rt.Float64MultiArray)
    for e in (thrust, odom, diag, tf, rudder, both):
        Peer.wait_matched(e)
    fin = {f["name"]: f for f in vessel_files.load("remus100")["fins"]}["rudder"]
    rho = vessel_files.load("remus100")["water_density_kg_m3"]
    q_per_u2 = 0.5 * rho * fin["area_m2"] * fin["lift_slope_per_rad"]
    x_r = fin["position_m"][0]

    delta = 0.1

    def rudder_angle(m):
        q = {t.child_frame_id: t for t in m.transforms}["remus/fin_rudder"].transform.rotation
        return 2.0 * math.atan2(q.z, q.w)

    # Command the rudder at 20 Hz until /tf shows it settled (the fin lags its command by a
    # first order): the loads below are then those of `delta`, to a part in 10^7.
    deadline = time.monotonic() + 10
    angle = None
    while angle is None or abs(angle - delta) > 1e-8:
        assert time.monotonic() < deadline, f"rudder at {angle} rad, not {delta}, after 10 s"
        rudder.write(rt.Float64(delta))
        angle = next((rudder_angle(m) for m in reversed(tf.take(N=1000))), angle)
        time.sleep(0.05)
    for r in (thrust, odom):  # what came before the deflection settled
        while r.take(N=1000):
            pass
    got = Peer.collect({"w": thrust, "o": odom}, 0.5)
    rudder.write(rt.Float64(delta))
    # The loads of the step from t_k are published at t_k+1: pair each with the odometry of t_k.
    odoms = {_stamp(o.header): o.twist.twist for o in got["o"]}
    pairs = 0
    for w in got["w"]:
        tw = odoms.get(_stamp(w.header) - 20_000_000)
        if tw is None:
            continue
        u, v_frd = tw.linear.x, -tw.linear.y
        q = q_per_u2 * (u * u + v_frd * v_frd)
        y_frd = -q * delta  # lift along the file's lift_direction [0, -1, 0]
        # FLU: y = -y_FRD; torque z = -N_FRD with N = x_r Y (r x F).
        assert abs(w.wrench.force.y - (-y_frd)) < 1e-6 * abs(y_frd), (w.wrench.force.y, -y_frd)
        assert abs(w.wrench.torque.z - (-x_r * y_frd)) < 1e-6 * abs(x_r * y_frd)
        pairs += 1
    assert pairs >= 10, pairs
    o = Peer.latest(odom).twist.twist
    assert o.angular.z < -0.02, f"a positive rudder turns to starboard: negative yaw rate in FLU ({o.angular.z})"
    # /tf: each fin's frame at its position (FLU), turned by its deflection about x × lift:
    # for the rudder x × (0, -1, 0) = -z in FRD, +z in FLU; the leading edge swings to port.
    frames = {t.child_frame_id: t for t in Peer.latest(tf).transforms}
    r, sp = frames["remus/fin_rudder"], frames["remus/fin_stern_planes"]
    assert r.header.frame_id == "remus/base_link"
    assert (r.transform.translation.x, r.transform.translation.y, r.transform.translation.z) == (x_r, 0.0, 0.0)
    q = r.transform.rotation
    assert (q.x, q.y) == (0.0, 0.0) and abs(q.z - math.sin(delta / 2)) < 1e-6 and abs(q.w - math.cos(delta / 2)) < 1e-6
    q = sp.transform.rotation
    assert (q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 1.0), "the stern planes are at 0"

    both.write(rt.Float64MultiArray(data=[0.1, 0.0, 0.0]))  # three values for two fins
    both.write(rt.Float64MultiArray(data=[math.nan, 0.0]))
    rudder.write(rt.Float64(math.inf))

    def dropped(d):
        return int({kv.key: kv.value for kv in d.status[0].values}["commands_dropped"])

    # From here on only the valid array commands the rudder (at 20 Hz, within the 1 s
    # watchdog), until the first 1 Hz report counting all three and the one after it.
    reports = []
    deadline = time.monotonic() + 6
    while len(reports) < 2:
        assert time.monotonic() < deadline, f"reports: {[dropped(d) for d in reports]}"
        both.write(rt.Float64MultiArray(data=[delta, 0.0]))
        reports += [d for d in diag.take(N=100) if reports or dropped(d) >= 3]
        time.sleep(0.05)
    assert [dropped(d) for d in reports[:2]] == [3, 3], "three dropped, no more"
    assert abs(rudder_angle(Peer.latest(tf)) - delta) < 1e-8, "the valid array holds the rudder"
