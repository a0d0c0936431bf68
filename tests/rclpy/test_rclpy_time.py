"""A `use_sim_time` rclpy node follows the simulator's /clock: its clock reads the simulation
time (which starts at 0 outside real time), its timers run at the simulation's rate, and a
pause stops them."""

import time

from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool

from conftest import stamp_ns

FACTOR = 4.0
SCENARIO = f"""simulation: {{rate_hz: 50, mode: faster_than_realtime, real_time_factor: {FACTOR}, seed: 1}}
ros: {{namespace: /otter, publish_rate_hz: 50}}
vessel: otter
"""


def test_a_use_sim_time_node_follows_clock(sim, ros):
    node = sim(SCENARIO)
    peer = ros(node.domain, name="sim_time_user", use_sim_time=True)
    n = peer.node
    clocks = peer.collector(Clock, "/clock", 10)
    fired = []
    n.create_timer(1.0, lambda: fired.append(n.get_clock().now().nanoseconds))  # 1 s of simulation time
    peer.spin_until(lambda: len(clocks) >= 5, what="/clock")

    # The node's time is the last /clock it heard (within a publication), far from the wall clock.
    now = n.get_clock().now().nanoseconds
    assert n.get_clock().ros_time_is_active
    assert abs(now - stamp_ns(clocks[-1].clock)) <= 20_000_000, (now, stamp_ns(clocks[-1].clock))
    assert now < 3600 * 1_000_000_000, "simulation time starts at 0, not at the wall time"

    # Timers on simulation time: FACTOR simulated seconds per wall second.
    fired.clear()
    sim0, wall0 = n.get_clock().now().nanoseconds, time.monotonic()
    peer.spin_for(3.0)
    rate = (n.get_clock().now().nanoseconds - sim0) * 1e-9 / (time.monotonic() - wall0)
    assert abs(rate - FACTOR) < 0.1 * FACTOR, f"{rate:.2f} simulated s per wall s"
    assert abs(len(fired) - 3.0 * FACTOR) <= 2, f"{len(fired)} one-second timer events in 3 wall s"
    assert all(abs(b - a - 1_000_000_000) <= 40_000_000 for a, b in zip(fired, fired[1:])), fired

    # Paused, the node's clock stands still and its timers do not fire.
    pause = n.create_client(SetBool, "/otter/vessel_sim/pause")
    assert peer.call(pause, SetBool.Request(data=True)).success
    # The last tick before the pause, as the node reports it while paused (1 Hz /diagnostics,
    # stamped with that tick): once the rclpy clock reads it, every earlier /clock has arrived
    # (one reliable writer, in order).
    diags = peer.collector(DiagnosticArray, "/diagnostics", 10)

    def paused_stamp():
        return next((stamp_ns(d.header.stamp) for d in diags
                     if {kv.key: kv.value for kv in d.status[0].values}["mode"] == "paused"), None)

    peer.spin_until(lambda: paused_stamp() is not None and n.get_clock().now().nanoseconds >= paused_stamp(),
                    timeout=5.0, what="the paused report and its /clock")
    assert n.get_clock().now().nanoseconds == paused_stamp(), "no tick past the one the pause stopped at"
    frozen, count = n.get_clock().now().nanoseconds, len(fired)
    peer.spin_for(1.5)
    assert n.get_clock().now().nanoseconds == frozen and len(fired) == count
