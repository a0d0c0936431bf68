"""A fleet in one node: a scenario with `vessels:` runs every craft in one process, one
DDS participant, one /clock and one tf tree; each craft's topics and commands under its
own namespace. The peer is cyclonedds (independent of the node's RustDDS); the checks are
physical (a force moves only the craft it was sent to, in its direction), the single-craft
node (the same sea at the same place gives the same elevation, to the bit) and repetition
(lockstep with two controllers gives the same run twice)."""

import threading
import time
from dataclasses import dataclass, field

import cyclonedds.idl.types as t
import numpy as np
from cyclonedds.idl import IdlStruct

import ros_types as rt
from conftest import COLLECT_QOS, TF_STATIC_QOS, LockstepController, Peer, scenario_yaml, stamp_ns

SEA = "waves: {spectrum: jonswap, hs_m: 1.5, tp_s: 6.0, direction_from_deg: 30}"


def fleet_yaml(vessels, mode="faster_than_realtime", environment=None, seed=1, lockstep_timeout_s=1.0,
               factor=5.0, duration_s=None):
    """A fleet scenario: `vessels` is a list of (name, extra YAML lines under the vessel)."""
    lines = [
        "simulation:",
        "  rate_hz: 100",
        f"  mode: {mode}",
        f"  real_time_factor: {factor}",
        f"  seed: {seed}",
        f"  lockstep_timeout_s: {lockstep_timeout_s}",
    ]
    if duration_s is not None:
        lines.append(f"  duration_s: {duration_s}")
    lines += ["ros:", "  publish_rate_hz: 100", "  service_mapping: cyclonedds"]
    if environment:
        lines += ["environment:"] + ["  " + l for l in environment.splitlines()]
    lines.append("vessels:")
    for name, extra in vessels:
        lines += [f"  - name: {name}", "    vessel: otter"] + ["    " + l for l in extra.splitlines() if l.strip()]
    return "\n".join(lines) + "\n"


def by_stamp(samples):
    return {stamp_ns(s.header.stamp): s for s in samples}


