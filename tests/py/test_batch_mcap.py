"""`vessel-sim batch --out run.mcap`: the rosbag2 MCAP file read back with rosbags (ROS 2
Jazzy and Humble type stores) holds, message for message, what the node publishes for the
same scenario in lockstep (state topics, /tf, /tf_static and every sensor, same topics,
types, frame ids and stamps) as an independent DDS peer (cyclonedds) receives it; its
schemas are the ROS message definitions as rosbags generates them; the state topics come
at the publish rate."""
import subprocess

from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from conftest import COLLECT_QOS, TF_STATIC_QOS, LockstepController, Peer, scenario_yaml, sim_binary, stamp_ns
from test_node_bag import TYPES as STATE_TYPES, as_plain
from test_node_sensors import SENSORS, TOPICS as SENSOR_TOPICS

NS = "/otter"
RATE_HZ = 20
STEP_NS = 1_000_000_000 // RATE_HZ
SENSOR_TYPES = {
    "Imu": "sensor_msgs/msg/Imu",
    "NavSatFix": "sensor_msgs/msg/NavSatFix",
    "TwistWithCovarianceStamped": "geometry_msgs/msg/TwistWithCovarianceStamped",
    "MagneticField": "sensor_msgs/msg/MagneticField",
    "FluidPressure": "sensor_msgs/msg/FluidPressure",
    "Vector3Stamped": "geometry_msgs/msg/Vector3Stamped",
}


def scenario(publish_rate_hz=RATE_HZ):
    # Wind, waves and current, the Otter's propellers held by the scenario (no ROS thruster
    # command), a turn from the timeline, and every kind of sensor with latencies.
    return scenario_yaml(mode="lockstep", rate_hz=RATE_HZ, publish_rate_hz=publish_rate_hz,
                         vessel="otter_consistent", seed=5,
                         environment="wind: {speed_mps: 6.0, direction_from_deg: 45.0}\n"
                                     "waves: {spectrum: jonswap, hs_m: 0.5, tp_s: 5.0, direction_from_deg: 30.0, n_frequencies: 40}\n"
                                     "current: {speed_mps: 0.3, direction_to_deg: 100.0}") \
        + SENSORS + "commands:\n  thruster_speed: {port: 80.0, starboard: 80.0}\n" \
        + "timeline:\n  - at_s: 1.0\n    thruster_speed: {port: 40.0, starboard: 90.0}\n"


def all_types():
    types = {t: v for t, v in STATE_TYPES.items() if t != "/diagnostics"}
    for topic, cls, *_ in SENSOR_TOPICS:
        types[f"{NS}/{topic}"] = (cls, SENSOR_TYPES[cls.__name__])
    return types


def stamp_of(topic, m):
    if topic == "/clock":
        return stamp_ns(m.clock)
    if topic.startswith("/tf"):
        return stamp_ns(m.transforms[0].header.stamp)
    return stamp_ns(m.header.stamp)


