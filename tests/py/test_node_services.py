"""~/reset, ~/pause and ~/step over real DDS in the rmw_cyclonedds service framing (16-byte
header in the payload). Fast DDS's framing is tested with real rclpy clients
(tests/rclpy/test_rclpy_services.py)."""

import time

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml, stamp_ns

NS = "/otter"
SRV = f"{NS}/vessel_sim"
TICK_NS = 20_000_000  # 50 Hz, every tick published


def _clock(p):
    r = p.reader("/clock", rt.Clock, qos=COLLECT_QOS)
    Peer.wait_matched(r)
    return r


def _paused_stamp(diag, timeout=5.0):
    """The stamp of the last tick published before the pause, as the first /diagnostics
    report in mode `paused` states it (the node reports once a second, also while paused)."""
    for d in Peer.take_until(diag, lambda d: {kv.key: kv.value for kv in d.status[0].values}.get("mode") == "paused",
                             timeout=timeout):
        return stamp_ns(d.header.stamp)


def test_pause_step_resume_and_reset(sim):
    node = sim(scenario_yaml(mode="faster_than_realtime", factor=2.0, rate_hz=50))
    p = node.peer
    clock = _clock(p)
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    for e in (odom, diag, cmd):
        Peer.wait_matched(e)
    pause = p.service_client(f"{SRV}/pause", rt.SetBoolRequest, rt.SetBoolResponse)
    step = p.service_client(f"{SRV}/step", rt.TriggerRequest, rt.TriggerResponse)
    reset = p.service_client(f"{SRV}/reset", rt.TriggerRequest, rt.TriggerResponse)

    # Push the boat ahead (a 20 Hz controller) until it has moved, so that reset has
    # something to undo.
    deadline = time.monotonic() + 10
    moved = None
    while moved is None or moved.pose.pose.position.x**2 + moved.pose.pose.position.y**2 <= 0.05:
        assert time.monotonic() < deadline, f"not moved by 80 N within 10 s: {moved and moved.pose.pose.position}"
        cmd.write(rt.Wrench(force=rt.Vector3(80.0, 0, 0)))
        moved = (odom.take(N=1000) or [moved])[-1]
        time.sleep(0.05)

    # ~/step is refused while running.
    r = p.call(step, rt.TriggerRequest())
    assert not r.success and "paused" in r.message

    r = p.call(pause, rt.SetBoolRequest(data=True))
    assert r.success and r.message == "paused"
    # Every /clock sample sent before the pause has arrived once the one of the last tick
    # has (one reliable writer, in order): that stamp is what the node reports while paused.
    t_paused = _paused_stamp(diag)
    before = Peer.take_until(clock, lambda c: stamp_ns(c.clock) >= t_paused, timeout=5)
    assert [stamp_ns(c.clock) for c in before] == [t_paused], "no tick past the one the pause stopped at"
    frozen = Peer.collect({"c": clock}, 0.5)["c"]
    assert frozen == [], "no tick while paused"

    stepped = []  # every /clock sample from the first step on
    for i in range(3):
        r = p.call(step, rt.TriggerRequest())
        assert r.success, r.message
        stepped += Peer.take_until(clock, count=1, timeout=2)
        t = stamp_ns(stepped[-1].clock)
        o = Peer.take_until(odom, lambda o: stamp_ns(o.header.stamp) >= t, timeout=2)[0]
        assert stamp_ns(o.header.stamp) == t, "the state of the tick reached"
    stepped += Peer.collect({"c": clock}, 0.3)["c"]
    assert [stamp_ns(c.clock) for c in stepped] == [t_paused + (i + 1) * TICK_NS for i in range(3)], \
        "exactly one tick per ~/step, one tick after the other"
    r = p.call(pause, rt.SetBoolRequest(data=False))
    assert r.success and r.message == "running"
    running = Peer.collect({"c": clock}, 0.5)["c"]
    assert len(running) >= 20, "runs again at 2x real time (50 Hz ticks)"

    r = p.call(reset, rt.TriggerRequest())
    assert r.success, r.message
    # Samples sent before the reset may still arrive: the first one near the origin is the
    # reset's, and it must come within the deadline (in calm water the boat, coasting ahead,
    # does not come back by itself); from there the boat stays at the origin.
    back = Peer.take_until(odom, lambda o: abs(o.pose.pose.position.x) < 0.05 and abs(o.pose.pose.position.y) < 0.05,
                           timeout=5)[0]
    after = Peer.take_until(odom, count=5, timeout=5)
    assert all(abs(o.pose.pose.position.x) < 0.05 and abs(o.pose.pose.position.y) < 0.05 for o in after)
    # The clock keeps running forward across a reset (tf buffers and bags stay valid).
    assert stamp_ns(back.header.stamp) > stamp_ns(moved.header.stamp)
