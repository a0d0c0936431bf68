#!/usr/bin/env python3
"""Render one frame of the simulator's scene to PNG (matplotlib): the sea patch, the hull from
robot_description, thrust and environment-load arrows, wind and current, the track.

    python3 tools/render_scene.py --live --namespace /otter --out scene.png
    python3 tools/render_scene.py --bag run_bag --namespace /otter --at 30 --out scene.png

--live reads the node's markers/* topics, /tf, /tf_static and robot_description over DDS (the
`cyclonedds` package, no ROS 2 install; ROS_DOMAIN_ID selects the domain) and renders the
newest tick that every marker topic and /tf carry. --bag reads a rosbag2 (MCAP or sqlite3) with
`rosbags` and renders the tick nearest --at seconds of simulation time (default: the last).
The frame is drawn in the world frame the node published (ENU by default: x East, y North,
z up), arrows in other frames carried there through the recorded tf tree. Prints one line
saying what was drawn.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

MARKER_TOPICS = ("sea", "loads", "environment", "track")
ARROW, LINE_STRIP, TEXT_VIEW_FACING, TRIANGLE_LIST = 0, 4, 9, 11


def stamp_ns(t) -> int:
    return t.sec * 1_000_000_000 + t.nanosec


# ---------------------------------------------------------------- tf

def quat_rotate(q, v):
    """Rotate v by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    u = np.array([x, y, z])
    v = np.asarray(v, dtype=float)
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


class Tf:
    """A tf tree: child -> (parent, translation, rotation); `to(frame, world)` composes."""

    def __init__(self):
        self.edges = {}

    def add(self, transforms):
        for t in transforms:
            tr, ro = t.transform.translation, t.transform.rotation
            self.edges[t.child_frame_id] = (t.header.frame_id, np.array([tr.x, tr.y, tr.z]), (ro.x, ro.y, ro.z, ro.w))

    def to(self, frame, world):
        """(translation, rotation) of `frame` in `world`, or None if the tree has no path."""
        p, q = np.zeros(3), (0.0, 0.0, 0.0, 1.0)
        seen = 0
        while frame != world:
            if frame not in self.edges or seen > 64:
                return None
            parent, t, r = self.edges[frame]
            # x_parent = t + R x_child: prepend this edge.
            p = t + quat_rotate(r, p)
            q = quat_mul(r, q)
            frame, seen = parent, seen + 1
        return p, q

    def apply(self, frame, world, pts):
        pose = self.to(frame, world)
        if pose is None:
            return None
        p, q = pose
        return np.array([p + quat_rotate(q, x) for x in pts])


# ---------------------------------------------------------------- hull from robot_description

def hull_boxes(urdf_text):
    """(link, centre, size) of each box, cylinder (as its bounding box) and sphere visual."""
    out = []
    if not urdf_text:
        return out
    root = ET.fromstring(urdf_text)
    for link in root.findall("link"):
        for vis in link.findall("visual"):
            g = vis.find("geometry")
            o = vis.find("origin")
            xyz = np.array([float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()])
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            if g.find("box") is not None:
                size = np.array([float(v) for v in g.find("box").get("size").split()])
            elif g.find("cylinder") is not None:
                c = g.find("cylinder")
                r, ln = float(c.get("radius")), float(c.get("length"))
                # Along x when turned by pitch pi/2 (as vessel-sim writes them), else along z.
                size = np.array([ln, 2 * r, 2 * r]) if abs(abs(rpy[1]) - math.pi / 2) < 1e-6 else np.array([2 * r, 2 * r, ln])
            elif g.find("sphere") is not None:
                size = np.full(3, 2 * float(g.find("sphere").get("radius")))
            else:
                continue
            out.append((link.get("name"), xyz, size))
    return out


def box_edges(centre, size):
    h = size / 2
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h + centre
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    return [(corners[a], corners[b]) for a, b in edges]


# ---------------------------------------------------------------- drawing

