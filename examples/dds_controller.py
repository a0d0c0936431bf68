#!/usr/bin/env python3
"""Run an example control law against a running simulator over DDS, without ROS 2.

    vessel-sim run examples/scenarios/otter_autopilot.yaml &
    python3 examples/dds_controller.py otter --heading-deg 60 --speed-mps 1.5

    vessel-sim run examples/scenarios/supply_dp.yaml &
    python3 examples/dds_controller.py supply --north-m 0 --east-m 0 --heading-deg 0

    vessel-sim run examples/scenarios/remus_autopilot.yaml &
    python3 examples/dds_controller.py remus --depth-m 15 --heading-deg 90

The same control laws as the rclpy nodes (otter_autopilot/, supply_dp/, remus_autopilot/), with the `cyclonedds`
package as transport and message types from the rosbags type store (tools/dds_types.py):
for machines without a ROS 2 install. Topics, frames and stamps as the rclpy nodes: odometry
(and the wind wrench for DP) in; `thrusters/cmd` or `fins/cmd` (stamped arrays) or
`cmd_wrench_stamped` out,
one answer per published tick, so it drives lockstep scenarios. Stops when no tick came for
--idle-exit-s seconds. ROS_DOMAIN_ID selects the domain; discovery stays on loopback.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tools"))

# The simulator keeps discovery on localhost by default: so does this peer.
os.environ.setdefault(
    "CYCLONEDDS_URI",
    '<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo" multicast="true"/>'
    "</Interfaces></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    '<Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>',
)

from cyclonedds.core import InstanceState, Policy, Qos, ReadCondition, SampleState, ViewState, WaitSet  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

import marine_frames  # noqa: E402
from dds_types import IdlFactory  # noqa: E402

QOS = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile, Policy.History.KeepLast(10))


class Peer:
    def __init__(self, domain: int):
        self.dp = DomainParticipant(domain)
        self.types = IdlFactory(get_typestore(Stores.ROS2_JAZZY))

    def reader(self, topic, ros_type):
        return DataReader(self.dp, Topic(self.dp, "rt" + topic, self.types(ros_type)), qos=QOS)

    def writer(self, topic, ros_type):
        return DataWriter(self.dp, Topic(self.dp, "rt" + topic, self.types(ros_type)), qos=QOS)


def _key(msg):
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def _state(odom):
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    v, w = odom.twist.twist.linear, odom.twist.twist.angular
    conv = marine_frames.state_from_ned_frd if odom.header.frame_id.endswith("_ned") else marine_frames.state_from_enu_flu
    return conv((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (v.x, v.y, v.z), (w.x, w.y, w.z))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("vessel", choices=("otter", "supply", "remus"))
    ap.add_argument("--namespace", help="simulator namespace (default /otter, /supply or /remus)")
    ap.add_argument("--heading-deg", type=float, default=None, help="NED heading setpoint")
    ap.add_argument("--speed-mps", type=float, default=1.5, help="Otter: surge speed setpoint")
    ap.add_argument("--depth-m", type=float, default=10.0, help="REMUS: depth setpoint")
    ap.add_argument("--north-m", type=float, default=0.0, help="DP: position setpoint")
    ap.add_argument("--east-m", type=float, default=0.0)
    ap.add_argument("--no-wind-feed-forward", action="store_true")
    ap.add_argument("--max-speed-up", type=float, help="pace a lockstep run to at most this x real time")
    ap.add_argument("--idle-exit-s", type=float, default=5.0)
    args = ap.parse_args(argv)
    ns = args.namespace or f"/{args.vessel}"
    peer = Peer(int(os.environ.get("ROS_DOMAIN_ID", "0")))
    odom = peer.reader(f"{ns}/odom", "nav_msgs/msg/Odometry")
    readers = {"odom": odom}
    T = peer.types
    if args.vessel == "otter":
        from otter_autopilot.control_law import HeadingSpeedAutopilot

        law = HeadingSpeedAutopilot()
        law.set_setpoint(math.radians(args.heading_deg or 0.0), args.speed_mps)
        out_writer = peer.writer(f"{ns}/thrusters/cmd", "std_msgs/msg/Float64MultiArray")
        Array, Layout, Dim = T("std_msgs/msg/Float64MultiArray"), T("std_msgs/msg/MultiArrayLayout"), T("std_msgs/msg/MultiArrayDimension")

        def command(stamp, samples):
            speeds = [0.0, 0.0]
            if samples is not None:
                x = _state(samples["odom"])
                speeds = list(law.update(_key(samples["odom"]) * 1e-9, x.psi_rad, x.r_radps, x.u_mps).shaft_speed_radps)
            label = f"stamp={stamp.sec}.{stamp.nanosec:09d}"
            return Array(layout=Layout(dim=[Dim(label=label, size=2, stride=2)], data_offset=0), data=speeds)
    elif args.vessel == "remus":
        from remus_autopilot.control_law import DepthHeadingAutopilot

        law = DepthHeadingAutopilot()
        law.set_setpoint(args.depth_m, math.radians(args.heading_deg or 0.0))
        out_writer = peer.writer(f"{ns}/fins/cmd", "std_msgs/msg/Float64MultiArray")
        Array, Layout, Dim = T("std_msgs/msg/Float64MultiArray"), T("std_msgs/msg/MultiArrayLayout"), T("std_msgs/msg/MultiArrayDimension")

        def command(stamp, samples):
            fins = [0.0, 0.0]
            if samples is not None:
                o = samples["odom"]
                p, q = o.pose.pose.position, o.pose.pose.orientation
                v, w = o.twist.twist.linear, o.twist.twist.angular
                conv = marine_frames.state6_from_ned_frd if o.header.frame_id.endswith("_ned") else marine_frames.state6_from_enu_flu
                x = conv((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (v.x, v.y, v.z), (w.x, w.y, w.z))
                out = law.update(_key(o) * 1e-9, x.down_m, x.theta_rad, x.q_radps, x.horizontal.psi_rad, x.horizontal.r_radps)
                fins = [out.rudder_rad, out.stern_planes_rad]
            label = f"stamp={stamp.sec}.{stamp.nanosec:09d}"
            return Array(layout=Layout(dim=[Dim(label=label, size=2, stride=2)], data_offset=0), data=fins)
    else:
        from supply_dp.control_law import DpController, DpTuning

        law = DpController(tuning=DpTuning(wind_feed_forward=not args.no_wind_feed_forward))
        law.set_setpoint(args.north_m, args.east_m, math.radians(args.heading_deg or 0.0))
        readers["wind"] = peer.reader(f"{ns}/wrench/wind", "geometry_msgs/msg/WrenchStamped")
        out_writer = peer.writer(f"{ns}/cmd_wrench_stamped", "geometry_msgs/msg/WrenchStamped")
        WS, Header, Wrench, V3 = (T("geometry_msgs/msg/WrenchStamped"), T("std_msgs/msg/Header"),
                                  T("geometry_msgs/msg/Wrench"), T("geometry_msgs/msg/Vector3"))

        def command(stamp, samples):
            tau, frame = (0.0, 0.0, 0.0), ""
            if samples is not None:
                o, w = samples["odom"], samples["wind"]
                x = _state(o)
                f, m = w.wrench.force, w.wrench.torque
                wind = (f.x, f.y, m.z) if w.header.frame_id.endswith("_frd") else (f.x, -f.y, -m.z)
                tau = law.update(_key(o) * 1e-9, (x.north_m, x.east_m, x.psi_rad), (x.u_mps, x.v_mps, x.r_radps), wind).tau_body
                frame = o.child_frame_id
            (fx, fy, fz), (tx, ty, tz) = marine_frames.frd_to_flu((tau[0], tau[1], 0.0), (0.0, 0.0, tau[2]))
            return WS(header=Header(stamp=stamp, frame_id=frame),
                      wrench=Wrench(force=V3(x=fx, y=fy, z=fz), torque=V3(x=tx, y=ty, z=tz)))

    Time = T("builtin_interfaces/msg/Time")
    print(f"waiting for the simulator on {ns} (domain {peer.dp.domain_id}) ...", flush=True)
    while out_writer.get_publication_matched_status().current_count == 0:
        time.sleep(0.05)
    # Tick 0 may have been published before this peer matched: answer it with zeros.
    out_writer.write(command(Time(sec=0, nanosec=0), None))
    ws = WaitSet(peer.dp)
    for r in readers.values():
        ws.attach(ReadCondition(r, SampleState.Any | ViewState.Any | InstanceState.Any))
    pending: dict[int, dict] = {}
    last_tick, first = time.monotonic(), None
    n = 0
    while time.monotonic() - last_tick < args.idle_exit_s:
        ws.wait(duration(milliseconds=100))
        for name, r in readers.items():
            for s in r.take(N=1000):
                if hasattr(s, "header"):
                    pending.setdefault(_key(s), {})[name] = s
        for k in sorted(k for k, v in pending.items() if len(v) == len(readers)):
            samples = pending.pop(k)
            for old in [j for j in pending if j < k]:
                del pending[old]
            if k == 0:
                continue
            if args.max_speed_up:
                first = first or (time.monotonic(), k)
                due = first[0] + (k - first[1]) * 1e-9 / args.max_speed_up
                time.sleep(max(0.0, due - time.monotonic()))
            out_writer.write(command(samples["odom"].header.stamp, samples))
            last_tick = time.monotonic()
            n += 1
            if n % 200 == 0:
                x = _state(samples["odom"])
                print(f"t = {k * 1e-9:8.2f} s  N = {x.north_m:8.2f} m  E = {x.east_m:8.2f} m  "
                      f"psi = {math.degrees(x.psi_rad):7.2f} deg  u = {x.u_mps:5.2f} m/s", flush=True)
    print(f"{n} ticks answered; no tick for {args.idle_exit_s} s: done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
