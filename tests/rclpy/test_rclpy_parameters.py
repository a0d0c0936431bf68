"""The node's parameters through rclpy's own parameter client (rclpy.parameter_client:
list, get, types, describe, set, set atomically, as `ros2 param` uses them), and
/parameter_events as rclpy subscribes to it, against the running environment."""

import math

from geometry_msgs.msg import Vector3Stamped
from rcl_interfaces.msg import ParameterEvent, ParameterType
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import qos_profile_parameter_events
from rosgraph_msgs.msg import Clock

from conftest import stamp_ns

NS = "/otter"
NODE = f"{NS}/vessel_sim"
SCENARIO = """simulation: {rate_hz: 50, mode: faster_than_realtime, real_time_factor: 2.0, seed: 1}
ros: {namespace: /otter, publish_rate_hz: 50}
vessel: otter
environment:
  wind: {speed_mps: 5.0, direction_from_deg: 45}
  current: {speed_mps: 0.3, direction_to_deg: 90}
  waves: {spectrum: jonswap, hs_m: 0.5, tp_s: 4.0, direction_from_deg: 0}
"""


def wind_enu(speed, from_deg):
    # The air moves toward from + 180 deg: NED (N, E) = -V (cos, sin); ENU = (E, N).
    f = math.radians(from_deg)
    return -speed * math.sin(f), -speed * math.cos(f)


def test_parameters_through_the_rclpy_parameter_client(sim, ros):
    node = sim(SCENARIO)
    peer = ros(node.domain, name="param_user")
    client = AsyncParameterClient(peer.node, NODE)
    assert client.wait_for_services(timeout_sec=10.0), "the six parameter services"
    events = peer.collector(ParameterEvent, "/parameter_events", qos_profile_parameter_events)
    winds = peer.collector(Vector3Stamped, f"{NS}/environment/wind", 10)
    clocks = peer.collector(Clock, "/clock", 10)

    def done(future, what):
        peer.executor.spin_until_future_complete(future, timeout_sec=10.0)
        assert future.done(), f"{what}: no answer"
        return future.result()

    names = set(done(client.list_parameters(), "list").result.names)
    assert {"use_sim_time", "environment.wind.speed_mps", "environment.current.speed_mps",
            "environment.waves.hs_m", "environment.waves.tp_s", "environment.waves.spectrum"} <= names
    got = done(client.get_parameters(["environment.wind.speed_mps", "environment.waves.spectrum", "use_sim_time"]), "get")
    assert [v.type for v in got.values] == [ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_STRING,
                                            ParameterType.PARAMETER_BOOL]
    assert got.values[0].double_value == 5.0 and got.values[1].string_value == "jonswap"
    types = done(client.get_parameter_types(["environment.current.speed_mps", "environment.waves.spectrum", "nonexistent"]),
                 "types").types
    assert list(types) == [ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_STRING, ParameterType.PARAMETER_NOT_SET]
    desc = done(client.describe_parameters(["environment.wind.speed_mps", "use_sim_time"]), "describe").descriptors
    assert [d.name for d in desc] == ["environment.wind.speed_mps", "use_sim_time"]
    assert desc[0].type == ParameterType.PARAMETER_DOUBLE and desc[1].type == ParameterType.PARAMETER_BOOL
    assert all(d.description for d in desc)

    peer.spin_until(lambda: winds and clocks, what="environment/wind and /clock")
    w = winds[-1].vector
    ex, ey = wind_enu(5.0, 45.0)
    assert abs(w.x - ex) < 1e-9 and abs(w.y - ey) < 1e-9

    # A set (an integer where a double is declared, as `ros2 param set ... 270` sends it).
    events.clear()
    r = done(client.set_parameters([Parameter("environment.wind.speed_mps", value=8.0),
                                    Parameter("environment.wind.direction_from_deg", value=270)]), "set").results
    assert [x.successful for x in r] == [True, True], r
    ex, ey = wind_enu(8.0, 270.0)
    peer.spin_until(lambda: abs(winds[-1].vector.x - ex) < 1e-9 and abs(winds[-1].vector.y - ey) < 1e-9,
                    timeout=3.0, what="the west wind on environment/wind")
    peer.spin_until(lambda: any(e.node == NODE for e in events), timeout=3.0, what="/parameter_events")
    ev = next(e for e in events if e.node == NODE)
    changed = {x.name: x.value for x in ev.changed_parameters}
    assert changed["environment.wind.speed_mps"].double_value == 8.0
    # Stamped with the simulation clock (it started at 0 in this mode), not the wall clock.
    assert 0 < stamp_ns(ev.stamp) <= stamp_ns(clocks[-1].clock) + 1_000_000_000

    # Refused: a negative speed and a string, each with the key in the reason; nothing changes.
    r = done(client.set_parameters([Parameter("environment.wind.speed_mps", value=-3.0)]), "set").results[0]
    assert not r.successful and "speed_mps" in r.reason, r.reason
    r = done(client.set_parameters([Parameter("environment.waves.hs_m", value="high")]), "set").results[0]
    assert not r.successful and "hs_m" in r.reason, r.reason
    got = done(client.get_parameters(["environment.wind.speed_mps", "environment.waves.hs_m"]), "get").values
    assert got[0].double_value == 8.0 and got[1].double_value == 0.5

    # Atomically: all or nothing.
    r = done(client.set_parameters_atomically([Parameter("environment.wind.speed_mps", value=9.0),
                                               Parameter("environment.current.speed_mps", value=-1.0)]),
             "atomic").result
    assert not r.successful and "current.speed_mps" in r.reason, r
    assert done(client.get_parameters(["environment.wind.speed_mps"]), "get").values[0].double_value == 8.0
    # JONSWAP with Tp to ITTC with T1 is one change: Tp goes (a NOT_SET value), T1 comes.
    events.clear()
    r = done(client.set_parameters_atomically([Parameter("environment.waves.spectrum", value="ittc"),
                                               Parameter("environment.waves.t1_s", value=5.0),
                                               Parameter("environment.waves.tp_s")]), "atomic").result
    assert r.successful, r.reason
    names = set(done(client.list_parameters(), "list").result.names)
    assert "environment.waves.t1_s" in names and "environment.waves.tp_s" not in names
    peer.spin_until(lambda: any(e.node == NODE and e.deleted_parameters for e in events), timeout=3.0,
                    what="the deletion on /parameter_events")
    ev = next(e for e in events if e.node == NODE and e.deleted_parameters)
    assert [x.name for x in ev.deleted_parameters] == ["environment.waves.tp_s"]
    assert {x.name: x.value.double_value for x in ev.new_parameters} == {"environment.waves.t1_s": 5.0}
    assert {x.name: x.value.string_value for x in ev.changed_parameters} == {"environment.waves.spectrum": "ittc"}
