"""Discovery stays on localhost unless asked: in a nested network namespace with a second
interface (a veth pair), the node sends nothing out of it by default, and does once
ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (which shows the measurement can see traffic)."""

import os
import subprocess

from conftest import scenario_yaml, sim_binary

SCRIPT = r"""
set -e
ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
ip link add veth0 type veth peer name veth1
sysctl -q -w net.ipv6.conf.veth0.disable_ipv6=1 net.ipv6.conf.veth1.disable_ipv6=1
ip addr add 10.9.9.9/24 dev veth0; ip link set veth0 up; ip link set veth1 up
tx() { ip -s link show "$1" | awk '/TX:/{getline; print $2}'; }
a=$(tx veth0); la=$(tx lo)
rc=0
timeout -s INT 4 "$@" >"$NODE_LOG" 2>&1 || rc=$?
b=$(tx veth0); lb=$(tx lo)
echo "$rc $a $b $la $lb"
"""
# timeout(1) exits with 124 when it had to end the command: the node ran the whole 4 s.
TIMED_OUT = 124


def _tx_packets(tmp_path, env_extra, ros_extra=""):
    """Packets the node sent out of veth0 in 4 s, after checking that it ran until the
    timeout ended it and that its DDS traffic was on loopback in the same run."""
    scenario = tmp_path / "s.yaml"
    scenario.write_text(scenario_yaml(mode="realtime", rate_hz=50, ros_extra=ros_extra))
    log = tmp_path / "node.log"
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env.update(env_extra, NODE_LOG=str(log))
    out = subprocess.run(["unshare", "-n", "bash", "-c", SCRIPT, "_", str(sim_binary()), "run", str(scenario)],
                         capture_output=True, text=True, env=env, timeout=30)
    assert out.returncode == 0, out.stderr
    rc, a, b, la, lb = map(int, out.stdout.split())
    assert rc == TIMED_OUT, f"the node exited by itself (status {rc}) before the timeout:\n{log.read_text()}"
    # In the fresh namespace nothing else talks: loopback carries the node's discovery and
    # its 50 Hz topics (some hundreds of packets in 4 s; a silent node sends none).
    assert lb - la > 100, f"{lb - la} packets on loopback: the node did not talk\n{log.read_text()}"
    print(f"{env_extra} {ros_extra!r}: {lb - la} packets on lo, {b - a} on veth0")
    return b - a


def test_nothing_leaves_loopback_by_default_and_subnet_opens_it(tmp_path):
    assert _tx_packets(tmp_path, {}) == 0
    assert _tx_packets(tmp_path, {"ROS_LOCALHOST_ONLY": "1"}) == 0
    assert _tx_packets(tmp_path, {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}) > 10
    # The scenario can open it too; the environment variable wins over the scenario.
    assert _tx_packets(tmp_path, {}, ros_extra="discovery_range: subnet") > 10
    assert _tx_packets(tmp_path, {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}, ros_extra="discovery_range: subnet") == 0
