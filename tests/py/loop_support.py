"""Support for the loop engineer's tests: paths, plants for the control-law tests, and the
closed-loop harness over cyclonedds (a controller that runs the examples' control laws)."""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
TOOLS = REPO / "tools"
for p in (EXAMPLES, TOOLS):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))


def reference_dir() -> Path:
    """The repository's reference data (tests/data/reference; each folder's README.md says
    where its files came from)."""
    return REPO / "tests" / "data" / "reference"


def rk4(f, x, dt):
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


# ---------------------------------------------------------------- closed loop over DDS

def stamp_s(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


class TickInputs:
    """Groups the simulator's samples by header stamp, so that a controller answers tick k
    with tick k's odometry *and* tick k's other inputs (e.g. the wind wrench), whatever order
    DDS delivers them in: the controller's input is then a function of the tick alone."""

    def __init__(self, readers: dict):
        self.readers = readers  # name -> DataReader of a stamped type
        self._pending: dict[int, dict] = {}

    def poll(self):
        """Complete ticks (stamp_ns, {name: sample}) in stamp order."""
        for name, reader in self.readers.items():
            for s in reader.take(N=1000):
                if not hasattr(s, "header"):
                    continue  # an InvalidSample: the writer went away
                ns = s.header.stamp.sec * 1_000_000_000 + s.header.stamp.nanosec
                self._pending.setdefault(ns, {})[name] = s
        done = sorted(k for k, v in self._pending.items() if len(v) == len(self.readers))
        out = [(k, self._pending.pop(k)) for k in done]
        # A tick whose partner never came is dropped once a later tick completes.
        if done:
            for k in [k for k in self._pending if k < done[-1]]:
                del self._pending[k]
        return out


def odom_to_ned(odom):
    import marine_frames

    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    lin, ang = odom.twist.twist.linear, odom.twist.twist.angular
    conv = marine_frames.state_from_ned_frd if odom.header.frame_id.endswith("_ned") else marine_frames.state_from_enu_flu
    return conv((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))


# ---------------------------------------------------------------- scenarios

import json  # noqa: E402
import re  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402

SCENARIOS = EXAMPLES / "scenarios"


def set_key(text: str, key: str, value) -> str:
    """Replace the first `key: ...` line's value (keeps indentation and comment)."""
    pat = re.compile(rf"^(\s*{re.escape(key)}:\s*)([^#\n]*?)(\s*#.*)?$", re.M)
    new, n = pat.subn(lambda m: f"{m.group(1)}{value}{m.group(3) or ''}", text, count=1)
    assert n == 1, f"no `{key}:` line to set"
    return new


def scenario(name: str, **values) -> str:
    """An examples/scenarios file, ready to run, with `key=value` lines replaced."""
    text = (SCENARIOS / f"{name}.yaml").read_text()
    for k, v in values.items():
        text = set_key(text, k, v)
    return text


# ---------------------------------------------------------------- the loop

@dataclass
class LoopResult:
    t: "object"  # numpy arrays, one row per answered tick
    odom: "object"  # raw odometry [px, py, pz, qx, qy, qz, qw, vx, vy, vz, wx, wy, wz] per tick
    ned: "object"  # [N, E, psi, u, v, r]
    command: "object"
    extra: "object"
    wall_s: float
    summary: dict = field(default_factory=dict)

    @property
    def speed_up(self) -> float:
        """Simulated seconds per wall second between the first and last answered tick."""
        return (self.t[-1] - self.t[0]) / self.wall_s


def node_summary(log: str) -> dict:
    for line in reversed(log.splitlines()):
        if '"summary":"vessel-sim"' in line:
            return json.loads(line[line.index("{"):])
    return {}


def _raw_odom(o):
    p, q = o.pose.pose.position, o.pose.pose.orientation
    v, w = o.twist.twist.linear, o.twist.twist.angular
    return [p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z]


def run_closed_loop(start, ns: str, inputs: dict, writer, answer, zero_command, timeout_s=600.0,
                    max_speed_up=None) -> LoopResult:
    """Drive a lockstep simulator: answer every published tick k >= 1 with `answer(t_s,
    samples) -> (command message, extra row)`, tick 0 (which may be published before this
    peer has matched) with `zero_command(stamp)`, until the node exits. `start()` starts the
    node on the domain of `writer`'s participant, after the readers exist. `max_speed_up`
    paces the loop (e.g. for a recorder that must keep up); None: as fast as it goes."""
    import numpy as np
    from cyclonedds.core import ReadCondition, SampleState, ViewState, InstanceState, WaitSet
    from cyclonedds.util import duration

    from conftest import Peer
    import ros_types as rt

    node = start()
    Peer.wait_matched(writer, 1, timeout=20.0)
    writer.write(zero_command(rt.Time(sec=0, nanosec=0)))
    ticks = TickInputs(inputs)
    ws = WaitSet(writer.participant)
    for r in inputs.values():
        ws.attach(ReadCondition(r, SampleState.Any | ViewState.Any | InstanceState.Any))
    rows_t, rows_odom, rows_ned, rows_cmd, rows_extra = [], [], [], [], []
    t_wall0 = t_wall1 = None
    deadline = time.monotonic() + timeout_s
    while True:
        got = ticks.poll()
        for stamp_ns, samples in got:
            if stamp_ns == 0:
                continue  # answered above, whether or not it arrived
            t_s = stamp_ns * 1e-9
            msg, cmd_row, extra = answer(t_s, samples)
            if max_speed_up and t_wall0 is not None:
                due = t_wall0 + (t_s - rows_t[0]) / max_speed_up
                time.sleep(max(0.0, due - time.monotonic()))
            writer.write(msg)
            now = time.monotonic()
            t_wall0 = now if t_wall0 is None else t_wall0
            t_wall1 = now
            rows_t.append(t_s)
            rows_odom.append(_raw_odom(samples["odom"]))
            x = odom_to_ned(samples["odom"])
            rows_ned.append([x.north_m, x.east_m, x.psi_rad, x.u_mps, x.v_mps, x.r_radps])
            rows_cmd.append(cmd_row)
            rows_extra.append(extra)
        if not got:
            if not node.alive():
                # Drain what the last ticks left behind, then stop.
                if not ticks.poll():
                    break
            ws.wait(duration(milliseconds=50))
        if time.monotonic() > deadline:
            node.stop()
            raise AssertionError(f"closed loop did not finish within {timeout_s} s:\n{node.log()[-3000:]}")
    summary = node_summary(node.log())
    assert rows_t, f"no tick answered:\n{node.log()[-3000:]}"
    return LoopResult(
        t=np.array(rows_t),
        odom=np.array(rows_odom),
        ned=np.array(rows_ned),
        command=np.array(rows_cmd),
        extra=np.array(rows_extra),
        wall_s=max(t_wall1 - t_wall0, 1e-9),
        summary=summary,
    )


def thruster_array(rt, speeds, stamp):
    """std_msgs/Float64MultiArray for `thrusters/cmd`, the tick's stamp in dim[0].label."""
    label = f"stamp={stamp.sec}.{stamp.nanosec:09d}"
    return rt.Float64MultiArray(
        layout=rt.MultiArrayLayout(dim=[rt.MultiArrayDimension(label=label, size=len(speeds), stride=len(speeds))], data_offset=0),
        data=[float(s) for s in speeds],
    )


def stamp_of(rt, t_s: float):
    ns = int(round(t_s * 1e9))
    return rt.Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


# ---------------------------------------------------------------- the two example loops

def otter_autopilot_loop(sim, heading_deg=60.0, speed_mps=1.5, tuning=None, max_speed_up=None,
                        **scenario_values) -> LoopResult:
    """The Otter scenario in lockstep, driven by examples/otter_autopilot's control law over
    cyclonedds: odometry in, `thrusters/cmd` (stamped array, port then starboard) out."""
    import math

    from conftest import Peer, next_domain
    import ros_types as rt
    from otter_autopilot.control_law import HeadingSpeedAutopilot

    peer = Peer(next_domain())
    odom = peer.reader("/otter/odom", rt.Odometry)
    cmd = peer.writer("/otter/thrusters/cmd", rt.Float64MultiArray)
    law = HeadingSpeedAutopilot(tuning=tuning)
    law.set_setpoint(math.radians(heading_deg), speed_mps)

    def answer(t_s, samples):
        o = samples["odom"]
        x = odom_to_ned(o)
        out = law.update(t_s, x.psi_rad, x.r_radps, x.u_mps)
        return (
            thruster_array(rt, out.shaft_speed_radps, o.header.stamp),
            list(out.shaft_speed_radps),
            [out.heading_error_rad, out.psi_ref_rad, out.u_ref_mps],
        )

    text = scenario("otter_autopilot", **scenario_values)
    return run_closed_loop(
        lambda: sim(text, domain=peer.domain, peer=peer),
        "/otter",
        {"odom": odom},
        cmd,
        answer,
        lambda stamp: thruster_array(rt, [0.0, 0.0], stamp),
        max_speed_up=max_speed_up,
    )


def supply_dp_loop(sim, setpoint=(0.0, 0.0, 0.0), tuning=None, max_speed_up=None, timeline: str = "",
                   **scenario_values) -> LoopResult:
    """The supply vessel scenario in lockstep, driven by examples/supply_dp's control law over
    cyclonedds: odometry and `wrench/wind` of the same tick in, `cmd_wrench_stamped` out."""
    import marine_frames
    from conftest import Peer, next_domain
    import ros_types as rt
    from supply_dp.control_law import DpController

    peer = Peer(next_domain())
    odom = peer.reader("/supply/odom", rt.Odometry)
    wind = peer.reader("/supply/wrench/wind", rt.WrenchStamped)
    cmd = peer.writer("/supply/cmd_wrench_stamped", rt.WrenchStamped)
    law = DpController(tuning=tuning)
    law.set_setpoint(*setpoint)

    def wrench(stamp, frame, X, Y, N):
        (fx, fy, fz), (tx, ty, tz) = marine_frames.frd_to_flu((X, Y, 0.0), (0.0, 0.0, N))
        return rt.WrenchStamped(
            header=rt.Header(stamp=stamp, frame_id=frame),
            wrench=rt.Wrench(force=rt.Vector3(x=fx, y=fy, z=fz), torque=rt.Vector3(x=tx, y=ty, z=tz)),
        )

    def answer(t_s, samples):
        o, w = samples["odom"], samples["wind"]
        x = odom_to_ned(o)
        frd = not w.header.frame_id.endswith("_frd")
        f, m = w.wrench.force, w.wrench.torque
        tau_wind = (f.x, -f.y, -m.z) if frd else (f.x, f.y, m.z)
        out = law.update(t_s, (x.north_m, x.east_m, x.psi_rad), (x.u_mps, x.v_mps, x.r_radps), tau_wind)
        return (
            wrench(o.header.stamp, o.child_frame_id, *out.tau_body),
            list(out.tau_body),
            [out.position_error_m, *tau_wind],
        )

    text = scenario("supply_dp", **scenario_values) + (f"timeline:\n{timeline}" if timeline else "")
    return run_closed_loop(
        lambda: sim(text, domain=peer.domain, peer=peer),
        "/supply",
        {"odom": odom, "wind": wind},
        cmd,
        answer,
        lambda stamp: wrench(stamp, "supply/base_link", 0.0, 0.0, 0.0),
        max_speed_up=max_speed_up,
    )