def batch_bag(tmp_path, text, duration_s, name="run"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    out = tmp_path / f"{name}.mcap"
    subprocess.run([str(sim_binary()), "batch", str(path), "--duration", str(duration_s), "--out", str(out)],
                   check=True, timeout=120)
    return out


# Sensor messages are logged when the node delivers them: their stamp plus the latency.
LATENCY_NS = {f"{NS}/{topic}": round(latency * 1e9) for topic, _, _, _, latency in SENSOR_TOPICS}


def read_bag(path, store):
    ts = get_typestore(store)
    msgs = {}
    with Reader(path) as r:
        conns = {c.topic: c for c in r.connections}
        for c, t, raw in r.messages():
            m = ts.deserialize_cdr(raw, c.msgtype)
            assert t == stamp_of(c.topic, m) + LATENCY_NS.get(c.topic, 0), (c.topic, t)
            msgs.setdefault(c.topic, []).append(m)
    return conns, msgs


def test_bag_equals_what_the_node_publishes_in_lockstep(sim, tmp_path):
    text = scenario()
    types = all_types()
    # The node records what it publishes too (`vessel-sim run --record`).
    node_bag = tmp_path / "node.mcap"
    node = sim(text, extra_args=["--record", str(node_bag)])
    p = node.peer
    readers = {t: p.reader(t, cls, qos=TF_STATIC_QOS if t == "/tf_static" else COLLECT_QOS)
               for t, (cls, _) in types.items()}
    for r in readers.values():
        Peer.wait_matched(r)
    ticks = 50
    ctl = LockstepController(p, NS, lambda o: ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    ctl.run(ticks)
    got = Peer.collect(readers, 0.5)
    node.stop()
    last = max(stamp_ns(o.header.stamp) for o in ctl.odoms)
    assert last >= ticks * STEP_NS - STEP_NS

    bag = batch_bag(tmp_path, text, 4.0)
    jazzy_conns, jazzy = read_bag(bag, Stores.ROS2_JAZZY)
    _, humble = read_bag(bag, Stores.ROS2_HUMBLE)
    _, recorded = read_bag(node_bag, Stores.ROS2_HUMBLE)
    assert set(jazzy) == set(types), set(jazzy) ^ set(types)
    ts = get_typestore(Stores.ROS2_JAZZY)
    for topic, (_, ros_type) in types.items():
        c = jazzy_conns[topic]
        assert c.msgtype == ros_type and c.ext.serialization_format == "cdr", topic
        # The schema is the .msg text with its dependencies, as ROS 2 Jazzy defines them.
        assert c.msgdef.data == ts.generate_msgdef(ros_type, ros_version=2)[0], topic
        assert [as_plain(m) for m in humble[topic]] == [as_plain(m) for m in jazzy[topic]], topic
        in_bag = {}
        for m in jazzy[topic]:
            assert stamp_of(topic, m) not in in_bag, (topic, "stamp twice")
            in_bag[stamp_of(topic, m)] = as_plain(m)
        seen = {}
        for s in got[topic]:
            st = stamp_of(topic, s)
            if st > last:
                continue   # published beyond the last answered tick
            # Lockstep offers tick 0 again until the controller answers: the same message.
            assert seen.setdefault(st, as_plain(s)) == as_plain(s), (topic, st)
        assert seen, f"the node published nothing on {topic}"
        for st, m in seen.items():
            assert st in in_bag, (topic, st)
            assert in_bag[st] == m, (topic, st)
        # The node's own bag: what it published (tick 0 as often as it offered it), every
        # message also in the batch bag.
        in_node_bag = {}
        for m in recorded[topic]:
            assert in_node_bag.setdefault(stamp_of(topic, m), as_plain(m)) == as_plain(m), topic
        assert set(seen) <= set(in_node_bag), topic
        for st, m in in_node_bag.items():
            assert in_bag[st] == m, (topic, st)
        # The bag misses nothing the node published up to the last answered tick (samples
        # measured later than the longest latency before it are still on their way).
        cut = last - 200_000_000
        assert set(s for s in in_bag if s <= cut) == set(s for s in seen if s <= cut), topic


def test_state_topics_at_the_publish_rate_sensors_at_their_own(tmp_path):
    bag = batch_bag(tmp_path, scenario(publish_rate_hz=5), 3.0)
    _, msgs = read_bag(bag, Stores.ROS2_JAZZY)
    for topic in ("/clock", f"{NS}/odom", f"{NS}/wrench/waves", "/tf"):
        stamps = [stamp_of(topic, m) for m in msgs[topic]]
        assert stamps == list(range(0, 3_000_000_001, 200_000_000)), topic
    assert [m.header.frame_id for m in msgs[f"{NS}/odom"]] == ["world"] * 16
    assert msgs[f"{NS}/odom"][0].child_frame_id == "otter/base_link"
    # The IMU at 20 Hz with 0.1 s latency: every 50 ms from the first step's sample to 2.9 s.
    imu = [stamp_of("", m) for m in msgs[f"{NS}/sensors/imu/imu"]]
    assert imu == list(range(50_000_000, 2_900_000_001, 50_000_000))
    assert len(msgs["/tf_static"]) == 1


def test_foxglove_mcap_reader_decodes_the_bag_and_its_rosbag2_metadata(tmp_path):
    # Foxglove's own MCAP reader (its summary and indexes, and a plain scan of the records)
    # with its ROS 2 decoder (it parses the ros2msg schemas itself): the same messages as
    # rosbags; the rosbag2 metadata record agrees with the file's statistics.
    from mcap.reader import NonSeekingReader, make_reader
    from mcap_ros2.decoder import DecoderFactory
    from ruamel.yaml import YAML

    bag = batch_bag(tmp_path, scenario(publish_rate_hz=10), 2.0)
    _, by_rosbags = read_bag(bag, Stores.ROS2_JAZZY)
    with open(bag, "rb") as f:
        r = make_reader(f, decoder_factories=[DecoderFactory()])
        assert r.get_header().profile == "ros2"
        summary = r.get_summary()
        decoded = {}
        for schema, channel, message, m in r.iter_decoded_messages(log_time_order=False):
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            assert "offered_qos_profiles" in channel.metadata
            decoded.setdefault(channel.topic, []).append(m)
        (meta,) = list(r.iter_metadata())
    with open(bag, "rb") as f:
        scanned = sum(1 for _ in NonSeekingReader(f).iter_messages())
    assert set(decoded) == set(by_rosbags)
    for topic, msgs in decoded.items():
        def plain(m):
            if hasattr(m, "__slots__"):
                return {k: plain(getattr(m, k)) for k in m.__slots__}
            if isinstance(m, (list, tuple)):
                return [plain(x) for x in m]
            return m
        # Both readers give the bag's order within a topic: the same values, field by field.
        assert [plain(m) for m in msgs] == [as_plain(m) for m in by_rosbags[topic]], topic
    counts = summary.statistics.channel_message_counts
    assert scanned == summary.statistics.message_count == sum(len(v) for v in decoded.values())
    assert meta.name == "rosbag2"
    info = YAML(typ="safe").load(meta.metadata["serialized_metadata"])
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert info["message_count"] == summary.statistics.message_count
    by_topic = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    for cid, channel in summary.channels.items():
        t = by_topic[channel.topic]
        assert t["message_count"] == counts[cid]
        assert t["topic_metadata"]["type"] == summary.schemas[channel.schema_id].name
    assert info["duration"]["nanoseconds"] == summary.statistics.message_end_time - summary.statistics.message_start_time
