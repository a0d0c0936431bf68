"""Hardening over real DDS (cyclonedds peer): a command beyond the vessel's tau_max is
saturated and counted, never integrated as sent; a step that still fails (a non-finite
state) is reported on /diagnostics at ERROR with its cause while /clock and the last finite
state go on, and the node recovers by its policy (held at rest, ROS commands cleared) or
by ~/reset; a flood of mixed commands and malformed payloads on every subscribed topic
leaves the loop ticking, every bad message counted by kind."""

import math
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.pub import DataWriter
from cyclonedds.topic import Topic
from cyclonedds.util import duration
import cyclonedds.idl.types as t
from dataclasses import dataclass

import ros_types as rt
import vessel_files
from conftest import COLLECT_QOS, Peer, scenario_yaml, stamp_ns

NS = "/otter"
SRV = f"{NS}/vessel_sim"
# Every sample delivered: the writer waits for the reader instead of overwriting.
KEEP_ALL = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepAll,
               Policy.Durability.Volatile)


def _values(status):
    return {kv.key: kv.value for kv in status.values}


def _diag(p):
    return p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)


def _report(diag, pred=lambda s: True, timeout=8.0):
    """The first /diagnostics status from now on satisfying `pred` (queue drained first)."""
    while diag.take(N=1000):
        pass
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        for d in diag.take(N=100):
            last = d.status[0]
            if pred(last):
                return last
        time.sleep(0.02)
    raise AssertionError(f"no such report within {timeout} s; the last: "
                         f"{last and (last.level, last.message, _values(last))}")


def _pitch(odom):
    q = odom.pose.pose.orientation
    # FLU pitch (nose down positive about y_FLU = -pitch in FRD); the magnitude is the same.
    return math.asin(max(-1.0, min(1.0, 2.0 * (q.w * q.y - q.z * q.x))))


def test_a_force_beyond_tau_max_is_saturated_counted_and_the_state_stays_finite(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, ros_extra="command_timeout_s: 30.0"))
    p = node.peer
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    diag = _diag(p)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    for e in (thrust, odom, diag, cmd):
        Peer.wait_matched(e)
    # The default limit of the Otter's direct force: its weight, m g from the vessel file.
    v = vessel_files.load("otter")
    limit = v["rigid_body"]["mass_kg"] * v.get("gravity_mps2", 9.81)
    for _ in range(10):
        cmd.write(rt.Wrench(force=rt.Vector3(1e308, 0, 0)))
        time.sleep(0.05)
    got = Peer.take_until(thrust, lambda m: m.wrench.force.x > 0, timeout=5)[-1]
    assert abs(got.wrench.force.x - limit) < 1e-9 * limit, got.wrench.force.x
    for m in Peer.collect({"o": odom}, 1.0)["o"]:
        pos, vel = m.pose.pose.position, m.twist.twist.linear
        assert all(math.isfinite(x) for x in (pos.x, pos.y, pos.z, vel.x, vel.y, vel.z))
    s = _report(diag, lambda s: int(_values(s)["commands_saturated_tau"]) >= 10)
    v = _values(s)
    assert s.level == 0, s.message
    assert int(v["commands_saturated_tau"]) == 10
    assert int(v["faults"]) == 0 and int(v["commands_dropped"]) == 0


# A box without restoring or damping, Euler angles: a pitch moment within its tau_max (500
# of 1070 N m) turns it past the 89 deg where zyx Euler angles are singular in 0.25 s.
BOX = """\
vessel:
  name: box
  rigid_body:
    mass_kg: 100.0
    cg_m: [0.0, 0.0, 0.0]
    inertia_about: cg
    inertia_kg_m2: [[10.0, 0.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 10.0]]
  added_mass: {diagonal: [0, 0, 0, 0, 0, 0]}
  restoring: {}
"""


def _box_node(sim):
    text = scenario_yaml(mode="realtime", rate_hz=50, ros_extra="command_timeout_s: 30.0")
    text = text.replace("vessel: otter\n", BOX)
    node = sim(text)
    p = node.peer
    ends = dict(
        odom=p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS),
        clock=p.reader("/clock", rt.Clock, qos=COLLECT_QOS),
        diag=_diag(p),
        cmd=p.writer(f"{NS}/cmd_wrench", rt.Wrench),
    )
    for e in ends.values():
        Peer.wait_matched(e)
    return node, ends


