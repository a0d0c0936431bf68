"""robot_description over DDS: the URDF the node publishes (std_msgs/String, transient local),
read by a reader that joins after it was sent, parsed by urdf_parser_py (ROS's own Python
URDF parser) and checked against the vessel file, read here with PyYAML: link names, joint
origins (FRD positions turned into FLU here), hull sizes, fin axes and limits; and against
the frames the node really publishes on /tf_static and /tf (every frame a link, every
transform a joint's origin at rest).
"""

import math
import pathlib
from dataclasses import dataclass

import numpy as np
import yaml
from cyclonedds.idl import IdlStruct
from urdf_parser_py.urdf import URDF

import ros_types as rt
from conftest import TF_STATIC_QOS, Peer, scenario_yaml

REPO = pathlib.Path(__file__).resolve().parents[2]


@dataclass
class String(IdlStruct, typename="std_msgs::msg::dds_::String_"):
    data: str = ""


def vessel_file(name):
    return yaml.safe_load((REPO / "config" / "vessels" / f"{name}.yaml").read_text())


def flu(v):
    """FRD (the vessel file's BODY axes) to FLU."""
    return np.array([v[0], -v[1], -v[2]], dtype=float)


def quat_from_rpy(r, p, y):
    """URDF rpy (R = Rz(y) Ry(p) Rx(r)) as [x, y, z, w], written out."""
    cr, sr, cp, sp, cy, sy = math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2), math.cos(y / 2), math.sin(y / 2)
    return np.array([
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ])


def same_rotation(q1, q2):
    return min(np.abs(q1 - q2).max(), np.abs(q1 + q2).max()) < 1e-9


def start(sim, vessel, ned=False):
    ros = "frames: ned_frd" if ned else ""
    node = sim(scenario_yaml(vessel=vessel, namespace="/boat", ros_extra=ros))
    p = node.peer
    # Joined after the node sent its one sample (a first reader has it): transient local
    # must hand it over.
    for topic, cls in (("/boat/robot_description", String), ("/tf_static", rt.TFMessage)):
        Peer.take_until(p.reader(topic, cls, qos=TF_STATIC_QOS), timeout=10.0)
    desc = p.reader("/boat/robot_description", String, qos=TF_STATIC_QOS)
    tf_static = p.reader("/tf_static", rt.TFMessage, qos=TF_STATIC_QOS)
    tf = p.reader("/tf", rt.TFMessage)
    urdf_text = Peer.take_until(desc, timeout=10.0)[0].data
    statics = Peer.take_until(tf_static, timeout=10.0)[0].transforms
    dynamic = Peer.take_until(tf, timeout=10.0)[0].transforms
    return URDF.from_xml_string(urdf_text), statics, dynamic


def check_against_tf(robot, statics, dynamic, world):
    joints = {j.child: j for j in robot.joints}
    links = {l.name for l in robot.links}
    for t in statics + dynamic:
        if t.header.frame_id == world:
            continue  # world -> world companion, world -> body: not the craft's
        child = t.child_frame_id
        assert child in links, f"{child} on tf but no URDF link"
        j = joints[child]
        assert j.parent == t.header.frame_id, (child, j.parent, t.header.frame_id)
        xyz = np.array([t.transform.translation.x, t.transform.translation.y, t.transform.translation.z])
        assert np.abs(np.array(j.origin.xyz) - xyz).max() < 1e-12, (child, j.origin.xyz, xyz)
        if t in statics:
            q = t.transform.rotation
            assert same_rotation(quat_from_rpy(*j.origin.rpy), np.array([q.x, q.y, q.z, q.w])), child
    # Every link is a frame the node publishes; the root is the one the world carries (odometry).
    assert links <= {t.child_frame_id for t in statics + dynamic}
    assert robot.get_root() in {t.child_frame_id for t in dynamic if t.header.frame_id == world}


