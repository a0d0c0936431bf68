"""Hardening over real DDS (cyclonedds peer): a command beyond the vessel's tau_max is
saturated and counted, never integrated as sent; a step that still fails (a non-finite
state) is reported on /diagnostics at ERROR with its cause while /clock and the last finite
state go on, and the node recovers by its policy (held at rest, ROS commands cleared) or
by ~/reset; a flood of mixed commands and malformed payloads on every subscribed topic
leaves the loop ticking, every bad message counted by kind."""

import math
import statistics
import time

from cyclonedds._clayer import ddspy_write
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
    # The world stays live: /clock ticks on, every published tick (50 expected a second; 40
    # in 2 s leaves room for a loaded machine), odometry is finite and still, held where the
    # fault found it (near 89 deg of pitch).
    got = Peer.collect({"c": e["clock"], "o": e["odom"]}, 2.0)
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
    Peer.take_until(e["clock"], lambda c: stamp_ns(c.clock) > t0, timeout=5)  # the clock goes on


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


def _malformed_writers(node, topics):
    """KEEP_ALL writers of the malformed types on `topics` [(name under NS, class)], from a
    second participant (one participant cannot hold two types under one name)."""
    dp = DomainParticipant(node.domain)
    writers = [DataWriter(dp, Topic(dp, f"rt{NS}/{name}", cls), qos=KEEP_ALL) for name, cls in topics]
    for w in writers:
        Peer.wait_matched(w)
    return writers


def _command_topics(node, expected, timeout=5.0):
    """The topics (under NS) the node subscribes to, as discovery shows them, once every
    one of `expected` has been seen (or at the timeout)."""
    deadline = time.monotonic() + timeout
    while True:
        node.peer.refresh_discovery()
        found = {s.topic_name[len(f"rt{NS}/"):] for s in node.peer.subscriptions.values()
                 if s.participant_key != node.peer.dp.guid and s.topic_name.startswith(f"rt{NS}/")}
        if found >= expected or time.monotonic() > deadline:
            return found
        time.sleep(0.05)


def _serialized(writer, samples):
    """Each sample's CDR as `writer.write` would send it, computed once: the flood then
    goes out through Cyclone's C write call (ddspy_write, what DataWriter.write calls after
    serialising) at ~180,000 samples/s instead of Python's ~30,000/s."""
    out = []
    for m in samples:
        b = m.serialize(use_version_2=writer._use_version_2)
        out.append(b.ljust((len(b) + 3) & ~3, b"\0"))
    return out


def _windows(diag, seconds, during=lambda elapsed: None):
    """The /diagnostics reports whose 1 s windows lie wholly within the next `seconds`
    (the first report after the start covers a window that began before it, and is left
    out), with their wall arrival times; `during(elapsed)` is called every few ms."""
    while diag.take(N=1000):
        pass
    t0 = time.monotonic()
    first_seen = False
    got = []
    while (elapsed := time.monotonic() - t0) < seconds:
        during(elapsed)
        for d in diag.take(N=100):
            if first_seen:
                got.append((time.monotonic(), _values(d.status[0])))
            first_seen = True
    return got


def _median_p99(windows):
    return statistics.median(float(v["tick_jitter_p99_us"]) for _, v in windows)


def _counted(v):
    return int(v["commands_received"]) + int(v["commands_dropped"])


FLOOD_RATE = 50_000  # commands/s
PHASE_S = 4.0  # quiet and flood phases alternate, twice each
CYCLES = 2


