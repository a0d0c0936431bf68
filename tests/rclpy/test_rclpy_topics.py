"""Every topic the node publishes, as rclpy sees it in the ROS graph, subscribed with rclpy's
default QoS (reliable, volatile, depth 10) and with its sensor-data QoS (best effort, depth
5): each type the wheels carry decodes, and every header stamp is a /clock value."""

import importlib

from geometry_msgs.msg import Vector3, Wrench
from rcl_interfaces.msg import Log, ParameterEvent
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock

from conftest import stamp_ns

NS = "/otter"
SCENARIO = """simulation: {rate_hz: 50, mode: realtime, seed: 1}
ros: {namespace: /otter, publish_rate_hz: 50}
vessel: otter
environment:
  wind: {speed_mps: 6.0, direction_from_deg: 45, gusts: {spectrum: norsok}}
  current: {speed_mps: 0.3, direction_to_deg: 90}
  waves: {spectrum: jonswap, hs_m: 0.8, tp_s: 4.5, direction_from_deg: 0}
"""
# What the topic table of docs/ros-interface.md promises, as ROS 2 type names.
EXPECTED = {
    f"{NS}/odom": "nav_msgs/msg/Odometry",
    f"{NS}/pose": "geometry_msgs/msg/PoseStamped",
    f"{NS}/twist": "geometry_msgs/msg/TwistStamped",
    f"{NS}/accel": "geometry_msgs/msg/AccelStamped",
    **{f"{NS}/wrench/{w}": "geometry_msgs/msg/WrenchStamped"
       for w in ("wind", "waves", "drift", "current", "thrust", "environment")},
    f"{NS}/environment/wind": "geometry_msgs/msg/Vector3Stamped",
    f"{NS}/environment/current": "geometry_msgs/msg/Vector3Stamped",
    f"{NS}/environment/wave_elevation": "geometry_msgs/msg/PointStamped",
    "/clock": "rosgraph_msgs/msg/Clock",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/parameter_events": "rcl_interfaces/msg/ParameterEvent",
    "/rosout": "rcl_interfaces/msg/Log",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    f"{NS}/robot_description": "std_msgs/msg/String",
    **{f"{NS}/markers/{m}": "visualization_msgs/msg/MarkerArray" for m in ("sea", "loads", "environment", "track")},
}
# Sent once, transient local (as robot_state_publisher): a late reader asks for it with that QoS.
LATCHED = {f"{NS}/robot_description"}
# At their own rate (ros.markers_rate_hz, 5 Hz by default).
MARKERS = {t for t in EXPECTED if "/markers/" in t}
# Types the PyPI wheels do not carry (there is no tf2_msgs wheel).
NOT_ON_PYPI = {"tf2_msgs"}
# Published only on an event: /rosout when the node logs, /parameter_events on a change.
ON_EVENT = {"/rosout", "/parameter_events"}


def message_class(type_name):
    pkg, _, name = type_name.split("/")
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except ImportError:
        return None


