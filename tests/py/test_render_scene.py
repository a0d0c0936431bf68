"""tools/render_scene.py renders one frame of the scene to PNG, from the live node over DDS and
from a bag recorded with tools/record.py: every marker of the frame is drawn (the 24 x 24 sea
grid's triangles, 2 thrust + 5 load + wind + current arrows, 5 labels, the URDF's visuals: the
Otter's 2 pontoons, 2 propellers, 3 sensors) and the picture shows the sea's blues and the
hull's orange; from a bag, the tick nearest --at is the one drawn."""

import os
import pathlib
import re
import subprocess
import sys

from matplotlib.image import imread
from rosbags.highlevel import AnyReader

from conftest import scenario_yaml

REPO = pathlib.Path(__file__).resolve().parents[2]
TOOL = REPO / "tools" / "render_scene.py"
ENV = """ramp_s: 2.0
wind: {speed_mps: 8.0, direction_from_deg: 45}
current: {speed_mps: 0.4, direction_to_deg: 90}
waves: {spectrum: jonswap, hs_m: 1.5, tp_s: 6.0, direction_from_deg: 30}"""
EXPECTED = {"sea_triangles": 24 * 24 * 2, "arrows": 9, "labels": 5, "urdf_visuals": 7}


def scenario():
    text = scenario_yaml(vessel="otter_consistent", factor=3.0, publish_rate_hz=50, environment=ENV)
    return text + "commands:\n  thruster_speed: {port: 100.0, starboard: 60.0}\n"


def run(args, domain):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    p = subprocess.run([sys.executable, str(TOOL), *args], env=env, capture_output=True, text=True, timeout=90)
    assert p.returncode == 0, p.stderr
    m = re.search(r"t = ([0-9.]+) s, (.*)$", p.stdout.strip())
    assert m, p.stdout
    counts = {k: int(v) for k, v in (kv.rsplit(" ", 1) for kv in m.group(2).split(", "))}
    return float(m.group(1)), counts


def check_picture(path):
    img = imread(path)
    assert img.shape[:2] == (680, 1500), img.shape
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    sea = (b > r + 0.15) & (b > 0.45)
    hull = (r > 0.7) & (g > 0.3) & (g < 0.6) & (b < 0.3)
    assert sea.mean() > 0.2, f"sea pixels {sea.mean():.3f}"
    assert hull.sum() > 200, f"hull pixels {hull.sum()}"


def test_render_live_and_from_bag(sim, tmp_path):
    node = sim(scenario())
    t_live, counts = run(["--live", "--namespace", "/otter", "--out", str(tmp_path / "live.png")], node.domain)
    for k, v in EXPECTED.items():
        assert counts[k] == v, (k, counts)
    assert counts["track_points"] >= 1
    check_picture(tmp_path / "live.png")

    bag = tmp_path / "bag"
    rec = subprocess.run([sys.executable, str(REPO / "tools" / "record.py"), str(bag), "-a", "--duration", "4"],
                         env=dict(os.environ, ROS_DOMAIN_ID=str(node.domain)), capture_output=True, text=True,
                         timeout=60)
    assert rec.returncode == 0, rec.stderr
    node.stop()
    t_bag, counts = run(["--bag", str(bag), "--namespace", "/otter", "--out", str(tmp_path / "bag.png")], node.domain)
    for k, v in EXPECTED.items():
        assert counts[k] == v, (k, counts)
    assert t_bag > t_live
    # The tick nearest --at among the frames the bag holds (read here with rosbags).
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic == "/otter/markers/sea"]
        sea = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(connections=conns)]
    stamps = [m.markers[0].header.stamp.sec + m.markers[0].header.stamp.nanosec * 1e-9 for m in sea]
    assert abs(max(stamps) - t_bag) < 1e-6
    at = (min(stamps) + max(stamps)) / 2 + 0.03
    t_at, _ = run(["--bag", str(bag), "--namespace", "/otter", "--at", f"{at:.3f}", "--out", str(tmp_path / "at.png")],
                  node.domain)
    assert abs(abs(t_at - at) - min(abs(s - at) for s in stamps)) < 1e-3, (at, t_at, stamps)
    check_picture(tmp_path / "bag.png")