def test_a_flood_of_mixed_commands_and_malformed_payloads_leaves_the_loop_on_time(sim):
    # The tick thread under SCHED_FIFO (`realtime_priority`): the scheduler then runs it
    # ahead of the other work on this shared 2-core machine, whose load otherwise decides
    # the jitter of both phases; the flood's own cost at normal priority is measured by
    # tests/bench/run_flood.sh (docs/benchmarks.md).
    text = scenario_yaml(mode="realtime", rate_hz=100, namespace=NS, vessel="remus100",
                         ros_extra="command_timeout_s: 30.0")
    text = text.replace("simulation:\n", "simulation:\n  realtime_priority: 50\n")
    node = sim(text)
    p = node.peer
    diag = _diag(p)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench, qos=KEEP_ALL)
    for x in (diag, cmd):
        Peer.wait_matched(x)

    # Malformed samples on every topic the node subscribes to (REMUS 100: one thruster,
    # two fins); all but cmd_wrench's go out during the flood (cmd_wrench's after it: its
    # keep-last-10 reader would lose some among the flood's).
    v = vessel_files.load("remus100")
    during = [("cmd_wrench_stamped", BadWrenchStamped), ("thrusters/cmd", BadArray),
              ("fins/cmd", BadArray), ("thrusters/propeller/cmd", BadFloat64)]
    during += [(f"fins/{f['name']}/cmd", BadFloat64) for f in v["fins"]]
    after = [("cmd_wrench", BadWrench)]
    names = {name for name, _ in during + after}
    assert _command_topics(node, names) == names
    bad_during = _malformed_writers(node, during)
    bad_after = _malformed_writers(node, after)

    # 50,000 commands/s, mixed: good, NaN, +-Inf and finite but beyond tau_max (m g).
    limit = v["rigid_body"]["mass_kg"] * v.get("gravity_mps2", 9.81)
    kinds = _serialized(cmd, [rt.Wrench(force=rt.Vector3(5.0, 0, 0)),
                              rt.Wrench(force=rt.Vector3(math.nan, 0, 0)),
                              rt.Wrench(torque=rt.Vector3(0, math.inf, 0)),
                              rt.Wrench(force=rt.Vector3(0, -math.inf, 0)),
                              rt.Wrench(force=rt.Vector3(2 * limit, 0, 0))])
    sent = [0, 0]  # commands, malformed rounds
    phase = {}

    def flood(elapsed):
        # Paced in batches of 100 (2 ms at the rate), a malformed round every 0.1 s. At most
        # one batch per call: a write blocked by a reliable reader behind (up to 1 s) must
        # not turn into an ever longer catch-up beyond the phase's end.
        target = min(int(elapsed * FLOOD_RATE) + 100, phase["n"] + 100)
        while phase["n"] < target:
            ddspy_write(cmd._ref, kinds[sent[0] % 5])
            sent[0] += 1
            phase["n"] += 1
        if elapsed >= 0.1 * phase["rounds"]:
            for w, (_, cls) in zip(bad_during, during):
                w.write(cls())
            sent[1] += 1
            phase["rounds"] += 1
        time.sleep(max(0.0, phase["n"] / FLOOD_RATE - elapsed))

    # Quiet and flood phases alternate, so that load from elsewhere on the machine falls on
    # both alike; per flood phase: sent rate, the rate the node counted (its counters over
    # the windows within the phase), simulated against wall time.
    quiet, flooded, rates = [], [], []
    for _ in range(CYCLES):
        quiet += _windows(diag, PHASE_S)
        phase.update(n=0, rounds=0)
        t0 = time.monotonic()
        got = _windows(diag, PHASE_S, flood)
        wall = time.monotonic() - t0
        if len(got) >= 2:
            va, vb = got[0][1], got[-1][1]
            # The node's own clock between its reports (realtime: simulated = wall time).
            between_s = float(vb["sim_time_s"]) - float(va["sim_time_s"])
            rates.append((phase["n"] / wall, (_counted(vb) - _counted(va)) / between_s))
        flooded += got
    per_topic_after = 20
    for w, (_, cls) in zip(bad_after, after):
        for _ in range(per_topic_after):
            w.write(cls())
            time.sleep(0.002)

    # Every malformed sample is counted, by kind; of the flood, what the node's reader
    # (keep-last 10, rclcpp's default) held long enough to be taken, each by its kind,
    # never more than was sent of it, in the proportions sent (3 : 1 : 1).
    n = sent[0]
    undecodable = sent[1] * len(during) + per_topic_after * len(after)
    s = _report(diag, lambda s: int(_values(s)["commands_dropped_undecodable"]) == undecodable,
                timeout=15)
    vals = _values(s)
    non_finite, saturated = int(vals["commands_dropped_non_finite"]), int(vals["commands_saturated_tau"])
    good = int(vals["commands_received"]) - saturated
    assert int(vals["commands_dropped_wrong_length"]) == 0
    assert int(vals["commands_dropped"]) == non_finite + undecodable
    assert 0 < non_finite <= 3 * n // 5 and 0 < saturated <= n // 5 and 0 < good <= n // 5, vals
    counted = non_finite + saturated + good
    assert abs(non_finite / counted - 0.6) < 0.05 and abs(saturated / counted - 0.2) < 0.05, vals
    assert s.level < 2 and int(vals["faults"]) == 0

    # In one phase at least, the flood went out (4/5 of the rate at least) and the node took
    # half of it at least: its readers keep the newest 10 (rclcpp's default), so what comes
    # faster than it takes is replaced, counted nowhere (38,000-47,000/s taken, the best
    # phase 40,000 or more, under a load of 5-10). The writer is reliable (the
    # node's readers are), and under load the reliable exchange between Cyclone's writer
    # and RustDDS's reader sometimes collapses for a phase (a few thousand commands/s sent,
    # fewer taken; docs/limitations.md): the figures printed below show each phase.
    assert any(sent > 0.8 * FLOOD_RATE and taken > 0.5 * FLOOD_RATE for sent, taken in rates), rates
    # The loop stayed on time: p99 jitter as without the flood (the median of the 1 s
    # windows' p99 against the quiet windows'; the margin, the 1 ms p99 of the node
    # benchmark's target, for what SCHED_FIFO does not shield: interrupts, the host).
    assert len(quiet) >= 3 and len(flooded) >= 3, (quiet, flooded)
    assert quiet[-1][1]["realtime_priority"] == "SCHED_FIFO 50", quiet[-1][1]["realtime_priority"]
    p99_quiet, p99_flood = _median_p99(quiet), _median_p99(flooded)
    assert p99_flood <= 2.0 * p99_quiet + 1000.0, (
        p99_quiet, p99_flood, [v["tick_jitter_p99_us"] for _, v in quiet], [v["tick_jitter_p99_us"] for _, v in flooded])
    # Simulated time kept up with the wall: the node's real-time factor over its windows.
    rtf = statistics.median(float(v["real_time_factor"]) for _, v in flooded)
    assert rtf > 0.95, [v["real_time_factor"] for _, v in flooded]
    overruns = int(flooded[-1][1]["overruns"]) - int(quiet[0][1]["overruns"])
    assert node.alive()
    print(f"flood: {n} commands; per phase sent / counted by the node per second: "
          f"{', '.join(f'{a:.0f} / {b:.0f}' for a, b in rates)}; {undecodable} malformed; tick jitter p99 "
          f"{p99_quiet:.0f} us quiet, {p99_flood:.0f} us flooded; overruns {overruns}")


