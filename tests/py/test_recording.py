"""Recording: every topic of a running simulator for 30 simulated seconds into MCAP and
sqlite3 rosbag2 files with tools/record.py (rosbags writer, cyclonedds reader), read back with
the ROS 2 Jazzy and Humble type stores: message counts, header stamps monotonic and equal to
/clock, no decode failures, and nothing the node publishes left out."""

import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

import ros_types as rt
from conftest import Peer, next_domain
from loop_support import scenario, set_key

SIM_S, RATE_HZ, PUBLISH_HZ = 30, 100, 50
TICK_NS = 1_000_000_000 // PUBLISH_HZ
STEP_NS = 1_000_000_000 // RATE_HZ  # a ~/step publishes the one physics tick it makes
N_TICKS = SIM_S * PUBLISH_HZ


def _stamps(msg):
    """Every header stamp a message carries (ns); /tf carries one per transform."""
    if hasattr(msg, "header"):
        return [msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec]
    if hasattr(msg, "transforms"):
        return [t.header.stamp.sec * 1_000_000_000 + t.header.stamp.nanosec for t in msg.transforms]
    return []


def _remote(peer, kind):
    peer.refresh_discovery()
    table = peer.publications if kind == "pub" else peer.subscriptions
    return [s for s in table.values() if s.participant_key != peer.dp.guid and s.topic_name.startswith("rt/")]


def _every_tick(topic):
    """Published at every tick (a ~/step publishes each once) and checked tick by tick; the
    others are latched, at 1 Hz of wall time, on events, or at a sensor's own rate."""
    return topic == "/clock" or (
        topic.startswith("/otter/") and topic.split("/")[-1] in ("odom", "pose", "twist", "accel") or "/wrench/" in topic)


