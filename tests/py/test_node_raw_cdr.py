"""The node's bytes on the wire decoded by rosbags with the ROS 2 message definitions (not
by our IDL): each topic's raw CDR payload, as the DDS reader received it from RustDDS,
deserialises with the type store of the distribution built for (Jazzy by default) to the values Cyclone decodes with tests/py/ros_types,
and rosbags serialises the message back to the same bytes."""

import os
import time

from cyclonedds._clayer import ddspy_take
from cyclonedds.core import InstanceState, SampleState, ViewState
from rosbags.typesys import Stores, get_typestore

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml

NS = "/otter"
ENV = """wind: {speed_mps: 6.0, direction_from_deg: 45}
current: {speed_mps: 0.3, direction_to_deg: 90}
waves: {spectrum: jonswap, hs_m: 1.0, tp_s: 6.0, direction_from_deg: 30}"""
TOPICS = {
    "/clock": (rt.Clock, "rosgraph_msgs/msg/Clock"),
    f"{NS}/odom": (rt.Odometry, "nav_msgs/msg/Odometry"),
    f"{NS}/accel": (rt.AccelStamped, "geometry_msgs/msg/AccelStamped"),
    f"{NS}/wrench/waves": (rt.WrenchStamped, "geometry_msgs/msg/WrenchStamped"),
    f"{NS}/environment/wind": (rt.Vector3Stamped, "geometry_msgs/msg/Vector3Stamped"),
    f"{NS}/environment/wave_elevation": (rt.PointStamped, "geometry_msgs/msg/PointStamped"),
    "/tf": (rt.TFMessage, "tf2_msgs/msg/TFMessage"),
    "/diagnostics": (rt.DiagnosticArray, "diagnostic_msgs/msg/DiagnosticArray"),
}
_ANY = SampleState.Any | ViewState.Any | InstanceState.Any


def _raw(reader, n=1000):
    """The serialized payloads waiting in `reader` (encapsulation header + CDR), undecoded."""
    return [bytes(data) for data, info in ddspy_take(reader._ref, _ANY, n) if info.valid_data]


def _stamp(m):
    """A message's time, whichever decoder made it: /clock's clock, /tf's first transform's
    stamp, else the header's."""
    if hasattr(m, "clock"):
        t = m.clock
    elif hasattr(m, "transforms"):
        t = m.transforms[0].header.stamp
    else:
        t = m.header.stamp
    return (t.sec, t.nanosec)


def _same(a, b, path="msg"):
    """Field-by-field equality of a rosbags message and a cyclonedds one."""
    if hasattr(b, "__dataclass_fields__"):
        for name in b.__dataclass_fields__:
            _same(getattr(a, name), getattr(b, name), f"{path}.{name}")
    elif isinstance(b, (list, tuple)) or (hasattr(a, "shape") and not isinstance(b, (int, float, str))):
        assert len(a) == len(b), f"{path}: {len(a)} vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: rosbags {a!r}, cyclonedds {b!r}"


def test_raw_cdr_of_every_topic_decodes_with_the_ros2_definitions(sim):
    # The distribution the binary under test was built for (test_node_distro.py).
    distro = {"jazzy": Stores.ROS2_JAZZY, "humble": Stores.ROS2_HUMBLE}[os.environ.get("VESSEL_SIM_DISTRO", "jazzy")]
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, environment=ENV))
    p = node.peer
    store = get_typestore(distro)
    pairs = {}
    for topic, (cls, _) in TOPICS.items():
        raw = p.reader(topic, cls, qos=COLLECT_QOS)
        typed = p.reader(topic, cls, qos=COLLECT_QOS)
        Peer.wait_matched(raw)
        Peer.wait_matched(typed)
        pairs[topic] = (raw, typed)
    # Both readers of a topic get the same samples; /diagnostics comes once a second.
    got = {t: ([], []) for t in TOPICS}
    deadline = time.monotonic() + 10
    while any(len(r) < 4 or len(c) < 4 for r, c in got.values()):
        assert time.monotonic() < deadline, {t: (len(r), len(c)) for t, (r, c) in got.items()}
        for t, (raw, typed) in pairs.items():
            got[t][0].extend(_raw(raw))
            got[t][1].extend(typed.take(N=1000))
        time.sleep(0.01)
    for topic, (raws, typed) in got.items():
        ros_type = TOPICS[topic][1]
        # The two readers matched at slightly different times: pair their samples by stamp.
        by_stamp = {_stamp(m): m for m in typed}
        pairs = [(d, by_stamp.get(_stamp(store.deserialize_cdr(d, ros_type)))) for d in raws]
        pairs = [(d, m) for d, m in pairs if m is not None]
        n = len(pairs)
        assert n >= 3, f"{topic}: {n} samples in both readers"
        for data, msg in pairs:
            # Little-endian plain CDR (RustDDS writes CDR_LE: 00 01), as rmw does.
            assert data[:2] == b"\x00\x01", f"{topic}: encapsulation {data[:4].hex()}"
            decoded = store.deserialize_cdr(data, ros_type)
            _same(decoded, msg, topic)
            # Serialized again by rosbags: the same bytes, followed by the zero padding the
            # writer appends up to a multiple of 4 (RustDDS leaves the encapsulation options,
            # where XCDR would count that padding, at 0; ROS 2 readers ignore trailing bytes).
            again = bytes(store.serialize_cdr(decoded, ros_type))
            assert data[:len(again)] == again, f"{topic}: re-serialised bytes differ"
            assert len(data) == (len(again) + 3) // 4 * 4 and set(data[len(again):]) <= {0}, (len(data), len(again))
        print(f"{topic}: {n} samples, {len(raws[0])} bytes each, decoded by rosbags {distro.name}")