def test_malformed_payloads_on_an_azimuth_thrusters_angle_are_counted(sim, tmp_path):
    # The Otter with its port propeller on an azimuth mount: thrusters/port/angle exists.
    text = (vessel_files.REPO / "config" / "vessels" / "otter.yaml").read_text()
    fixed = "    direction: [1.0, 0.0, 0.0]"
    first = text.index(fixed)
    text = text[:first] + "    azimuth: {rate_limit_deg_s: 90.0}" + text[first + len(fixed):]
    vessel = tmp_path / "otter_azimuth.yaml"
    vessel.write_text(text)
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, vessel=str(vessel),
                             ros_extra="command_timeout_s: 30.0"))
    p = node.peer
    assert p.wait_remote("sub", f"rt{NS}/thrusters/port/angle")
    diag = _diag(p)
    tf = p.reader("/tf", rt.TFMessage, qos=COLLECT_QOS)
    angle = p.writer(f"{NS}/thrusters/port/angle", rt.Float64)
    for x in (diag, tf, angle):
        Peer.wait_matched(x)
    topics = [("cmd_wrench", BadWrench), ("cmd_wrench_stamped", BadWrenchStamped),
              ("thrusters/cmd", BadArray), ("fins/cmd", BadArray),
              ("thrusters/port/cmd", BadFloat64), ("thrusters/port/angle", BadFloat64),
              ("thrusters/starboard/cmd", BadFloat64)]
    names = {name for name, _ in topics}
    assert _command_topics(node, names) == names
    per_topic = 20
    for w, (_, cls) in zip(_malformed_writers(node, topics), topics):
        for _ in range(per_topic):
            w.write(cls())
            time.sleep(0.002)
    # A NaN and an infinite angle are dropped as non-finite; a good one is obeyed after.
    angle.write(rt.Float64(math.nan))
    angle.write(rt.Float64(-math.inf))
    s = _report(diag, lambda s: int(_values(s)["commands_dropped_undecodable"]) == per_topic * len(topics)
                and int(_values(s)["commands_dropped_non_finite"]) == 2)
    vals = _values(s)
    assert int(vals["commands_dropped"]) == per_topic * len(topics) + 2 and int(vals["commands_received"]) == 0, vals
    assert s.level < 2 and int(vals["faults"]) == 0
    a = 0.3  # rad, FLU: toward port; the mount turns at 90 deg/s
    angle.write(rt.Float64(a))

    def port_yaw(m):
        for t in m.transforms:
            if t.child_frame_id == "otter/thruster_port":
                q = t.transform.rotation
                return 2 * math.atan2(q.z, q.w)
        return None

    m = Peer.take_until(tf, lambda m: (y := port_yaw(m)) is not None and abs(y - a) < 1e-6, timeout=5)[-1]
    assert abs(port_yaw(m) - a) < 1e-6
    assert node.alive()