def _per_tick(topics):
    return sorted(t for t in topics if _every_tick(t))


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    """Start the simulator at 4x real time and pause it, start both recorders, step the
    paused simulator until each recorder has recorded every per-tick topic (its writers have
    matched the recorders), resume, record until the simulator exits at its duration."""
    from conftest import start_node

    out = tmp_path_factory.mktemp("bags")
    text = scenario("otter_autopilot", mode="faster_than_realtime", real_time_factor=4.0, duration_s=SIM_S + 6,
                    rate_hz=RATE_HZ, publish_rate_hz=PUBLISH_HZ)
    # The peer calls ~/pause in rmw_cyclonedds_cpp's framing.
    text = set_key(text, "namespace", "/otter\n  service_mapping: cyclonedds")
    domain = next_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    peer = Peer(domain)
    node = start_node(text, domain=domain, peer=peer)
    procs = {}
    try:
        pause = peer.service_client("/otter/vessel_sim/pause", rt.SetBoolRequest, rt.SetBoolResponse)
        assert peer.call(pause, rt.SetBoolRequest(data=True)).success
        # Every publication discovered: the node's ~/step service (the last endpoint it
        # creates) and its per-tick topics, the same set twice in a row.
        peer.wait_remote("sub", "rq/otter/vessel_sim/stepRequest")
        deadline = time.monotonic() + 30
        node_topics = set()
        while True:
            seen = {s.topic_name[2:] for s in _remote(peer, "pub")}
            if seen == node_topics and "/otter/odom" in seen and "/clock" in seen:
                break
            assert time.monotonic() < deadline, f"publications still changing: {seen ^ node_topics}"
            node_topics = seen
            time.sleep(0.2)
        ready = {storage: out / f"{storage}.ready" for storage in ("mcap", "sqlite3")}
        for storage in ("mcap", "sqlite3"):
            procs[storage] = subprocess.Popen(
                [sys.executable, str(pathlib.Path(__file__).with_name("record_ready.py")), str(out / storage), "-a",
                 "--storage", storage, "--use-sim-time"],
                env=dict(env, RECORD_READY_TOPICS=",".join(_per_tick(node_topics)), RECORD_READY_FILE=str(ready[storage])),
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            )
        # Matched when the node's topics each have two remote readers (the recorders).
        deadline = time.monotonic() + 30
        while not all(sum(1 for s in _remote(peer, "sub") if s.topic_name == "rt" + t) >= 2 for t in node_topics):
            assert time.monotonic() < deadline, "recorders did not subscribe to every topic"
            time.sleep(0.1)
        # ...and the node's writers have matched them: step until both have recorded a tick
        # on every per-tick topic (a step's samples reach only the readers matched by then).
        step = peer.service_client("/otter/vessel_sim/step", rt.TriggerRequest, rt.TriggerResponse)
        steps = 0
        while not all(f.exists() for f in ready.values()):
            assert time.monotonic() < deadline, f"recorders not matched after {steps} steps"
            assert peer.call(step, rt.TriggerRequest()).success
            steps += 1
            t_wait = time.monotonic() + 0.5
            while not all(f.exists() for f in ready.values()) and time.monotonic() < t_wait:
                time.sleep(0.02)
        print(f"recorders matched after {steps} step(s)")
        assert peer.call(pause, rt.SetBoolRequest(data=False)).success
        node.proc.wait(timeout=SIM_S / 4.0 + 60)
        # The node's writers outlived its loop by 1.5 s, so the last tick was sent before it
        # exited; this leaves the recorders' receive threads time to hand it over.
        time.sleep(1.0)
    finally:
        node.stop()
        for p in procs.values():
            p.send_signal(signal.SIGINT)
        logs = {k: p.communicate(timeout=30) for k, p in procs.items()}
    for k, p in procs.items():
        assert p.returncode == 0, logs[k]
    return {k: out / k for k in procs}, node_topics, logs, steps


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
@pytest.mark.parametrize("distro", [Stores.ROS2_JAZZY, Stores.ROS2_HUMBLE])
def test_every_topic_recorded_and_read_back(bags, storage, distro):
    paths, node_topics, logs, steps = bags
    store = get_typestore(distro)
    per_topic, clock, bag_times = {}, [], {}
    suffix = {"mcap": ".mcap", "sqlite3": ".db3"}[storage]
    assert [f.suffix for f in paths[storage].iterdir() if f.name != "metadata.yaml"] == [suffix]
    assert f"storage_identifier: {storage}" in (paths[storage] / "metadata.yaml").read_text()
    with Reader(paths[storage]) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        for conn, t_bag, raw in reader.messages():
            msg = store.deserialize_cdr(raw, conn.msgtype)  # raises on a decode failure
            per_topic.setdefault(conn.topic, []).append(msg)
            bag_times.setdefault(conn.topic, []).append(t_bag)
            if conn.topic == "/clock":
                clock.append(msg.clock.sec * 1_000_000_000 + msg.clock.nanosec)
    missing = node_topics - set(topics)
    assert not missing, f"not recorded: {missing}; recorder said {logs[storage][1]}"
    assert "skipped" not in logs[storage][1]
    # From the tick at which both recorders had every per-tick topic (one of the steps made
    # while paused) to the last before the exit, every tick, once.
    assert clock == sorted(set(clock)), "/clock increasing"
    # The steps made while paused publish each physics tick (10 ms); once running, every
    # published tick (20 ms). After an odd number of steps the first running tick is one
    # physics step after the last step's, so one more 10 ms gap may follow the steps.
    gaps = [b - a for a, b in zip(clock, clock[1:])]
    assert all(g in (STEP_NS, TICK_NS) for g in gaps[:steps + 1]) and all(g == TICK_NS for g in gaps[steps + 1:]), \
        f"no tick missing on /clock: {[(i, g) for i, g in enumerate(gaps) if g != TICK_NS][:5]} ({steps} steps)"
    assert clock[-1] - clock[0] >= SIM_S * 1_000_000_000, "30 simulated seconds recorded"
    t_ready = max(_stamps(per_topic[t][0])[0] if t != "/clock" else clock[0] for t in _per_tick(node_topics))
    assert t_ready <= clock[0] + (steps - 1) * STEP_NS, "every topic was matched before the resume"
    expected = [c for c in clock if c >= t_ready]
    counts = {t: len(m) for t, m in per_topic.items()}
    print(storage, distro.name, counts)
    clock_set = set(clock)
    for topic, msgs in per_topic.items():
        stamps = [s for m in msgs for s in _stamps(m)]
        if topic == "/tf_static":
            assert len(msgs) == 1  # latched: one message, received although sent before the match
            continue
        if not stamps:
            continue
        if topic == "/diagnostics":
            # Published once a second of wall time, stamped with the last published tick:
            # a /clock value (one before the first recorded tick may precede the recording).
            assert all(s in clock_set for s in stamps if s >= clock[0]), f"/diagnostics: {stamps}"
            assert all(s % STEP_NS == 0 and clock[0] - TICK_NS <= s <= clock[-1] for s in stamps)
            assert stamps == sorted(stamps)
            continue
        assert all(s in clock_set for s in stamps), f"{topic}: stamps not on /clock: {[s for s in stamps if s not in clock_set][:5]}, clock {clock[:3]}..{clock[-3:]}"
        heads = [_stamps(m)[0] for m in msgs]
        assert all(b > a for a, b in zip(heads, heads[1:])), f"{topic}: stamps not increasing"
        assert all(b >= a for a, b in zip(bag_times[topic], bag_times[topic][1:])), f"{topic}: bag time"
        if _every_tick(topic):
            # Every tick once: the same count as /clock, the same stamps.
            assert [h for h in heads if h >= t_ready] == expected, topic
    assert counts["/otter/odom"] == len(clock) >= N_TICKS
    assert counts.get("/diagnostics", 0) >= 2  # 1 Hz of wall time, 7.5 s
