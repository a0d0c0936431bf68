"""~/pause, ~/step and ~/reset through plain rclpy service clients (Fast DDS framing, the
default RMW's), on the default scenario: 100 Hz ticks, state published every second tick."""

import time

from geometry_msgs.msg import Vector3, Wrench
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool, Trigger

from conftest import stamp_ns

TICK_NS = 10_000_000  # the default scenario's 100 Hz


def test_pause_step_resume_and_reset_with_rclpy_clients(sim, ros):
    node = sim()  # the embedded default scenario, root namespace
    peer = ros(node.domain, name="client")
    n = peer.node
    clocks = peer.collector(Clock, "/clock", 100)
    odoms = peer.collector(Odometry, "/odom", 100)
    cmd = n.create_publisher(Wrench, "/cmd_wrench", 10)
    pause = n.create_client(SetBool, "/vessel_sim/pause")
    step = n.create_client(Trigger, "/vessel_sim/step")
    reset = n.create_client(Trigger, "/vessel_sim/reset")
    peer.spin_until(lambda: odoms and cmd.get_subscription_count() >= 1, what="odom and cmd_wrench matched")

    # Push the boat ahead so that the reset has something to undo.
    for _ in range(30):
        cmd.publish(Wrench(force=Vector3(x=150.0)))
        peer.spin_for(0.05)
    moved = odoms[-1]
    assert moved.pose.pose.position.x ** 2 + moved.pose.pose.position.y ** 2 > 0.3 ** 2

    r = peer.call(step, Trigger.Request())
    assert not r.success and "paused" in r.message, "~/step is refused while running"

    r = peer.call(pause, SetBool.Request(data=True))
    assert r.success and r.message == "paused"
    peer.spin_for(0.2)
    clocks.clear()
    odoms.clear()
    peer.spin_for(0.5)
    assert clocks == [] and odoms == [], "no tick while paused"

    # Every step publishes the state it reached, /clock included, also when that tick is
    # not one of the 50 Hz publishing ticks: five steps, five clocks 10 ms apart.
    stepped = []
    for _ in range(5):
        r = peer.call(step, Trigger.Request())
        assert r.success and r.message.startswith("stepped one tick"), r.message
        peer.spin_until(lambda: len(clocks) > len(stepped) and len(odoms) > len(stepped), timeout=3.0,
                        what=f"/clock and /odom after step {len(stepped) + 1}")
        stepped.append(stamp_ns(clocks[-1].clock))
        assert stamp_ns(odoms[-1].header.stamp) == stepped[-1], "the state of the tick reached"
    peer.spin_for(0.3)
    assert len(clocks) == 5 and len(odoms) == 5, "one publication per step"
    assert [b - a for a, b in zip(stepped, stepped[1:])] == [TICK_NS] * 4

    r = peer.call(pause, SetBool.Request(data=False))
    assert r.success and r.message == "running"
    clocks.clear()
    t0 = time.monotonic()
    peer.spin_for(1.0)
    wall = time.monotonic() - t0
    assert 0.7 * 50 * wall <= len(clocks) <= 1.3 * 50 * wall, f"{len(clocks)} clocks in {wall:.2f} s: 50 Hz again"
    assert stamp_ns(clocks[0].clock) > stepped[-1]

    r = peer.call(reset, Trigger.Request())
    assert r.success, r.message
    peer.spin_for(0.1)
    odoms.clear()
    peer.spin_until(lambda: odoms, what="odom after the reset")
    back = odoms[0]
    assert abs(back.pose.pose.position.x) < 0.05 and abs(back.pose.pose.position.y) < 0.05
    # The clock keeps running forward across a reset.
    assert stamp_ns(back.header.stamp) > stamp_ns(moved.header.stamp)
