"""The banner `vessel-sim run` prints at start: it names the node's namespace, the ROS 2
distribution it speaks, its state and command topics, and a next command with ROS and
without; each is checked against what the node and the commands then do (the odom topic
named is the one a peer reads, the batch and plot commands run as printed)."""

import os
import re
import shlex
import subprocess
import sys

import ros_types as rt
from conftest import REPO, Peer, scenario_yaml, sim_binary, start_node

DISTRO = os.environ.get("VESSEL_SIM_DISTRO", "jazzy")


def test_start_banner_names_the_node_its_topics_and_the_next_commands(tmp_path):
    node = start_node(scenario_yaml(namespace="/boat"))
    try:
        log = node.log()
        assert f"vessel-sim: node /boat/vessel_sim (namespace /boat) starts, speaking ROS 2 {DISTRO.capitalize()}" in log, log
        assert "topics: state /boat/odom (nav_msgs/Odometry), /tf, /clock; commands /boat/cmd_wrench, /boat/thrusters/cmd" in log, log
        # The topic the banner tells a ROS user to echo is the node's odometry.
        odom = re.search(r"next, with ROS: +ros2 topic echo (\S+)", log).group(1)
        assert odom == "/boat/odom"
        reader = node.peer.reader(odom, rt.Odometry)
        Peer.wait_matched(reader)
        got = Peer.take_until(reader, count=2)
        assert len(got) >= 2 and got[-1].child_frame_id == "boat/base_link"
        # The rclpy example it names is there and takes the namespace.
        example = re.search(r"python3 (examples/\S+) --ros-args -r __ns:=/boat -p use_sim_time:=true", log)
        assert example and (REPO / example.group(1)).is_file(), log
        without = re.search(r"next, without ROS: (.*)", log).group(1)
    finally:
        node.stop()
    # The commands without ROS, as printed (the binary and tools/ found where they are).
    batch, plot = without.split(" && ")
    argv = shlex.split(batch)
    assert argv[:2] == ["vessel-sim", "batch"] and "--duration" in argv, batch
    r = subprocess.run([str(sim_binary()), *argv[1:]], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "run.csv").read_text().splitlines()[0]
    assert header.startswith("t,N,E,D,phi,theta,psi,u,v,w,p,q,r,port_speed"), header
    argv = shlex.split(plot)
    assert argv[:2] == ["python3", "tools/plot.py"], plot
    r = subprocess.run([sys.executable, str(REPO / "tools" / "plot.py"), *argv[2:]], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert list((tmp_path / "plots").glob("*.png")), r.stdout
