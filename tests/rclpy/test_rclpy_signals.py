"""The example nodes end like good rclpy programs: Ctrl-C (SIGINT) and SIGTERM (what a
launcher or `kill` sends) stop them at once with exit code 0 and no traceback."""

import signal

import pytest

from conftest import next_domain

NODES = {
    "otter_autopilot/node.py": ("-r", "__ns:=/otter", "-p", "heading_deg:=60.0"),
    "supply_dp/node.py": ("-r", "__ns:=/supply", "-p", "north_m:=1.0"),
    "remus_autopilot/node.py": ("-r", "__ns:=/remus", "-p", "depth_m:=15.0"),
}


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("path", list(NODES))
def test_example_node_ends_cleanly_on_a_signal(ros, example, path, sig):
    domain = next_domain()
    peer = ros(domain, name="watcher")
    proc = example(path, *NODES[path], domain=domain)
    ns = NODES[path][1].split(":=")[1]
    # Up and spinning: its odometry subscription is in the graph.
    peer.spin_until(lambda: peer.node.count_subscribers(f"{ns}/odom") >= 1 or proc.proc.poll() is not None,
                    timeout=20.0, what=f"{path} subscribed to {ns}/odom")
    assert proc.proc.poll() is None, proc.log()
    rc = proc.stop(sig, timeout=10.0)
    log = proc.log()
    assert rc == 0, f"{path} on {sig.name}: exit code {rc}\n{log}"
    assert "Traceback" not in log and "Exception" not in log, f"{path} on {sig.name}:\n{log}"
