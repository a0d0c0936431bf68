"""Every topic of the node over real DDS, seen by an independent implementation (Cyclone):
discovered under its ROS 2 DDS name and type, decoded field by field, stamps equal /clock,
frames as REP 103/105 say, /clock single-typed."""

import math

import vessel_files as vessel_file
import ros_types as rt
from conftest import COLLECT_QOS, Peer, TF_STATIC_QOS, scenario_yaml, stamp_ns

NS = "/otter"
NODE = "vessel_sim"

PUBLISHED = {
    "rt/clock": rt.Clock,
    f"rt{NS}/odom": rt.Odometry,
    f"rt{NS}/pose": rt.PoseStamped,
    f"rt{NS}/twist": rt.TwistStamped,
    f"rt{NS}/accel": rt.AccelStamped,
    **{f"rt{NS}/wrench/{w}": rt.WrenchStamped for w in ("wind", "waves", "drift", "current", "thrust", "environment")},
    f"rt{NS}/environment/wind": rt.Vector3Stamped,
    f"rt{NS}/environment/current": rt.Vector3Stamped,
    f"rt{NS}/environment/wave_elevation": rt.PointStamped,
    "rt/tf": rt.TFMessage,
    "rt/tf_static": rt.TFMessage,
    "rt/diagnostics": rt.DiagnosticArray,
}
SUBSCRIBED = {
    f"rt{NS}/cmd_wrench": rt.Wrench,
    f"rt{NS}/cmd_wrench_stamped": rt.WrenchStamped,
    f"rt{NS}/thrusters/cmd": rt.Float64MultiArray,
    f"rt{NS}/thrusters/port/cmd": rt.Float64,
    f"rt{NS}/thrusters/starboard/cmd": rt.Float64,
}
SERVICES = {
    "reset": "std_srvs::srv::dds_::Trigger_",
    "pause": "std_srvs::srv::dds_::SetBool_",
    "step": "std_srvs::srv::dds_::Trigger_",
    "get_parameters": "rcl_interfaces::srv::dds_::GetParameters_",
    "set_parameters": "rcl_interfaces::srv::dds_::SetParameters_",
    "list_parameters": "rcl_interfaces::srv::dds_::ListParameters_",
    "describe_parameters": "rcl_interfaces::srv::dds_::DescribeParameters_",
    "get_parameter_types": "rcl_interfaces::srv::dds_::GetParameterTypes_",
}


def test_every_endpoint_is_discovered_with_its_ros2_type(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    p = node.peer
    for topic, cls in PUBLISHED.items():
        found = p.wait_remote("pub", topic, 1)
        assert len(found) == 1, topic
        assert found[0].type_name == rt.dds_type_name(cls), topic
    for topic, cls in SUBSCRIBED.items():
        found = p.wait_remote("sub", topic, 1)
        assert len(found) == 1, topic
        assert found[0].type_name == rt.dds_type_name(cls), topic
    for srv, ty in SERVICES.items():
        rq = p.wait_remote("sub", f"rq{NS}/{NODE}/{srv}Request", 1)
        rr = p.wait_remote("pub", f"rr{NS}/{NODE}/{srv}Reply", 1)
        assert (len(rq), len(rr)) == (1, 1), srv
        assert rq[0].type_name == ty + "Request_" and rr[0].type_name == ty + "Response_", srv
    # /clock is single-typed: nobody in the node reads or writes it as builtin_interfaces/Time.
    p.refresh_discovery()
    clock_types = {s.type_name for s in list(p.publications.values()) + list(p.subscriptions.values())
                   if s.topic_name == "rt/clock" and s.participant_key != p.dp.guid}
    assert clock_types == {rt.dds_type_name(rt.Clock)}
    # rclcpp's default QoS on the state topics: reliable, volatile (history depth is not
    # announced in discovery, so it is not checked here).
    q = p.remote("pub", f"rt{NS}/odom")[0].qos
    assert "Reliability.Reliable" in repr(q) and "Durability.Volatile" in repr(q)
    q = p.remote("pub", "rt/tf_static")[0].qos
    assert "TransientLocal" in repr(q)


def _quat_rotate(q, v):
    # v' = q v q*, q = (x, y, z, w)
    x, y, z, w = q.x, q.y, q.z, q.w
    vx, vy, vz = v
    tx = 2 * (y * vz - z * vy)
    ty = 2 * (z * vx - x * vz)
    tz = 2 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx))