def _fault(ends):
    """Pitch the box until the step fails; the ERROR report that follows."""
    diag = ends["diag"]
    while diag.take(N=1000):
        pass
    # FLU torque about y = -(FRD M): the nose comes up, either way the pitch grows.
    ends["cmd"].write(rt.Wrench(torque=rt.Vector3(0, 500.0, 0)))
    return Peer.take_until(diag, lambda d: d.status[0].level == 2, timeout=10)[0].status[0]


def test_a_non_finite_step_is_reported_and_the_node_recovers_by_its_policy(sim):
    node, e = _box_node(sim)
    s = _fault(e)
    assert "pitch reached" in s.message and "held at the last finite pose at rest" in s.message, s.message
    assert int(_values(s)["faults"]) >= 1
    # The world stays live: /clock ticks on at the loop's rate, odometry is finite and still,
    # held where the fault found it (near 89 deg of pitch).
    got = Peer.collect({"c": e["clock"], "o": e["odom"]}, 1.0)
    stamps = [stamp_ns(c.clock) for c in got["c"]]
    assert len(stamps) >= 40 and all(b - a == 20_000_000 for a, b in zip(stamps, stamps[1:])), stamps[:5]
    last = got["o"][-1]
    tw = last.twist.twist
    assert max(abs(x) for x in (tw.linear.x, tw.linear.y, tw.linear.z, tw.angular.x, tw.angular.y, tw.angular.z)) == 0.0
    assert 60.0 < abs(math.degrees(_pitch(last))) <= 89.0
    # The next report says it steps again (no fault in its window) and keeps the count.
    s2 = _report(e["diag"], lambda s: s.level == 0)
    assert int(_values(s2)["faults"]) >= 1 and "pitch reached" in _values(s2)["last_fault"]
    # ROS commands were cleared: the box stays held (no restoring, no command).
    held = Peer.latest(e["odom"])
    assert abs(_pitch(held) - _pitch(last)) < 1e-9
    # A good command is obeyed afterwards: the opposite moment brings the nose back.
    e["cmd"].write(rt.Wrench(torque=rt.Vector3(0, -200.0, 0)))
    back = Peer.take_until(e["odom"], lambda m: abs(math.degrees(_pitch(m))) < 60.0, timeout=5)[-1]
    assert abs(math.degrees(_pitch(back))) < 60.0
    assert node.alive()


def test_reset_recovers_from_a_fault(sim):
    node, e = _box_node(sim)
    _fault(e)
    reset = node.peer.service_client(f"{SRV}/reset", rt.TriggerRequest, rt.TriggerResponse)
    r = node.peer.call(reset, rt.TriggerRequest())
    assert r.success, r.message
    level = Peer.take_until(e["odom"], lambda m: abs(_pitch(m)) < 1e-9, timeout=5)[-1]
    pos = level.pose.pose.position
    assert (pos.x, pos.y, pos.z) == (0.0, 0.0, 0.0)
    s = _report(e["diag"])
    assert s.level == 0, s.message
    t0 = stamp_ns(Peer.latest(e["clock"]).clock)
    time.sleep(0.3)
    assert stamp_ns(Peer.latest(e["clock"]).clock) > t0


# Malformed payloads under the right type names: fewer bytes than the type needs.
@dataclass
class BadWrench(IdlStruct, typename="geometry_msgs::msg::dds_::Wrench_"):
    x: t.float64 = 1.0


@dataclass
class BadWrenchStamped(IdlStruct, typename="geometry_msgs::msg::dds_::WrenchStamped_"):
    sec: t.int32 = 1


@dataclass
class BadFloat64(IdlStruct, typename="std_msgs::msg::dds_::Float64_"):
    b: t.uint8 = 7


@dataclass
class BadArray(IdlStruct, typename="std_msgs::msg::dds_::Float64MultiArray_"):
    # layout.dim claims a million dimensions, and nothing follows.
    n_dims: t.uint32 = 1_000_000


