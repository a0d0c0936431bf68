"""Lockstep says what it waits for: a controller started in the wrong namespace leaves tick 0
unanswered; after a second the node says which topics it waits on, what discovery shows (the
controller's topics in the root namespace) and the remap that fixes it, in the log and on
/diagnostics; at simulation.lockstep_start_timeout_s it exits non-zero with that message
(or, with lockstep_start_timeout_action: continue, runs on without the controller)."""

import re
import time

import ros_types as rt
from conftest import COLLECT_QOS, Peer, next_domain, scenario_yaml, start_node
from loop_support import node_summary


def _lockstep(rate_hz=100, start_timeout_s=4.0, action="exit", lockstep_timeout_s=1.0, duration_s=None):
    text = scenario_yaml(mode="lockstep", rate_hz=rate_hz, lockstep_timeout_s=lockstep_timeout_s,
                         duration_s=duration_s)
    return text.replace(f"  lockstep_timeout_s: {lockstep_timeout_s}\n",
                        f"  lockstep_timeout_s: {lockstep_timeout_s}\n"
                        f"  lockstep_start_timeout_s: {start_timeout_s}\n"
                        f"  lockstep_start_timeout_action: {action}\n")


def test_a_controller_in_the_wrong_namespace_is_named_and_the_start_timeout_exits():
    # The tutorial's controller without `-r __ns:=/otter`: its topics in the root namespace.
    domain = next_domain()
    peer = Peer(domain)
    cmd = peer.writer("/cmd_wrench_stamped", rt.WrenchStamped)
    odom = peer.reader("/odom", rt.Odometry)
    clock = peer.reader("/clock", rt.Clock, qos=COLLECT_QOS)
    diag = peer.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    started = time.monotonic()
    node = start_node(_lockstep(start_timeout_s=4.0), domain=domain, peer=peer, ready_topic=None)
    try:
        statuses = []
        while node.alive() and time.monotonic() - started < 30:
            statuses += [s for a in diag.take(N=100) for s in a.status]
            time.sleep(0.05)
        rc = node.proc.wait(5)
        wall = time.monotonic() - started
    finally:
        node.stop()
    log = node.log()
    assert rc != 0, log
    assert 4.0 <= wall < 15.0, (wall, log)
    # The first report, after a second: the topics it waits on.
    report = next(l for l in log.splitlines() if l.startswith("[WARN") and "has waited" in l)
    assert re.search(r"has waited 1\.\d s \(wall\)", report), report
    assert "for a command stamped >= 0.000 s on /otter/cmd_wrench_stamped, /otter/thrusters/cmd" in report, report
    # The exit: the start timeout, what discovery shows and the remap.
    end = log[log.index("vessel-sim: lockstep: no command answered tick 0"):]
    assert "within simulation.lockstep_start_timeout_s = 4 s" in end and "exiting" in end, end
    assert "nothing publishes on them" in end, end
    assert "/cmd_wrench_stamped (namespace /)" in end and "/odom (namespace /)" in end, end
    assert "subscribers on /clock (1)" in end, end
    assert "`--ros-args -r __ns:=/otter`" in end, end
    assert node_summary(log)["ticks"] == 0, log
    # /diagnostics carries it: the loop's status warns with the topics.
    waiting = [s for s in statuses if s.level == 1 and "/otter/cmd_wrench_stamped" in s.message]
    assert waiting, [(s.level, s.message) for s in statuses]
    values = {kv.key: kv.value for kv in waiting[-1].values}
    assert values["lockstep_waiting"] == waiting[-1].message
    del cmd, odom, clock


def test_the_start_timeout_with_continue_runs_on_without_the_controller():
    # 10 Hz for 1 s: tick 0 waits out the start timeout (1.5 s), then each of the ten ticks
    # waits its lockstep_timeout_s (0.2 s) and counts a timeout.
    node = start_node(_lockstep(rate_hz=10, start_timeout_s=1.5, action="continue", lockstep_timeout_s=0.2,
                                duration_s=1), ready_topic=None)
    try:
        rc = node.proc.wait(30)
    finally:
        node.stop()
    log = node.log()
    assert rc == 0, log
    assert "running on without it, each tick waiting up to 0.2 s" in log, log
    summary = node_summary(log)
    assert summary["ticks"] == 10 and summary["lockstep_timeouts"] == 10, summary
