"""~/reset, ~/pause and ~/step over real DDS in the rmw_cyclonedds service framing (16-byte
header in the payload). Fast DDS's framing is tested with real rclpy clients
(tests/rclpy/test_rclpy_services.py)."""

import time

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml, stamp_ns

NS = "/otter"
SRV = f"{NS}/vessel_sim"


def _clock(p):
    r = p.reader("/clock", rt.Clock, qos=COLLECT_QOS)
    Peer.wait_matched(r)
    return r


def test_pause_step_resume_and_reset(sim):
    node = sim(scenario_yaml(mode="faster_than_realtime", factor=2.0, rate_hz=50))
    p = node.peer
    clock = _clock(p)
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    Peer.wait_matched(odom)
    Peer.wait_matched(cmd)
    pause = p.service_client(f"{SRV}/pause", rt.SetBoolRequest, rt.SetBoolResponse)
    step = p.service_client(f"{SRV}/step", rt.TriggerRequest, rt.TriggerResponse)
    reset = p.service_client(f"{SRV}/reset", rt.TriggerRequest, rt.TriggerResponse)

    # Push the boat ahead for a while so that reset has something to undo.
    for _ in range(20):
        cmd.write(rt.Wrench(force=rt.Vector3(80.0, 0, 0)))
        time.sleep(0.05)
    moved = Peer.latest(odom)
    assert moved.pose.pose.position.x**2 + moved.pose.pose.position.y**2 > 0.05

    # ~/step is refused while running.
    r = p.call(step, rt.TriggerRequest())
    assert not r.success and "paused" in r.message

    r = p.call(pause, rt.SetBoolRequest(data=True))
    assert r.success and r.message == "paused"
    time.sleep(0.1)
    clock.take(N=1000)
    frozen = Peer.collect({"c": clock}, 0.5)["c"]
    assert frozen == [], "no tick while paused"

    t_before = stamp_ns(Peer.latest(odom).header.stamp)  # the last tick before the pause
    for i in range(3):
        r = p.call(step, rt.TriggerRequest())
        assert r.success, r.message
        got = Peer.take_until(clock, count=1, timeout=2)
        time.sleep(0.05)
        assert clock.take(N=100) == [], "exactly one tick per ~/step"
        assert stamp_ns(got[0].clock) == t_before + (i + 1) * 20_000_000
    r = p.call(pause, rt.SetBoolRequest(data=False))
    assert r.success and r.message == "running"
    running = Peer.collect({"c": clock}, 0.5)["c"]
    assert len(running) >= 20, "runs again at 2x real time (50 Hz ticks)"

    r = p.call(reset, rt.TriggerRequest())
    assert r.success, r.message
    time.sleep(0.1)
    odom.take(N=1000)
    back = Peer.take_until(odom, count=1)[0]
    assert abs(back.pose.pose.position.x) < 0.05 and abs(back.pose.pose.position.y) < 0.05
    # The clock keeps running forward across a reset (tf buffers and bags stay valid).
    assert stamp_ns(back.header.stamp) > stamp_ns(moved.header.stamp)