def test_state_topics_decode_and_agree_with_clock_and_each_other(sim):
    # Heading 90 deg (NED: bow East) so that the ENU conversion is visible.
    text = scenario_yaml(mode="realtime", rate_hz=50) + "initial:\n  eta: {north_m: 10, east_m: 20, yaw_deg: 90}\n  nu: {u_mps: 1}\n"
    node = sim(text)
    p = node.peer
    readers = {t: p.reader(t[2:], c, qos=COLLECT_QOS) for t, c in PUBLISHED.items() if t != "rt/tf_static"}
    static = p.reader("/tf_static", rt.TFMessage, qos=TF_STATIC_QOS)
    for r in readers.values():
        Peer.wait_matched(r)
    # A window of samples from every topic at once, joined on their stamps.
    samples = Peer.collect(readers, 1.6)
    for t, got in samples.items():
        assert len(got) >= (1 if "diagnostics" in t else 40), f"{t}: {len(got)} samples in 1.6 s at 50 Hz"
    clocks = {stamp_ns(c.clock) for c in samples["rt/clock"]}
    odoms = samples[f"rt{NS}/odom"]
    joined = [o for o in odoms if stamp_ns(o.header.stamp) in clocks]
    assert len(joined) >= len(odoms) - 2, "odometry stamps are /clock times"
    # Stamps advance by exactly one tick (50 Hz) in real time.
    steps = {b - a for a, b in zip(sorted(clocks), sorted(clocks)[1:])}
    assert steps == {20_000_000}
    o = odoms[-1]
    assert o.header.frame_id == "world" and o.child_frame_id == "otter/base_link"
    # Pose in ENU: x = East ~ 20, y = North ~ 10; NED heading 90 deg = ENU yaw 0.
    assert abs(o.pose.pose.position.x - 20) < 1.0 and abs(o.pose.pose.position.y - 10) < 1.0
    q = o.pose.pose.orientation
    assert abs(math.sqrt(q.x**2 + q.y**2 + q.z**2 + q.w**2) - 1) < 1e-9
    bow = _quat_rotate(q, (1, 0, 0))
    assert bow[0] > 0.99, f"bow points East (ENU +x): {bow}"
    # Twist in the body frame (FLU): moving ahead at about 1 m/s.
    assert 0.2 < o.twist.twist.linear.x < 1.2
    # pose, twist and tf carry the same numbers as odom at the same stamp.
    by_stamp = lambda msgs, f: {stamp_ns(f(m)): m for m in msgs}  # noqa: E731
    poses = by_stamp(samples[f"rt{NS}/pose"], lambda m: m.header.stamp)
    twists = by_stamp(samples[f"rt{NS}/twist"], lambda m: m.header.stamp)
    tfs = by_stamp(samples["rt/tf"], lambda m: m.transforms[0].header.stamp)
    odoms2 = odoms
    matched = 0
    for od in odoms2:
        s = stamp_ns(od.header.stamp)
        if s in poses and s in twists and s in tfs:
            matched += 1
            assert poses[s].pose == od.pose.pose and poses[s].header.frame_id == "world"
            assert twists[s].twist == od.twist.twist and twists[s].header.frame_id == "otter/base_link"
            tf = tfs[s].transforms[0]
            assert (tf.header.frame_id, tf.child_frame_id) == ("world", "otter/base_link")
            assert (tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z) == (
                od.pose.pose.position.x, od.pose.pose.position.y, od.pose.pose.position.z)
    assert matched >= 40
    for t in [f"rt{NS}/accel"] + [f"rt{NS}/wrench/{w}" for w in ("wind", "waves", "drift", "current", "thrust", "environment")]:
        m = samples[t][-1]
        assert m.header.frame_id == "otter/base_link", t
    for t in (f"rt{NS}/environment/wind", f"rt{NS}/environment/current", f"rt{NS}/environment/wave_elevation"):
        assert samples[t][-1].header.frame_id == "world", t
    # Calm scenario: no wind, no current.
    assert samples[f"rt{NS}/environment/wind"][-1].vector == rt.Vector3()
    d = samples["rt/diagnostics"][-1]
    keys = {kv.key for kv in d.status[0].values}
    assert {"real_time_factor", "overruns", "commands_dropped", "command_age_s", "watchdog"} <= keys
    # Static frames: companions and one frame per thruster at the vessel file's position (FLU).
    st = Peer.take_until(static, count=1)[0]
    by_child = {t.child_frame_id: t for t in st.transforms}
    assert by_child["world_ned"].header.frame_id == "world"
    assert by_child["otter/base_link_frd"].header.frame_id == "otter/base_link"
    # world -> world_ned maps NED North (x) to ENU y.
    assert all(abs(a - b) < 1e-12 for a, b in zip(_quat_rotate(by_child["world_ned"].transform.rotation, (1, 0, 0)), (0, 1, 0)))
    for th in vessel_file.thrusters("otter"):
        t = by_child[f"otter/thruster_{th['name']}"]
        x, y, z = th["position_m"]
        assert (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z) == (x, -y, -z)


def test_ned_frd_frames_when_the_scenario_asks(sim):
    text = scenario_yaml(mode="realtime", rate_hz=50, ros_extra="frames: ned_frd") + "initial:\n  eta: {north_m: 10, east_m: 20, yaw_deg: 90}\n"
    node = sim(text)
    r = node.peer.reader(f"{NS}/odom", rt.Odometry)
    Peer.wait_matched(r)
    o = Peer.take_until(r, count=3)[-1]
    assert (o.header.frame_id, o.child_frame_id) == ("world_ned", "otter/base_link_frd")
    assert abs(o.pose.pose.position.x - 10) < 0.5 and abs(o.pose.pose.position.y - 20) < 0.5
    bow = _quat_rotate(o.pose.pose.orientation, (1, 0, 0))
    assert bow[1] > 0.99, "NED: bow East is +y"