def test_every_published_topic_with_default_and_sensor_data_qos(sim, ros):
    node = sim(SCENARIO)
    peer = ros(node.domain, name="topic_reader")
    n = peer.node
    published = {}

    def graph_complete():
        # The node's name reaches the graph (ros_discovery_info) after its endpoints do.
        published.clear()
        for topic, types in n.get_topic_names_and_types():
            infos = [i for i in n.get_publishers_info_by_topic(topic)
                     if (i.node_namespace, i.node_name) == (NS, "vessel_sim")]
            if infos:
                assert len(types) == 1, f"{topic} carries {types}: one type per topic"
                published[topic] = (types[0], infos[0].qos_profile)
        return all(published.get(t, (None,))[0] == ty for t, ty in EXPECTED.items())

    try:
        peer.spin_until(graph_complete, timeout=10.0, what="the node's publishers in the graph")
    except AssertionError:
        missing = {t: ty for t, ty in EXPECTED.items() if published.get(t, (None,))[0] != ty}
        raise AssertionError(f"not published by /otter/vessel_sim with the type of docs/ros-interface.md: {missing}") from None

    # The QoS of docs/ros-interface.md: rclcpp's default (reliable, volatile) but /tf_static (transient local).
    for topic, (_, qos) in published.items():
        assert qos.reliability == ReliabilityPolicy.RELIABLE, topic
        if topic in ON_EVENT:
            continue  # either durability serves every reader
        latched = topic == "/tf_static" or topic in LATCHED
        want = DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE
        assert qos.durability == want, f"{topic}: {qos.durability}"

    got, skipped = {}, set()
    for topic, (type_name, _) in published.items():
        cls = message_class(type_name)
        if cls is None:
            skipped.add(type_name.split("/")[0])
            continue
        if topic in MARKERS:
            continue  # decoded in test_rclpy_markers; their 140 kB sea frames would hold up this executor
        if topic in LATCHED:
            qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
            got[(topic, "transient_local")] = peer.collector(cls, topic, qos)
            continue
        for label, qos in (("default", 10), ("sensor_data", qos_profile_sensor_data)):
            got[(topic, label)] = peer.collector(cls, topic, qos)
    assert skipped <= NOT_ON_PYPI, f"types rclpy cannot import: {skipped}"

    # /rosout needs a record: one command, then none, trips the watchdog (1 s) and its warning.
    cmd = n.create_publisher(Wrench, f"{NS}/cmd_wrench", 10)
    peer.spin_until(lambda: cmd.get_subscription_count() >= 1, what="cmd_wrench matched")
    cmd.publish(Wrench(force=Vector3(x=10.0)))
    # /parameter_events needs a change: one set through rclpy's parameter client.
    client = AsyncParameterClient(n, f"{NS}/vessel_sim")
    assert client.wait_for_services(timeout_sec=10.0)
    future = client.set_parameters([Parameter("environment.wind.speed_mps", value=7.0)])
    peer.executor.spin_until_future_complete(future, timeout_sec=10.0)
    assert future.result().results[0].successful
    peer.spin_for(2.5)  # /diagnostics is 1 Hz

    def warned(label):
        return any(m.level == Log.WARN and "no command" in m.msg for m in got[("/rosout", label)])
    # A command that reached the node before its reader had matched ours is lost, and so is the
    # watchdog's one warning: command again (each command re-arms the watchdog) until both
    # readers have the warning, a few times at most.
    for _ in range(5):
        if warned("default") and warned("sensor_data"):
            break
        cmd.publish(Wrench(force=Vector3(x=10.0)))
        peer.spin_for(1.6)

    counts = {k: len(v) for k, v in got.items()}
    print("messages in 2.5 s:", {f"{t} [{q}]": c for (t, q), c in sorted(counts.items())})
    silent = [k for k, c in counts.items() if c == 0 and k[0] not in ON_EVENT]
    assert not silent, f"no message: {silent}"
    for topic in ON_EVENT:
        assert counts[(topic, "default")] >= 1 and counts[(topic, "sensor_data")] >= 1, topic
    for (topic, label), c in counts.items():
        if topic not in EXPECTED or topic in ON_EVENT | LATCHED | MARKERS or topic == "/diagnostics":
            continue  # sensors publish at rates of their own; at least one message each, above
        assert c >= 50, f"{topic} [{label}]: {c} messages in 2.5 s at 50 Hz"

    # Every header stamp is a /clock value (the state of one tick), both QoS alike.
    ticks = {stamp_ns(m.clock) for m in got[("/clock", "default")]} | {
        stamp_ns(m.clock) for m in got[("/clock", "sensor_data")]}
    for (topic, label), msgs in got.items():
        stamped = [m for m in msgs if hasattr(m, "header")]
        for m in stamped[:-1]:  # the newest may have come before its /clock
            assert stamp_ns(m.header.stamp) in ticks or stamp_ns(m.header.stamp) < min(ticks), (topic, label)
    odom = got[(f"{NS}/odom", "default")][-1]
    assert odom.header.frame_id == "world" and odom.child_frame_id == "otter/base_link"
    events = [e for e in got[("/parameter_events", "default")] if e.node == f"{NS}/vessel_sim"]
    assert isinstance(events[0], ParameterEvent) and isinstance(got[("/clock", "default")][0], Clock)
    assert {p.name for p in events[-1].changed_parameters} >= {"environment.wind.speed_mps"}
    for label in ("default", "sensor_data"):
        warnings = [m for m in got[("/rosout", label)] if m.level == Log.WARN and m.name == "vessel_sim"]
        assert any("no command" in m.msg for m in warnings), got[("/rosout", label)]
