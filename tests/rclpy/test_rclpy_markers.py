"""The rviz2 markers as real rclpy sees them (visualization_msgs from PyPI): their frames,
namespaces, types and sizes, and their content against the node's own topics of the same
tick and the vessel file: the sea patch's centre vertex is `environment/wave_elevation` (the
grid is centred where the environment sample read it), the thrust arrows are the thrust the
vessel file's curve gives at the scenario's shaft speed, scaled as docs/see-it.md says, the wind
and current arrows are `environment/wind` and `environment/current`, the environment
wrench's arrow is `wrench/environment`, and the track ends at the odometry's position."""

import pathlib

import numpy as np
import yaml
from geometry_msgs.msg import PointStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from visualization_msgs.msg import Marker, MarkerArray

from conftest import stamp_ns

REPO = pathlib.Path(__file__).resolve().parents[2]
NS = "/otter"
SPEED = 100.0  # rad/s, both propellers
SCENARIO = f"""simulation: {{rate_hz: 100, mode: faster_than_realtime, real_time_factor: 3.0, seed: 3}}
ros: {{namespace: /otter, publish_rate_hz: 50, markers_rate_hz: 5}}
vessel: otter_consistent
commands:
  thruster_speed: {{port: {SPEED}, starboard: {SPEED}}}
environment:
  ramp_s: 20.0
  wind: {{speed_mps: 8.0, direction_from_deg: 45}}
  current: {{speed_mps: 0.4, direction_to_deg: 90}}
  waves: {{spectrum: jonswap, hs_m: 1.5, tp_s: 6.0, direction_from_deg: 30}}
"""
CELLS = 24  # grid cells per side (docs/see-it.md)


def by_stamp(msgs):
    return {stamp_ns(m.header.stamp): m for m in msgs}


def xyz(p):
    return np.array([p.x, p.y, p.z])