def test_three_craft_each_commanded_on_its_own_topics_move_accordingly_on_one_tf_tree(sim):
    text = fleet_yaml([
        ("alpha", ""),
        ("bravo", "initial: {eta: {north_m: 30.0}}"),
        ("charlie", "namespace: /fleet/charlie\ninitial: {eta: {east_m: 30.0}}"),
    ])
    node = sim(text)
    p = node.peer
    ns = {"alpha": "/alpha", "bravo": "/bravo", "charlie": "/fleet/charlie"}
    odom = {k: p.reader(f"{n}/odom", rt.Odometry, qos=COLLECT_QOS) for k, n in ns.items()}
    tf = p.reader("/tf", rt.TFMessage, qos=COLLECT_QOS)
    tf_static = p.reader("/tf_static", rt.TFMessage, qos=TF_STATIC_QOS)
    clock_pubs = p.wait_remote("pub", "rt/clock")
    assert len(clock_pubs) == 1, "one /clock for the fleet"
    # alpha: 80 N ahead; bravo: 30 N m about body z (FLU: up, a turn to port); charlie: both
    # propellers ahead. Each command goes only to its own craft's topic.
    w_alpha = p.writer("/alpha/cmd_wrench", rt.Wrench)
    w_bravo = p.writer("/bravo/cmd_wrench", rt.Wrench)
    w_charlie = p.writer("/fleet/charlie/thrusters/cmd", rt.Float64MultiArray)
    for w in (w_alpha, w_bravo, w_charlie, *odom.values(), tf):
        Peer.wait_matched(w)
    t_end = time.monotonic() + 2.0
    while time.monotonic() < t_end:
        w_alpha.write(rt.Wrench(force=rt.Vector3(80.0, 0, 0)))
        w_bravo.write(rt.Wrench(torque=rt.Vector3(0, 0, 30.0)))
        w_charlie.write(rt.Float64MultiArray(data=[60.0, 60.0]))
        time.sleep(0.02)
    last = {k: Peer.latest(r) for k, r in odom.items()}
    tw = {k: o.twist.twist for k, o in last.items()}
    print({k: (round(t.linear.x, 4), round(t.linear.y, 4), round(t.angular.z, 4)) for k, t in tw.items()})
    # alpha makes way ahead without turning; bravo turns to port, making little way (what
    # the turn couples into surge); charlie makes way ahead on its propellers, no turn.
    assert tw["alpha"].linear.x > 0.3 and abs(tw["alpha"].angular.z) < 1e-6
    assert tw["bravo"].angular.z > 0.05 and abs(tw["bravo"].linear.x) < 0.3 * tw["alpha"].linear.x
    assert tw["charlie"].linear.x > 0.3 and abs(tw["charlie"].angular.z) < 1e-6
    # Frames: each craft's body is <name>/base_link under the shared world (ENU); its
    # position is where it started plus its own way.
    frames = {k: o.child_frame_id for k, o in last.items()}
    assert frames == {"alpha": "alpha/base_link", "bravo": "bravo/base_link", "charlie": "fleet/charlie/base_link"}
    assert {o.header.frame_id for o in last.values()} == {"world"}
    pos = {k: o.pose.pose.position for k, o in last.items()}
    assert pos["alpha"].y > 0.2 and abs(pos["alpha"].x) < 1e-6, "alpha heads north (ENU +y)"
    assert np.hypot(pos["bravo"].x, pos["bravo"].y - 30.0) < 1.5, "bravo turns near where it started"
    assert abs(pos["charlie"].x - 30.0) < 1e-6 and pos["charlie"].y > 0.2, "charlie heads north from 30 m east"
    # One /tf message per tick carries every craft's world -> body transform, at its odometry.
    msgs = tf.take(N=1000)
    assert msgs
    odom_at = {k: by_stamp(r.take(N=1000) + [last[k]]) for k, r in odom.items()}
    checked = 0
    for m in msgs[-50:]:
        world = {t.child_frame_id: t for t in m.transforms if t.header.frame_id == "world"}
        assert set(world) == set(frames.values()), set(world)
        for k, f in frames.items():
            o = odom_at[k].get(stamp_ns(world[f].header.stamp))
            if o is not None:
                tr = world[f].transform.translation
                assert (tr.x, tr.y, tr.z) == (o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z)
                checked += 1
    assert checked > 0
    # /tf_static: one message (transient local, keep-last 1) with every craft's frames.
    static = Peer.latest(tf_static)
    children = {t.child_frame_id for t in static.transforms}
    for f in frames.values():
        assert f"{f}_frd" in children
        assert f"{f.rsplit('/', 1)[0]}/thruster_port" in children
    assert sum(c == "world_ned" for c in [t.child_frame_id for t in static.transforms]) == 1


def _elevations(p, namespaces):
    return {n: p.reader(f"{n}/environment/wave_elevation", rt.PointStamped, qos=COLLECT_QOS) for n in namespaces}


