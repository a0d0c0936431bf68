"""The example nodes end like good rclpy programs: Ctrl-C (SIGINT) and SIGTERM (what a
launcher or `kill` sends) stop them at once with exit code 0 and no traceback."""

import signal

import pytest
from rclpy.parameter_client import AsyncParameterClient

from conftest import next_domain

# path: (node name, a parameter and its value, as passed on the command line)
NODES = {
    "otter_autopilot/node.py": ("/otter/otter_autopilot", "heading_deg", 60.0),
    "supply_dp/node.py": ("/supply/supply_dp", "north_m", 1.0),
    "remus_autopilot/node.py": ("/remus/remus_autopilot", "depth_m", 15.0),
}


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("path", list(NODES))
def test_example_node_ends_cleanly_on_a_signal(ros, example, path, sig):
    domain = next_domain()
    peer = ros(domain, name="watcher")
    name, param, value = NODES[path]
    ns = name.rsplit("/", 1)[0]
    proc = example(path, "-r", f"__ns:={ns}", "-p", f"{param}:={value}", domain=domain)
    # Spinning: it answers a parameter request (a signal between rclpy.init and the first wait
    # of rclpy.spin can be lost inside rclpy, which no node code can help).
    client = AsyncParameterClient(peer.node, name)
    assert client.wait_for_services(timeout_sec=20.0), proc.log()
    future = client.get_parameters([param])
    peer.executor.spin_until_future_complete(future, timeout_sec=10.0)
    assert future.result().values[0].double_value == value, proc.log()
    rc = proc.stop(sig, timeout=10.0)
    log = proc.log()
    assert rc == 0, f"{path} on {sig.name}: exit code {rc}\n{log}"
    assert "Traceback" not in log and "Exception" not in log, f"{path} on {sig.name}:\n{log}"