def test_otter_urdf_matches_vessel_file_and_tf(sim):
    robot, statics, dynamic = start(sim, "otter")
    v = vessel_file("otter")
    thrusters = [t["name"] for t in v["thrusters"]]
    sensors = [s["name"] for s in v["sensors"]]
    expected = {"boat/base_link", "boat/base_link_frd"} | {f"boat/thruster_{n}" for n in thrusters} | {
        f"boat/{n}" for n in sensors}
    assert {l.name for l in robot.links} == expected
    assert robot.get_root() == "boat/base_link"
    joints = {j.child: j for j in robot.joints}
    for t in v["thrusters"]:
        j = joints[f"boat/thruster_{t['name']}"]
        assert j.type == "fixed" and j.parent == "boat/base_link"
        assert np.abs(np.array(j.origin.xyz) - flu(t["position_m"])).max() < 1e-12
        assert same_rotation(quat_from_rpy(*j.origin.rpy), np.array([0, 0, 0, 1.0]))  # thrust along x
    for s in v["sensors"]:
        j = joints[f"boat/{s['name']}"]
        assert np.abs(np.array(j.origin.xyz) - flu(s["position_m"])).max() < 1e-12
    # Hull: the two Froude-Krylov pontoons, twice their draft high, on the waterline.
    boxes = sorted(((tuple(vis.origin.xyz), tuple(vis.geometry.size)) for vis in robot.link_map["boat/base_link"].visuals))
    want = sorted(((p["x_m"], -p["y_m"], 0.0), (p["length_m"], p["beam_m"], 2 * p["draft_m"]))
                  for p in v["waves"]["pontoons"])
    assert np.allclose(np.array([b[0] + b[1] for b in boxes]), np.array([w[0] + w[1] for w in want]), atol=1e-12)
    check_against_tf(robot, statics, dynamic, "world")


def test_remus_urdf_fins_and_ned_frames(sim):
    robot, statics, dynamic = start(sim, "remus100", ned=True)
    v = vessel_file("remus100")
    joints = {j.child: j for j in robot.joints}
    assert robot.get_root() == "boat/base_link_frd"
    for f in v["fins"]:
        j = joints[f"boat/fin_{f['name']}_frd"]
        assert j.type == "revolute"
        assert np.abs(np.array(j.origin.xyz) - np.array(f["position_m"], dtype=float)).max() < 1e-12  # FRD as the file
        # Turned about x x lift_direction (the leading edge swings toward the lift).
        axis = np.cross([1.0, 0, 0], f["lift_direction"])
        assert np.abs(np.array(j.axis) - axis / np.linalg.norm(axis)).max() < 1e-12
        lim = math.radians(f["max_angle_deg"])
        assert abs(j.limit.lower + lim) < 1e-12 and abs(j.limit.upper - lim) < 1e-12
    # An underwater craft: a cylinder of the cross-flow length and beam along x.
    (hull,) = robot.link_map["boat/base_link_frd"].visuals
    cf = v["damping"]["cross_flow"]
    assert abs(hull.geometry.length - cf["length_m"]) < 1e-12
    assert abs(hull.geometry.radius - cf["beam_m"] / 2) < 1e-12
    assert np.allclose(hull.origin.rpy, [0, math.pi / 2, 0])
    names = {l.name for l in robot.links}
    assert {f"boat/{s['name']}_frd" for s in v["sensors"]} <= names
    check_against_tf(robot, statics, dynamic, "world_ned")


def test_supply_box_hull_and_turned_thrusters(sim):
    """The supply vessel: a box hull from the cross-flow strip (L x B x 2 T on the waterline), and
    tunnel thrusters pushing along y, whose joints turn x onto their thrust as /tf_static does."""
    robot, statics, dynamic = start(sim, "supply")
    v = vessel_file("supply")
    (hull,) = robot.link_map["boat/base_link"].visuals
    cf = v["damping"]["cross_flow"]
    assert np.allclose(hull.geometry.size, [cf["length_m"], cf["beam_m"], 2 * cf["draft_m"]], atol=1e-12)
    joints = {j.child: j for j in robot.joints}
    for t in v["thrusters"]:
        j = joints[f"boat/thruster_{t['name']}"]
        q = quat_from_rpy(*j.origin.rpy)
        x, y, z, w = q
        # The joint frame's x axis in the (FLU) body: the first column of R(q).
        axis = np.array([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])
        assert np.abs(axis - flu(t["direction"])).max() < 1e-9, (t["name"], axis)
    check_against_tf(robot, statics, dynamic, "world")