def test_two_craft_at_one_place_see_the_same_wave_elevation_to_the_bit(sim):
    # alpha and bravo start at the same place (overlapping hulls: no contact forces),
    # charlie 40 m east; the single-craft node at that place in the same sea (same seed)
    # is the reference.
    text = fleet_yaml([
        ("alpha", "initial: {eta: {north_m: 5.0, east_m: 7.0}}"),
        ("bravo", "initial: {eta: {north_m: 5.0, east_m: 7.0}}"),
        ("charlie", "initial: {eta: {north_m: 5.0, east_m: 47.0}}"),
    ], environment=SEA, seed=11)
    node = sim(text)
    readers = _elevations(node.peer, ["/alpha", "/bravo", "/charlie"])
    diag = node.peer.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    for r in readers.values():
        Peer.wait_matched(r)
    got = Peer.collect(readers, 1.5)
    diags = Peer.collect({"d": diag}, 1.2)["d"]
    node.stop()
    single = scenario_yaml(environment=SEA, seed=11, namespace="/solo") + "initial: {eta: {north_m: 5.0, east_m: 7.0}}\n"
    solo = sim(single)
    r = _elevations(solo.peer, ["/solo"])["/solo"]
    Peer.wait_matched(r)
    ref = by_stamp(Peer.collect({"s": r}, 1.5)["s"])
    a, b, c = (by_stamp(got[n]) for n in ["/alpha", "/bravo", "/charlie"])
    common = sorted(set(a) & set(b) & set(c) & set(ref))
    assert len(common) > 20, len(common)
    moving = 0
    for t in common:
        pa, pb, pc, pr = a[t].point, b[t].point, c[t].point, ref[t].point
        assert (pa.x, pa.y, pa.z) == (pb.x, pb.y, pb.z), f"t = {t} ns: alpha {pa}, bravo {pb}"
        assert (pa.x, pa.y, pa.z) == (pr.x, pr.y, pr.z), f"t = {t} ns: alpha {pa}, single node {pr}"
        assert pc.x - pa.x > 39.0 and pc.z != pa.z, "charlie's elevation is read at its own place"
        moving += pa.z != a[common[0]].point.z
    assert moving > 10, "the sea moves"
    # /diagnostics: the loop's status and one per craft, with the nearest hull.
    last = diags[-1]
    names = [s.name for s in last.status]
    assert names == ["vessel_sim: simulation loop", "vessel_sim: vessel alpha", "vessel_sim: vessel bravo",
                     "vessel_sim: vessel charlie"], names
    v = {s.name.rsplit(" ", 1)[-1]: {kv.key: kv.value for kv in s.values} for s in last.status}
    assert v["alpha"]["nearest_vessel"] == "bravo" and v["alpha"]["overlapping"] == "true"
    assert v["charlie"]["nearest_vessel"] in ("alpha", "bravo")
    assert abs(float(v["charlie"]["distance_m"]) - 40.0) < 0.5
    assert int(v["loop"]["hull_overlaps"]) == 1 and int(v["alpha"]["overlaps"]) == 1
    assert int(v["charlie"]["overlaps"]) == 0


YAW_SET_RAD = 0.5  # ENU


def _yaw(o):
    q = o.pose.pose.orientation
    return np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y**2 + q.z**2))


def _heading_law(push_n):
    def law(o):
        r = o.twist.twist.angular.z
        return (push_n, 0.0, 0.0), (0.0, 0.0, 30.0 * np.sin(YAW_SET_RAD - _yaw(o)) - 10.0 * r)
    return law


def _lockstep_fleet(sim, timeout_s=1.0):
    text = fleet_yaml([
        ("alpha", "lockstep: true"),
        ("bravo", "lockstep: true\ninitial: {eta: {north_m: 20.0}}"),
        ("charlie", "initial: {eta: {east_m: 20.0}}"),  # no controller: not waited for
    ], mode="lockstep", environment=SEA, seed=5, lockstep_timeout_s=timeout_s)
    return sim(text)