def render(frame, out: Path, title: str = "") -> dict:
    """Draw `frame` (markers by topic, tf, world frame id, robot_description) into `out`: the
    scene in 3-D on the left, a plan view around the craft on the right."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    tf, world = frame["tf"], frame["world"]
    fig = plt.figure(figsize=(15, 6.8), dpi=100)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    plan = fig.add_subplot(1, 2, 2)
    drawn = {"sea_triangles": 0, "arrows": 0, "labels": 0, "track_points": 0, "urdf_visuals": 0}
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    near = []  # points the plan view must show (craft, arrows)

    for m in frame["markers"]["sea"].markers:
        if m.type != TRIANGLE_LIST or not m.points:
            continue
        pts = tf.apply(m.header.frame_id, world, [(p.x, p.y, p.z) for p in m.points])
        tris = pts.reshape(-1, 3, 3)
        cols = np.array([(c.r, c.g, c.b, c.a) for c in m.colors]).reshape(-1, 3, 4).mean(axis=1)
        ax.add_collection3d(Poly3DCollection(tris, facecolors=cols, edgecolors="none"))
        plan.add_collection(PolyCollection(tris[:, :, :2], facecolors=cols, edgecolors="none", zorder=0))
        drawn["sea_triangles"] += len(tris)
        lo, hi = np.minimum(lo, pts.min(axis=0)), np.maximum(hi, pts.max(axis=0))
    for topic in ("loads", "environment"):
        for m in frame["markers"][topic].markers:
            colour = (m.color.r * 0.8, m.color.g * 0.8, m.color.b * 0.8)
            if m.type == ARROW and len(m.points) == 2:
                pts = tf.apply(m.header.frame_id, world, [(p.x, p.y, p.z) for p in m.points])
                if pts is None:
                    continue
                d = pts[1] - pts[0]
                if np.linalg.norm(d) > 0:
                    ax.quiver(*pts[0], *d, color=colour, linewidth=2, arrow_length_ratio=0.25)
                    if np.hypot(d[0], d[1]) > 1e-9:
                        plan.annotate("", xy=pts[1][:2], xytext=pts[0][:2], zorder=3,
                                      arrowprops=dict(arrowstyle="-|>", color=colour, linewidth=2))
                near.extend([pts[0], pts[1]])
                drawn["arrows"] += 1
            elif m.type == TEXT_VIEW_FACING:
                pts = tf.apply(m.header.frame_id, world, [(m.pose.position.x, m.pose.position.y, m.pose.position.z)])
                if pts is not None:
                    ax.text(*pts[0], m.text, color=colour, fontsize=7)
                    plan.text(*pts[0][:2], m.text, color=colour, fontsize=8, zorder=4)
                    drawn["labels"] += 1
    for m in frame["markers"]["track"].markers:
        if m.type == LINE_STRIP and m.points:
            pts = tf.apply(m.header.frame_id, world, [(p.x, p.y, p.z) for p in m.points])
            colour = (m.color.r, m.color.g * 0.8, m.color.b)
            ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=colour, linewidth=1.5)
            plan.plot(pts[:, 0], pts[:, 1], color=colour, linewidth=1.5, zorder=2)
            near.append(pts[-1])
            drawn["track_points"] += len(pts)
    for link, centre, size in hull_boxes(frame.get("robot_description")):
        for a, b in box_edges(centre, size):
            seg = tf.apply(link, world, [a, b])
            if seg is not None:
                ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=(0.85, 0.45, 0.1), linewidth=1.2)
                plan.plot(seg[:, 0], seg[:, 1], color=(0.85, 0.45, 0.1), linewidth=1.2, zorder=2)
                near.extend(seg)
        drawn["urdf_visuals"] += 1
    names = ("x East", "y North", "z up") if not world.endswith("_ned") else ("x North", "y East", "z down")
    if np.all(np.isfinite(lo)):
        c, span = (lo + hi) / 2, (hi - lo)
        half = max(span[0], span[1]) / 2
        ax.set_xlim(c[0] - half, c[0] + half)
        ax.set_ylim(c[1] - half, c[1] + half)
        zh = max(span[2], 0.1 * half)
        ax.set_zlim(c[2] - zh, c[2] + zh)
        ax.set_box_aspect((1, 1, 0.35))
    if near:
        pts = np.array(near)
        c = (pts.min(axis=0) + pts.max(axis=0)) / 2
        half = 0.6 * max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]), 1e-3)
        plan.set_xlim(c[0] - half, c[0] + half)
        plan.set_ylim(c[1] - half, c[1] + half)
    plan.set_aspect("equal")
    for a in (ax, plan):
        a.set_xlabel(f"{names[0]} [m]")
        a.set_ylabel(f"{names[1]} [m]")
    ax.set_zlabel(f"{names[2]} [m]")
    ax.view_init(elev=30, azim=-60)
    ax.set_title("sea patch, loads, wind and current, track")
    plan.set_title("plan view around the craft")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return drawn


def pick(by_topic: dict, tf_by_stamp: dict, at_ns: int | None):
    """The stamp every marker topic and /tf have: the newest, or the one nearest `at_ns`."""
    common = set(tf_by_stamp)
    for t in MARKER_TOPICS:
        common &= set(by_topic[t])
    if not common:
        return None
    return max(common) if at_ns is None else min(common, key=lambda s: abs(s - at_ns))


def frame_at(stamp, by_topic, tf_by_stamp, statics, description, world):
    tf = Tf()
    tf.add(statics)
    tf.add(tf_by_stamp[stamp])
    return {"markers": {t: by_topic[t][stamp] for t in MARKER_TOPICS}, "tf": tf, "world": world,
            "robot_description": description}


def world_of(tf_msgs, body_hint):
    """The world frame: the parent of the transform whose child is the body."""
    for transforms in tf_msgs:
        for t in transforms:
            if t.child_frame_id.endswith(body_hint):
                return t.header.frame_id
    return "world"


# ---------------------------------------------------------------- sources

def from_bag(path: Path, ns: str, distro: str, at_s: float | None):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore({"jazzy": Stores.ROS2_JAZZY, "humble": Stores.ROS2_HUMBLE}[distro])
    prefix = ns.rstrip("/")
    by_topic = {t: {} for t in MARKER_TOPICS}
    tf_by_stamp, statics, description = {}, [], None
    with AnyReader([Path(path)], default_typestore=store) as reader:
        for conn, _, raw in reader.messages():
            topic = conn.topic
            wanted = topic in ("/tf", "/tf_static", f"{prefix}/robot_description") or topic.startswith(f"{prefix}/markers/")
            if not wanted:
                continue
            msg = reader.deserialize(raw, conn.msgtype)
            if topic == "/tf":
                for t in msg.transforms:
                    tf_by_stamp.setdefault(stamp_ns(t.header.stamp), []).append(t)
            elif topic == "/tf_static":
                statics.extend(msg.transforms)
            elif topic.endswith("/robot_description"):
                description = msg.data
            else:
                name = topic.rsplit("/", 1)[1]
                if name in by_topic and msg.markers:
                    by_topic[name][stamp_ns(msg.markers[0].header.stamp)] = msg
    stamp = pick(by_topic, tf_by_stamp, None if at_s is None else int(at_s * 1e9))
    if stamp is None:
        raise SystemExit(f"{path}: no tick with every one of {prefix}/markers/{{{','.join(MARKER_TOPICS)}}} and /tf")
    world = world_of(tf_by_stamp.values(), "base_link") if tf_by_stamp else "world"
    return stamp, frame_at(stamp, by_topic, tf_by_stamp, statics, description, world)


def from_live(ns: str, distro: str, timeout_s: float, domain: int | None):
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    from rosbags.typesys import Stores, get_typestore

    from dds_types import IdlFactory

    idl = IdlFactory(get_typestore({"jazzy": Stores.ROS2_JAZZY, "humble": Stores.ROS2_HUMBLE}[distro]))
    domain = int(os.environ.get("ROS_DOMAIN_ID", "0")) if domain is None else domain
    dp = DomainParticipant(domain)
    reliable = Policy.Reliability.Reliable(duration(milliseconds=100))
    volatile = Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(50))
    latched = Qos(reliable, Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
    prefix = ns.rstrip("/")

    def reader(name, ros_type, qos):
        return DataReader(dp, Topic(dp, "rt" + name, idl(ros_type)), qos=qos)

    readers = {t: reader(f"{prefix}/markers/{t}", "visualization_msgs/msg/MarkerArray", volatile) for t in MARKER_TOPICS}
    tf_r = reader("/tf", "tf2_msgs/msg/TFMessage", Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(500)))
    static_r = reader("/tf_static", "tf2_msgs/msg/TFMessage", latched)
    desc_r = reader(f"{prefix}/robot_description", "std_msgs/msg/String", latched)
    by_topic = {t: {} for t in MARKER_TOPICS}
    tf_by_stamp, statics, description = {}, [], None
    deadline = time.monotonic() + timeout_s
    stamp = None
    while time.monotonic() < deadline:
        for name, r in readers.items():
            for m in r.take(N=100):
                if getattr(m, "markers", None):
                    by_topic[name][stamp_ns(m.markers[0].header.stamp)] = m
        for m in tf_r.take(N=500):
            for t in getattr(m, "transforms", []):
                tf_by_stamp.setdefault(stamp_ns(t.header.stamp), []).append(t)
        for m in static_r.take(N=10):
            statics.extend(getattr(m, "transforms", []))
        for m in desc_r.take(N=1):
            if getattr(m, "data", None):
                description = m.data
        stamp = pick(by_topic, tf_by_stamp, None)
        # The static frames and the hull come once, early: wait a moment for them too.
        if stamp is not None and statics and (description is not None or time.monotonic() > deadline - timeout_s / 2):
            break
        time.sleep(0.05)
    if stamp is None:
        raise SystemExit(f"no tick of {prefix}/markers/* with its /tf within {timeout_s} s (domain {domain})")
    world = world_of(tf_by_stamp.values(), "base_link")
    return stamp, frame_at(stamp, by_topic, tf_by_stamp, statics, description, world)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--bag", type=Path, help="rosbag2 directory (MCAP or sqlite3)")
    src.add_argument("--live", action="store_true", help="read the running node over DDS")
    ap.add_argument("--namespace", default="/", help="the node's namespace (default /)")
    ap.add_argument("--at", type=float, help="with --bag: the tick nearest this simulation time, s")
    ap.add_argument("--distro", choices=("jazzy", "humble"), default="jazzy")
    ap.add_argument("--timeout", type=float, default=15.0, help="with --live: seconds to wait")
    ap.add_argument("--out", type=Path, default=Path("scene.png"))
    args = ap.parse_args(argv)
    if args.bag:
        stamp, frame = from_bag(args.bag, args.namespace, args.distro, args.at)
    else:
        stamp, frame = from_live(args.namespace, args.distro, args.timeout, None)
    title = f"{args.namespace.rstrip('/') or '/'} at t = {stamp * 1e-9:.2f} s"
    drawn = render(frame, args.out, title)
    print(f"{args.out}: t = {stamp * 1e-9:.3f} s, " + ", ".join(f"{k} {v}" for k, v in drawn.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
