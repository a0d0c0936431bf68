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
tx() { ip -s link show veth0 | awk '/TX:/{getline; print $2}'; }
a=$(tx)
timeout -s INT 4 "$@" >/dev/null 2>&1 || true
b=$(tx)
echo "$a $b"
"""


def _tx_packets(tmp_path, env_extra, ros_extra=""):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(scenario_yaml(mode="realtime", rate_hz=50, ros_extra=ros_extra))
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env.update(env_extra)
    out = subprocess.run(["unshare", "-n", "bash", "-c", SCRIPT, "_", str(sim_binary()), "run", str(scenario)],
                         capture_output=True, text=True, env=env, timeout=30)
    assert out.returncode == 0, out.stderr
    a, b = map(int, out.stdout.split())
    return b - a


def test_nothing_leaves_loopback_by_default_and_subnet_opens_it(tmp_path):
    assert _tx_packets(tmp_path, {}) == 0
    assert _tx_packets(tmp_path, {"ROS_LOCALHOST_ONLY": "1"}) == 0
    assert _tx_packets(tmp_path, {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}) > 10
    # The scenario can open it too; the environment variable wins over the scenario.
    assert _tx_packets(tmp_path, {}, ros_extra="discovery_range: subnet") > 10
    assert _tx_packets(tmp_path, {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}, ros_extra="discovery_range: subnet") == 0
