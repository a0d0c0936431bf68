"""~/pause, ~/step and ~/reset through plain rclpy service clients (Fast DDS framing, the
default RMW's), on the default scenario: 100 Hz ticks, state published every second tick."""

import time

from diagnostic_msgs.msg import DiagnosticArray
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
    diags = peer.collector(DiagnosticArray, "/diagnostics", 100)
    cmd = n.create_publisher(Wrench, "/cmd_wrench", 10)
    pause = n.create_client(SetBool, "/vessel_sim/pause")
    step = n.create_client(Trigger, "/vessel_sim/step")
    reset = n.create_client(Trigger, "/vessel_sim/reset")
    peer.spin_until(lambda: odoms and cmd.get_subscription_count() >= 1, what="odom and cmd_wrench matched")

    # Push the boat ahead (a 20 Hz controller) until it has moved, so that the reset has
    # something to undo.
    deadline = time.monotonic() + 10
    while odoms[-1].pose.pose.position.x ** 2 + odoms[-1].pose.pose.position.y ** 2 <= 0.3 ** 2:
        assert time.monotonic() < deadline, f"not moved by 150 N within 10 s: {odoms[-1].pose.pose.position}"
        cmd.publish(Wrench(force=Vector3(x=150.0)))
        peer.spin_for(0.05)
    moved = odoms[-1]

    r = peer.call(step, Trigger.Request())
    assert not r.success and "paused" in r.message, "~/step is refused while running"

    r = peer.call(pause, SetBool.Request(data=True))
    assert r.success and r.message == "paused"
    # The node reports once a second, also while paused, stamped with the last tick it
    # published; every /clock sample sent before the pause has arrived once that one has
    # (one reliable writer, in order).
    diags.clear()

    def paused_report():
        for d in diags:
            v = {kv.key: kv.value for kv in d.status[0].values}
            if v["mode"] == "paused":
                return d.header.stamp, round(float(v["sim_time_s"]) / 0.01)

    peer.spin_until(paused_report, timeout=5.0, what="a /diagnostics report in mode paused")
    stamp, tick = paused_report()
    t_paused = stamp_ns(stamp)
    peer.spin_until(lambda: clocks and stamp_ns(clocks[-1].clock) >= t_paused, timeout=5.0,
                    what="/clock of the last tick before the pause")
    assert stamp_ns(clocks[-1].clock) == t_paused, "no tick past the one the pause stopped at"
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
    # From the paused tick on (published every second tick: the last published may be the
    # one before it), one tick after the other.
    first = t_paused + (tick + 1 - (tick - tick % 2)) * TICK_NS
    assert stepped == [first + i * TICK_NS for i in range(5)]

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
    # Samples sent before the reset may still arrive: the first one near the origin is the
    # reset's, and it must come within the deadline (the boat, coasting ahead, does not come
    # back by itself); from there the boat stays at the origin.
    odoms.clear()

    def home(o):
        return abs(o.pose.pose.position.x) < 0.05 and abs(o.pose.pose.position.y) < 0.05

    peer.spin_until(lambda: any(home(o) for o in odoms), timeout=5.0, what="odom at the origin after the reset")
    k = next(i for i, o in enumerate(odoms) if home(o))
    back = odoms[k]
    peer.spin_until(lambda: len(odoms) >= k + 6, timeout=5.0, what="odom after the reset")
    assert all(home(o) for o in odoms[k:]), "stays at the origin"
    # The clock keeps running forward across a reset.
    assert stamp_ns(back.header.stamp) > stamp_ns(moved.header.stamp)
