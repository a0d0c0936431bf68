"""Recording: every topic the node publishes decodes with rosbags' ROS 2 Jazzy type store
(the ROS message definitions, independent of this repo's IDL), goes into an MCAP rosbag2
and reads back; and a lockstep closed loop records the same bag twice for one seed."""

import dataclasses

import numpy as np
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

import ros_types as rt
from conftest import COLLECT_QOS, LockstepController, Peer, TF_STATIC_QOS, scenario_yaml, stamp_ns

NS = "/otter"
TYPES = {
    "/clock": (rt.Clock, "rosgraph_msgs/msg/Clock"),
    f"{NS}/odom": (rt.Odometry, "nav_msgs/msg/Odometry"),
    f"{NS}/pose": (rt.PoseStamped, "geometry_msgs/msg/PoseStamped"),
    f"{NS}/twist": (rt.TwistStamped, "geometry_msgs/msg/TwistStamped"),
    f"{NS}/accel": (rt.AccelStamped, "geometry_msgs/msg/AccelStamped"),
    **{f"{NS}/wrench/{w}": (rt.WrenchStamped, "geometry_msgs/msg/WrenchStamped")
       for w in ("wind", "waves", "drift", "current", "thrust", "environment")},
    f"{NS}/environment/wind": (rt.Vector3Stamped, "geometry_msgs/msg/Vector3Stamped"),
    f"{NS}/environment/current": (rt.Vector3Stamped, "geometry_msgs/msg/Vector3Stamped"),
    f"{NS}/environment/wave_elevation": (rt.PointStamped, "geometry_msgs/msg/PointStamped"),
    "/tf": (rt.TFMessage, "tf2_msgs/msg/TFMessage"),
    "/tf_static": (rt.TFMessage, "tf2_msgs/msg/TFMessage"),
    "/diagnostics": (rt.DiagnosticArray, "diagnostic_msgs/msg/DiagnosticArray"),
}


def as_plain(m):
    """A message (cyclonedds dataclass or rosbags message) as nested lists and dicts."""
    if dataclasses.is_dataclass(m):
        return {f.name: as_plain(getattr(m, f.name)) for f in dataclasses.fields(m) if not f.name.startswith("__") and not f.name.isupper()}
    if isinstance(m, np.ndarray):
        return [as_plain(x) for x in m.tolist()]
    if isinstance(m, (list, tuple)):
        return [as_plain(x) for x in m]
    if isinstance(m, (np.floating, np.integer)):
        return m.item()
    return m


def _record(sim, ticks, seed=3):
    node = sim(scenario_yaml(mode="lockstep", rate_hz=50, seed=seed))
    p = node.peer
    readers = {t: p.reader(t, c, qos=TF_STATIC_QOS if t == "/tf_static" else COLLECT_QOS) for t, (c, _) in TYPES.items()}
    for r in readers.values():
        Peer.wait_matched(r)

    def law(o):
        return (30.0, 0.0, 0.0), (0.0, 0.0, 5.0 * np.sin(stamp_ns(o.header.stamp) * 1e-9))

    ctl = LockstepController(p, NS, law)
    ctl.run(ticks)
    got = Peer.collect(readers, 0.3)
    node.stop()
    return got


def test_every_topic_records_and_reads_back_with_ros2_definitions(sim, tmp_path):
    got = _record(sim, 60)
    ts = get_typestore(Stores.ROS2_JAZZY)
    bag = tmp_path / "bag"
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conns = {t: w.add_connection(t, ros_type, typestore=ts) for t, (_, ros_type) in TYPES.items()}
        clock_ns = sorted(stamp_ns(c.clock) for c in got["/clock"])
        for t, samples in got.items():
            assert samples, f"nothing recorded on {t}"
            for s in samples:
                raw = s.serialize()
                decoded = ts.deserialize_cdr(raw, TYPES[t][1])
                assert as_plain(decoded) == as_plain(s), t
                # Stamps come from the simulation clock.
                stamp = s.clock if t == "/clock" else (s.transforms[0].header.stamp if t.startswith("/tf") else s.header.stamp)
                if t not in ("/diagnostics", "/tf_static"):
                    assert stamp_ns(stamp) in clock_ns, t
                w.write(conns[t], stamp_ns(stamp), raw)
    with Reader(bag) as r:
        counts = {}
        for conn, _t, raw in r.messages():
            ts.deserialize_cdr(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
    assert set(counts) == set(TYPES)
    assert counts[f"{NS}/odom"] == len(got[f"{NS}/odom"]) >= 55


def test_same_seed_same_bag(sim):
    a = _record(sim, 80, seed=11)
    b = _record(sim, 80, seed=11)
    for t in TYPES:
        if t == "/diagnostics":
            continue  # wall-clock figures (real-time factor, jitter)
        bytes_a = [s.serialize() for s in a[t]]
        bytes_b = [s.serialize() for s in b[t]]
        # Tick 0 may be offered more than once before the controller answers: compare the
        # distinct messages, in order.
        dedup = lambda xs: [x for i, x in enumerate(xs) if i == 0 or x != xs[i - 1]]  # noqa: E731
        da, db = dedup(bytes_a), dedup(bytes_b)
        n = min(len(da), len(db))
        assert n >= 70 or t == "/tf_static", (t, n)
        assert da[:n] == db[:n], t