def test_markers_frames_sizes_and_content(sim, ros):
    node = sim(SCENARIO)
    peer = ros(node.domain, name="marker_view")
    topics = ("sea", "loads", "environment", "track")
    got = {t: peer.collector(MarkerArray, f"{NS}/markers/{t}", 100) for t in topics}
    elevation = peer.collector(PointStamped, f"{NS}/environment/wave_elevation", 1000)
    wind = peer.collector(Vector3Stamped, f"{NS}/environment/wind", 1000)
    current = peer.collector(Vector3Stamped, f"{NS}/environment/current", 1000)
    env_wrench = peer.collector(WrenchStamped, f"{NS}/wrench/environment", 1000)
    odom = peer.collector(Odometry, f"{NS}/odom", 1000)
    peer.spin_until(lambda: all(len(got[t]) >= 8 for t in topics), timeout=20.0, what="8 frames of each marker topic")
    # The state topics of the last frame's tick (the markers of a tick go out with them).
    last = stamp_ns(got["sea"][-1].markers[0].header.stamp)
    peer.spin_until(lambda: all(last in {stamp_ns(m.header.stamp) for m in x}
                                for x in (elevation, wind, current, env_wrench, odom)),
                    timeout=5.0, what="the state topics of the last marker frame's tick")

    v = yaml.safe_load((REPO / "config" / "vessels" / "otter_consistent.yaml").read_text())
    pontoons = v["waves"]["pontoons"]
    length = max(p["x_m"] + p["length_m"] / 2 for p in pontoons) - min(p["x_m"] - p["length_m"] / 2 for p in pontoons)

    def max_thrust(t):
        k = t["thrust"]
        return max(k["k_ahead"] * t["speed_max"] ** 2, k["k_astern"] * t["speed_min"] ** 2)
    thrust_ref = max(max_thrust(t) for t in v["thrusters"])
    force_ref = sum(max_thrust(t) for t in v["thrusters"])

    el, wi, cu, ew, od = (by_stamp(x) for x in (elevation, wind, current, env_wrench, odom))
    checked = 0
    for frame in range(len(got["sea"])):
        stamp = stamp_ns(got["sea"][frame].markers[0].header.stamp)
        if stamp not in el or stamp not in od:
            continue
        (sea,) = got["sea"][frame].markers
        assert (sea.header.frame_id, sea.ns, sea.type, sea.action) == ("world", "otter/sea", Marker.TRIANGLE_LIST, Marker.ADD)
        assert len(sea.points) == 6 * CELLS * CELLS and len(sea.colors) == len(sea.points)
        pts = np.array([xyz(p) for p in sea.points])
        centre = np.array([(pts[:, 0].min() + pts[:, 0].max()) / 2, (pts[:, 1].min() + pts[:, 1].max()) / 2])
        at_centre = pts[np.hypot(pts[:, 0] - centre[0], pts[:, 1] - centre[1]) < 1e-9]
        assert len(at_centre) == 6, "the centre vertex belongs to six triangles"
        e = el[stamp].point
        assert np.abs(at_centre[:, 2] - e.z).max() < 1e-9, (at_centre[0], e)
        # Both where the step's environment sample read the sea (the craft at the step's start).
        assert np.hypot(centre[0] - e.x, centre[1] - e.y) < 1e-9, (centre, e)
        # Lighter colours are higher water.
        order = np.argsort(pts[:, 2])
        reds = np.array([sea.colors[i].r for i in order])
        assert np.all(np.diff(reds) >= -1e-6) and reds[-1] > reds[0]

        loads = {(m.ns, m.id): m for m in got["loads"][frame].markers}
        assert {stamp_ns(m.header.stamp) for m in loads.values()} == {stamp}
        for i, t in enumerate(v["thrusters"]):
            a = loads[("otter/thrust", i)]
            assert a.header.frame_id == f"otter/thruster_{t['name']}" and a.type == Marker.ARROW
            want = 0.5 * length * t["thrust"]["k_ahead"] * SPEED ** 2 / thrust_ref
            tip = xyz(a.points[1]) - xyz(a.points[0])
            if stamp >= 1_000_000_000:  # the shaft has spun up (time constant 0.1 s)
                assert np.abs(tip - [want, 0, 0]).max() < 1e-3 * want, (tip, want)
        env = loads[("otter/wrench", 4)]
        assert env.header.frame_id == "otter/base_link"
        f = ew[stamp].wrench.force
        assert np.abs(xyz(env.points[1]) - xyz(f) * 0.5 * length / force_ref).max() < 1e-9
        assert loads[("otter/wrench_label", 4)].text.startswith("environment ")

        arrows = {m.ns: m for m in got["environment"][frame].markers}
        pos = od[stamp].pose.pose.position
        w = arrows["otter/wind"]
        assert w.header.frame_id == "world"
        assert np.abs(xyz(w.points[0]) - [pos.x, pos.y, 0.25 * length]).max() < 1e-9
        assert np.abs(xyz(w.points[1]) - xyz(w.points[0]) - xyz(wi[stamp].vector) * length / 10).max() < 1e-9
        c = arrows["otter/current"]
        assert np.abs(xyz(c.points[1]) - xyz(c.points[0]) - xyz(cu[stamp].vector) * length).max() < 1e-9

        (track,) = got["track"][frame].markers
        assert (track.ns, track.type, track.header.frame_id) == ("otter/track", Marker.LINE_STRIP, "world")
        assert np.abs(xyz(track.points[-1]) - [pos.x, pos.y, 0.0]).max() < 1e-9
        # A point for every marker tick so far (0.2 s apart from 0.2 s), frames skipped or not.
        assert len(track.points) == round(stamp / 200_000_000), (len(track.points), stamp)
        checked += 1
    assert checked >= 5, f"only {checked} marker frames had their tick's state topics"
    # The track grows frame by frame.
    lengths = [len(m.markers[0].points) for m in got["track"]]
    assert lengths == sorted(lengths) and lengths[-1] > lengths[0]


def test_two_vessels_markers_do_not_collide(sim, ros):
    """Two simulators on one domain (namespaces /otter and /otter2): their marker namespaces
    and frames differ but for the shared world frame, so one rviz2 display shows both."""
    a = sim(SCENARIO)
    sim(SCENARIO.replace("namespace: /otter,", "namespace: /otter2,"), domain=a.domain)
    peer = ros(a.domain, name="fleet_view")
    got = {ns: {t: peer.collector(MarkerArray, f"{ns}/markers/{t}", 10) for t in ("sea", "loads", "environment", "track")}
           for ns in ("/otter", "/otter2")}
    peer.spin_until(lambda: all(len(v) >= 2 for g in got.values() for v in g.values()), timeout=20.0,
                    what="markers of both vessels")
    seen = {}
    for ns, topics in got.items():
        markers = [m for msgs in topics.values() for arr in msgs for m in arr.markers]
        seen[ns] = ({(m.ns, m.id) for m in markers}, {m.header.frame_id for m in markers})
        prefix = ns.strip("/") + "/"
        assert all(m.ns.startswith(prefix) for m in markers), {m.ns for m in markers}
    (ids_a, frames_a), (ids_b, frames_b) = seen["/otter"], seen["/otter2"]
    assert not ids_a & ids_b
    assert frames_a & frames_b == {"world"}
    assert "otter2/base_link" in frames_b and "otter2/thruster_port" in frames_b