def _run_both(ctl_a, ticks_a, ctl_b, ticks_b):
    threads = [threading.Thread(target=c.run, args=(n,)) for c, n in ((ctl_a, ticks_a), (ctl_b, ticks_b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def _lockstep_run(sim, ticks):
    node = _lockstep_fleet(sim)
    # Two controllers, each on a participant of its own; bravo's answers 3 ms late.
    ctl_a = LockstepController(node.peer, "/alpha", _heading_law(40.0))
    slow = _heading_law(20.0)

    def late(o):
        time.sleep(0.003)
        return slow(o)

    ctl_b = LockstepController(Peer(node.domain), "/bravo", late)
    _run_both(ctl_a, ticks, ctl_b, ticks)
    node.stop()
    return ctl_a.odoms, ctl_b.odoms


def test_lockstep_with_two_controllers_is_bit_identical_across_runs(sim):
    ticks = 120
    a1, b1 = _lockstep_run(sim, ticks)
    a2, b2 = _lockstep_run(sim, ticks)
    dedup = lambda odoms: [o for i, o in enumerate(odoms) if i == 0 or o.header.stamp != odoms[i - 1].header.stamp]  # noqa: E731
    a1, b1, a2, b2 = (dedup(x)[:ticks - 5] for x in (a1, b1, a2, b2))
    assert len(a1) == len(a2) == len(b1) == len(b2) == ticks - 5
    # One tick per pair of answers, from t = 0: neither controller is ever skipped.
    assert [stamp_ns(o.header.stamp) for o in a1] == [k * 10_000_000 for k in range(ticks - 5)]
    assert [stamp_ns(o.header.stamp) for o in b1] == [k * 10_000_000 for k in range(ticks - 5)]
    for x, y in ((a1, a2), (b1, b2)):
        for o, q in zip(x, y):
            assert o.header.stamp == q.header.stamp
            assert o.pose == q.pose and o.twist == q.twist, f"differs at {stamp_ns(o.header.stamp)} ns"
    # The loops did something, each its own: both turn toward the set-point, alpha faster ahead.
    assert a1[-1].twist.twist.linear.x > b1[-1].twist.twist.linear.x > 0.05
    assert _yaw(a1[-1]) < np.pi / 2 - 0.02 and _yaw(b1[-1]) < np.pi / 2 - 0.02


def test_lockstep_timeouts_are_counted_per_craft(sim):
    # bravo's controller answers 20 ticks and falls silent: from then on each tick waits
    # the timeout (50 ms) for bravo, counted on bravo's status, never on alpha's.
    node = _lockstep_fleet(sim, timeout_s=0.05)
    diag = node.peer.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    ctl_a = LockstepController(node.peer, "/alpha", _heading_law(40.0))
    ctl_b = LockstepController(Peer(node.domain), "/bravo", _heading_law(20.0))
    t0 = time.monotonic()
    _run_both(ctl_a, 70, ctl_b, 20)
    wall = time.monotonic() - t0
    # The reports sent while alpha's controller still answered (after it stops, alpha
    # times out too).
    reports = diag.take(N=1000)
    assert reports, "a report a second during the run"
    v = {s.name.rsplit(" ", 1)[-1]: {kv.key: kv.value for kv in s.values} for s in reports[-1].status}
    print(f"70 ticks in {wall:.2f} s; timeouts alpha {v['alpha']['lockstep_timeouts']}, bravo {v['bravo']['lockstep_timeouts']}")
    assert v["alpha"]["lockstep_timeouts"] == "0"
    assert int(v["bravo"]["lockstep_timeouts"]) >= 10
    assert v["charlie"]["lockstep_timeouts"] == "0"
    assert wall > 45 * 0.05, "each of bravo's silent ticks waited its timeout"


# robot_localization/srv/SetPose in the rmw_cyclonedds mapping (request id inline).
@dataclass
class PoseWithCovarianceStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovarianceStamped_"):
    header: rt.Header = field(default_factory=rt.Header)
    pose: rt.PoseWithCovariance = field(default_factory=rt.PoseWithCovariance)


@dataclass
class SetPoseRequest(IdlStruct, typename="robot_localization::srv::dds_::SetPose_Request_"):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    pose: PoseWithCovarianceStamped = field(default_factory=PoseWithCovarianceStamped)


@dataclass
class SetPoseResponse(IdlStruct, typename="robot_localization::srv::dds_::SetPose_Response_"):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    structure_needs_at_least_one_field: t.uint8 = 0


def test_one_craft_is_placed_or_reset_while_the_others_go_on(sim):
    node = sim(fleet_yaml([("alpha", ""), ("bravo", "initial: {eta: {north_m: 30.0}}")]))
    p = node.peer
    odom = {n: p.reader(f"/{n}/odom", rt.Odometry, qos=COLLECT_QOS) for n in ("alpha", "bravo")}
    push = p.writer("/alpha/cmd_wrench", rt.Wrench)
    Peer.wait_matched(push)
    for r in odom.values():
        Peer.wait_matched(r)
    t_end = time.monotonic() + 1.0
    while time.monotonic() < t_end:
        push.write(rt.Wrench(force=rt.Vector3(80.0, 0, 0)))
        time.sleep(0.02)
    # bravo to ENU (x 12, y -7), heading ENU yaw 0.3 rad (NED psi = pi/2 - 0.3), at rest.
    yaw = 0.3
    req = SetPoseRequest(pose=PoseWithCovarianceStamped(
        header=rt.Header(frame_id="world"),
        pose=rt.PoseWithCovariance(pose=rt.Pose(position=rt.Point(12.0, -7.0, 0.0),
                                                orientation=rt.Quaternion(0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2))))))
    p.call(p.service_client("/bravo/set_pose", SetPoseRequest, SetPoseResponse), req)
    # Samples sent before the call may still arrive: the first one at the pose is the call's
    # (bravo, at rest 30 m north, does not get there by itself).
    b = Peer.take_until(odom["bravo"], lambda o: abs(o.pose.pose.position.x - 12.0) < 0.01
                        and abs(o.pose.pose.position.y + 7.0) < 0.01, timeout=5)[0]
    assert abs(_yaw(b) - yaw) < 1e-3, _yaw(b)
    a = Peer.latest(odom["alpha"])
    assert a.pose.pose.position.y > 0.1 and a.twist.twist.linear.x > 0.1, "alpha goes on, under way"
    # alpha back to its initial state (origin, at rest); bravo stays where it was put.
    got = p.call(p.service_client("/alpha/reset", rt.TriggerRequest, rt.TriggerResponse), rt.TriggerRequest())
    assert got.success, got.message
    # The first alpha sample at the origin and at rest is the reset's (under way, it does not
    # come back by itself).
    a = Peer.take_until(odom["alpha"], lambda o: abs(o.pose.pose.position.y) < 0.05
                        and abs(o.twist.twist.linear.x) < 0.05, timeout=5)[0]
    b = Peer.latest(odom["bravo"])
    assert abs(b.pose.pose.position.x - 12.0) < 0.05


def test_a_timeline_event_names_its_craft_and_a_parameter_changes_the_one_sea(sim):
    # At 0.5 s a 100 N surge wrench on bravo alone; alpha has no command at all. Then
    # `~/set_parameters` changes the shared current: every craft's environment/current
    # shows it.
    text = fleet_yaml([("alpha", ""), ("bravo", "initial: {eta: {north_m: 30.0}}")],
                      environment="current: {speed_mps: 0.2, direction_to_deg: 90.0}")
    text += "timeline:\n  - {at_s: 0.5, vessel: bravo, wrench: {tau: {x_n: 100.0}, duration_s: 30.0}}\n"
    node = sim(text)
    p = node.peer
    odom = {n: p.reader(f"/{n}/odom", rt.Odometry, qos=COLLECT_QOS) for n in ("alpha", "bravo")}
    current = {n: p.reader(f"/{n}/environment/current", rt.Vector3Stamped, qos=COLLECT_QOS) for n in ("alpha", "bravo")}
    for r in (*odom.values(), *current.values()):
        Peer.wait_matched(r)
    Peer.take_until(odom["bravo"], lambda o: stamp_ns(o.header.stamp) > 3_000_000_000, timeout=10.0)
    a, b = Peer.latest(odom["alpha"]), Peer.latest(odom["bravo"])
    # Both drift east with the current; only bravo is pushed ahead (north, ENU +y) through the water.
    assert b.twist.twist.linear.x > 0.3, b.twist.twist.linear
    assert abs(a.twist.twist.linear.x) < 0.1 * b.twist.twist.linear.x, a.twist.twist.linear
    before = {n: Peer.latest(r).vector for n, r in current.items()}
    assert all(abs(v.x - 0.2) < 1e-9 and abs(v.y) < 1e-9 for v in before.values()), before
    srv = p.service_client("/vessel_sim/set_parameters", rt.SetParametersRequest, rt.SetParametersResponse)
    r = p.call(srv, rt.SetParametersRequest(parameters=[rt.Parameter(
        name="environment.current.speed_mps", value=rt.ParameterValue(type=rt.PARAMETER_DOUBLE, double_value=0.7))]))
    assert [x.successful for x in r.results] == [True], r.results
    for n, reader in current.items():
        got = Peer.take_until(reader, lambda m: abs(m.vector.x - 0.7) < 1e-9, timeout=5.0)[0]
        assert abs(got.vector.y) < 1e-9, (n, got.vector)