def test_a_flood_of_mixed_commands_and_malformed_payloads_is_counted_by_kind(sim):
    text = scenario_yaml(mode="realtime", rate_hz=100, namespace=NS, vessel="remus100",
                         ros_extra="command_timeout_s: 30.0")
    node = sim(text)
    p = node.peer
    diag = _diag(p)
    clock = p.reader("/clock", rt.Clock, qos=COLLECT_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench, qos=KEEP_ALL)
    for x in (diag, clock, cmd):
        Peer.wait_matched(x)
    base = _values(_report(diag))
    assert int(base["commands_dropped"]) == 0

    # 50,000 mixed commands in about a second: good, NaN, +-Inf and finite but absurd.
    v = vessel_files.load("remus100")
    limit = v["rigid_body"]["mass_kg"] * v.get("gravity_mps2", 9.81)
    kinds = [rt.Wrench(force=rt.Vector3(5.0, 0, 0)),
             rt.Wrench(force=rt.Vector3(math.nan, 0, 0)),
             rt.Wrench(torque=rt.Vector3(0, math.inf, 0)),
             rt.Wrench(force=rt.Vector3(0, -math.inf, 0)),
             rt.Wrench(force=rt.Vector3(2 * limit, 0, 0))]
    n = 50_000
    wall0 = time.monotonic()
    sim0 = stamp_ns(Peer.latest(clock).clock)
    for i in range(n):
        cmd.write(kinds[i % 5])
    flood_s = time.monotonic() - wall0

    # Malformed samples on every subscribed topic of the REMUS 100 (one thruster, two fins),
    # from a second participant (one participant cannot hold two types under one name).
    bad_dp = DomainParticipant(node.domain)
    topics = [("cmd_wrench", BadWrench), ("cmd_wrench_stamped", BadWrenchStamped),
              ("thrusters/cmd", BadArray), ("fins/cmd", BadArray),
              ("thrusters/propeller/cmd", BadFloat64)]
    topics += [(f"fins/{f['name']}/cmd", BadFloat64) for f in v["fins"]]
    writers = [DataWriter(bad_dp, Topic(bad_dp, f"rt{NS}/{name}", cls), qos=KEEP_ALL) for name, cls in topics]
    for w in writers:
        Peer.wait_matched(w)
    per_topic = 20
    for w, (_, cls) in zip(writers, topics):
        for _ in range(per_topic):
            w.write(cls())
            time.sleep(0.002)

    # Every malformed sample is counted (they come slower than the reader's history fills);
    # of the flood, what the reader's history (keep-last 10, rclcpp's default) held long
    # enough to be taken is counted, each by its kind, never more than was sent of it.
    undecodable = per_topic * len(topics)
    s = _report(diag, lambda s: int(_values(s)["commands_dropped_undecodable"]) == undecodable,
                timeout=15)
    vals = _values(s)
    non_finite, saturated = int(vals["commands_dropped_non_finite"]), int(vals["commands_saturated_tau"])
    good = int(vals["commands_received"]) - saturated
    assert int(vals["commands_dropped_wrong_length"]) == 0
    assert int(vals["commands_dropped"]) == non_finite + undecodable
    assert 0 < non_finite <= 3 * n // 5 and 0 < saturated <= n // 5 and 0 < good <= n // 5, vals
    counted = non_finite + saturated + good
    assert counted >= n // 2, f"{counted} of {n} counted"
    # The kinds keep the proportions they were sent in (3 : 1 : 1), whatever was lost.
    assert abs(non_finite / counted - 0.6) < 0.05 and abs(saturated / counted - 0.2) < 0.05, vals
    assert s.level < 2 and int(vals["faults"]) == 0
    # The loop ticked on through the flood: its ticks are the clock's, and simulated time
    # kept up with the wall (realtime) within a tenth.
    wall = time.monotonic() - wall0
    sim1 = stamp_ns(Peer.latest(clock).clock)
    assert (sim1 - sim0) * 1e-9 > 0.9 * (wall - 0.1), (sim1 - sim0, wall, flood_s)
    assert node.alive()
    print(f"flood: {n} commands in {flood_s:.2f} s ({n / flood_s:.0f}/s), {counted} counted; "
          f"overruns {vals['overruns']}, jitter p99 {vals['tick_jitter_p99_us']} us")
