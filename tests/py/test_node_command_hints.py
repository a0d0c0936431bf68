"""Commands over ROS beyond the vessel's limits are saturated and counted, as before, and the
first of each kind is said once in the log with the likely unit mistake: a REMUS 100 rudder
commanded in degrees (10 on fins/rudder/cmd, whose limit is 15 deg = 0.26 rad) and its
propeller in rpm (1525 on thrusters/propeller/cmd, limit 159.7 rad/s)."""

import time

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml

NS = "/remus"


def test_degrees_and_rpm_over_ros_are_saturated_counted_and_named(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, vessel="remus100", namespace=NS))
    p = node.peer
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    rudder = p.writer(f"{NS}/fins/rudder/cmd", rt.Float64)
    prop = p.writer(f"{NS}/thrusters/propeller/cmd", rt.Float64)
    for e in (diag, rudder, prop):
        Peer.wait_matched(e)
    deadline = time.monotonic() + 15
    values = {}
    while time.monotonic() < deadline:
        rudder.write(rt.Float64(data=10.0))
        prop.write(rt.Float64(data=1525.0))
        for a in diag.take(N=100):
            values = {kv.key: kv.value for kv in a.status[0].values}
        if int(values.get("commands_saturated_fin_angle", 0)) >= 3 and \
                int(values.get("commands_saturated_thruster_speed", 0)) >= 3:
            break
        time.sleep(0.1)
    node.stop()
    assert int(values["commands_saturated_fin_angle"]) >= 3, values
    assert int(values["commands_saturated_thruster_speed"]) >= 3, values
    log = node.log()
    fin = [l for l in log.splitlines() if "fins/rudder: a ROS deflection command of 10 rad" in l]
    assert len(fin) == 1, log  # said once, though sent many times
    assert "beyond the fin's limit of 0.2618 rad" in fin[0], fin[0]
    assert "degrees given where radians are expected? (10 deg = 0.1745 rad; the limit is 15.0 deg)" in fin[0], fin[0]
    speed = [l for l in log.splitlines() if "thrusters/propeller: a ROS shaft-speed command of 1525 rad/s" in l]
    assert len(speed) == 1, log
    assert "rpm given where rad/s is expected? (1525 rpm = 159.7 rad/s" in speed[0], speed[0]
