"""The environment as ROS 2 parameters: listed, read, changed while running (validated
like the file), announced on /parameter_events, and visible on the environment topics."""

import math

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml

NS = "/otter"
SRV = f"{NS}/vessel_sim"
ENV = """wind: {speed_mps: 5.0, direction_from_deg: 45}
current: {speed_mps: 0.3, direction_to_deg: 90}
waves: {spectrum: jonswap, hs_m: 0.5, tp_s: 4.0, direction_from_deg: 0}"""


def _double(x):
    return rt.ParameterValue(type=rt.PARAMETER_DOUBLE, double_value=x)


def _wind_enu(speed, from_deg):
    # The air moves toward from + 180 deg: NED (N, E) = -V (cos, sin); ENU = (E, N).
    f = math.radians(from_deg)
    return -speed * math.sin(f), -speed * math.cos(f)


def _published_after_reply(reader):
    """A sample published after the reply just received: the loop answers set_parameters
    between ticks, so the next tick's sample shows what the request did."""
    while reader.take(N=1000):
        pass
    return Peer.take_until(reader, count=2)[-1]


def test_environment_parameters_change_the_running_sea(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, environment=ENV))
    p = node.peer
    wind = p.reader(f"{NS}/environment/wind", rt.Vector3Stamped, qos=COLLECT_QOS)
    current = p.reader(f"{NS}/environment/current", rt.Vector3Stamped, qos=COLLECT_QOS)
    elevation = p.reader(f"{NS}/environment/wave_elevation", rt.PointStamped, qos=COLLECT_QOS)
    waves = p.reader(f"{NS}/wrench/waves", rt.WrenchStamped, qos=COLLECT_QOS)
    events = p.reader("/parameter_events", rt.ParameterEvent, qos=COLLECT_QOS)
    for r in (wind, current, elevation, waves, events):
        Peer.wait_matched(r)

    w = Peer.latest(wind).vector
    ex, ey = _wind_enu(5.0, 45.0)
    assert abs(w.x - ex) < 1e-9 and abs(w.y - ey) < 1e-9 and w.z == 0.0
    c = Peer.latest(current).vector
    assert abs(c.x - 0.3) < 1e-9 and abs(c.y) < 1e-9, "current toward East: ENU +x"
    got = Peer.collect({"e": elevation, "w": waves}, 1.0)
    zs = [m.point.z for m in got["e"]]
    assert max(zs) - min(zs) > 0.01, "the sea surface moves at the craft"
    # The Otter's Froude-Krylov pontoons load it in heave as the surface moves (content per
    # stamp: test_node_loads.py).
    fz = [m.wrench.force.z for m in got["w"]]
    assert max(fz) - min(fz) > 50.0, "wrench/waves follows the sea"

    ls = p.service_client(f"{SRV}/list_parameters", rt.ListParametersRequest, rt.ListParametersResponse)
    names = p.call(ls, rt.ListParametersRequest()).result.names
    assert {"use_sim_time", "environment.wind.speed_mps", "environment.current.speed_mps", "environment.waves.hs_m"} <= set(names)
    get = p.service_client(f"{SRV}/get_parameters", rt.GetParametersRequest, rt.GetParametersResponse)
    v = p.call(get, rt.GetParametersRequest(names=["environment.wind.speed_mps"])).values[0]
    assert v.type == rt.PARAMETER_DOUBLE and v.double_value == 5.0

    st = p.service_client(f"{SRV}/set_parameters", rt.SetParametersRequest, rt.SetParametersResponse)
    r = p.call(st, rt.SetParametersRequest(parameters=[
        rt.Parameter(name="environment.wind.speed_mps", value=_double(8.0)),
        rt.Parameter(name="environment.wind.direction_from_deg", value=rt.ParameterValue(type=rt.PARAMETER_INTEGER, integer_value=270)),
    ]))
    assert [x.successful for x in r.results] == [True, True], r
    w = _published_after_reply(wind).vector
    ex, ey = _wind_enu(8.0, 270.0)
    assert abs(w.x - ex) < 1e-9 and abs(w.y - ey) < 1e-9, "west wind blows toward East"
    ev = Peer.take_until(events, lambda e: e.node == SRV, timeout=3)[0]
    changed = {x.name: x.value for x in ev.changed_parameters}
    assert changed["environment.wind.speed_mps"].double_value == 8.0

    r = p.call(st, rt.SetParametersRequest(parameters=[rt.Parameter(name="environment.wind.speed_mps", value=_double(-3.0))]))
    assert not r.results[0].successful and "speed_mps" in r.results[0].reason, r.results[0].reason
    assert abs(_published_after_reply(wind).vector.x - ex) < 1e-9, "a rejected value changes nothing"
    v = p.call(get, rt.GetParametersRequest(names=["environment.wind.speed_mps"])).values[0]
    assert v.double_value == 8.0


def test_parameter_overrides_on_the_command_line(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, environment=ENV),
               ros_args=["-p", "environment.current.speed_mps:=0.7"])
    cur = node.peer.reader(f"{NS}/environment/current", rt.Vector3Stamped, qos=COLLECT_QOS)
    Peer.wait_matched(cur)
    assert abs(Peer.latest(cur).vector.x - 0.7) < 1e-9


def test_timeline_events_and_resets_show_in_the_parameters(sim):
    """One environment in force: a timeline event's change is what `ros2 param get` reads
    and is announced on /parameter_events; a value set through ROS survives an event in
    another section and a reset; a reset undoes the timeline's changes, announced too."""
    timeline = "timeline:\n  - at_s: 1.0\n    wind: {speed_mps: 12.0, direction_from_deg: 0}\n"
    node = sim(scenario_yaml(mode="paused", rate_hz=50, environment=ENV) + timeline)
    p = node.peer
    events = p.reader("/parameter_events", rt.ParameterEvent, qos=COLLECT_QOS)
    wind = p.reader(f"{NS}/environment/wind", rt.Vector3Stamped, qos=COLLECT_QOS)
    current = p.reader(f"{NS}/environment/current", rt.Vector3Stamped, qos=COLLECT_QOS)
    for r in (events, wind, current):
        Peer.wait_matched(r)
    get = p.service_client(f"{SRV}/get_parameters", rt.GetParametersRequest, rt.GetParametersResponse)
    st = p.service_client(f"{SRV}/set_parameters", rt.SetParametersRequest, rt.SetParametersResponse)
    pause = p.service_client(f"{SRV}/pause", rt.SetBoolRequest, rt.SetBoolResponse)
    reset = p.service_client(f"{SRV}/reset", rt.TriggerRequest, rt.TriggerResponse)
    step = p.service_client(f"{SRV}/step", rt.TriggerRequest, rt.TriggerResponse)

    def values(*names):
        got = p.call(get, rt.GetParametersRequest(names=list(names))).values
        return [v.double_value if v.type == rt.PARAMETER_DOUBLE else v.integer_value for v in got]

    def announced(name, timeout=5):
        ev = Peer.take_until(events, lambda e: e.node == SRV and any(x.name == name for x in e.changed_parameters),
                             timeout=timeout)[0]
        return ev, {x.name: x.value for x in ev.changed_parameters}

    r = p.call(st, rt.SetParametersRequest(parameters=[rt.Parameter(name="environment.current.speed_mps", value=_double(0.7))]))
    assert r.results[0].successful, r
    announced("environment.current.speed_mps")

    assert p.call(pause, rt.SetBoolRequest(data=False)).success
    ev, changed = announced("environment.wind.speed_mps")
    assert changed["environment.wind.speed_mps"].double_value == 12.0
    assert set(changed) == {"environment.wind.speed_mps", "environment.wind.direction_from_deg"}, changed
    # Stamped with the simulation clock (the paused start is t = 0): the first tick after 1 s.
    assert 1_000_000_000 <= ev.stamp.sec * 1_000_000_000 + ev.stamp.nanosec <= 1_040_000_000, ev.stamp
    assert values("environment.wind.speed_mps", "environment.current.speed_mps") == [12.0, 0.7]
    w = Peer.latest(wind).vector
    ex, ey = _wind_enu(12.0, 0.0)
    assert abs(w.x - ex) < 1e-9 and abs(w.y - ey) < 1e-9, "the north wind the parameters say"

    # Paused, so that the timeline does not bring its wind back before we look.
    assert p.call(pause, rt.SetBoolRequest(data=True)).success
    assert p.call(reset, rt.TriggerRequest()).success
    _, changed = announced("environment.wind.speed_mps")
    assert changed["environment.wind.speed_mps"].double_value == 5.0, "the timeline's change is undone"
    assert "environment.current.speed_mps" not in changed, "the value set through ROS is kept"
    assert values("environment.wind.speed_mps", "environment.current.speed_mps") == [5.0, 0.7]
    current.take(N=1000)
    assert p.call(step, rt.TriggerRequest()).success
    c = Peer.latest(current).vector
    assert abs(c.x - 0.7) < 1e-9 and abs(c.y) < 1e-9, "and simulated"


def test_set_parameters_atomically_is_all_or_nothing(sim):
    """`~/set_parameters_atomically`: a list with one bad value changes nothing and names
    it; a list valid only as a whole (jonswap with Tp to ITTC with T1: Tp removed by a
    NOT_SET value) goes through, announced as new, changed and deleted parameters."""
    node = sim(scenario_yaml(mode="realtime", rate_hz=50, environment=ENV))
    p = node.peer
    events = p.reader("/parameter_events", rt.ParameterEvent, qos=COLLECT_QOS)
    Peer.wait_matched(events)
    atomic = p.service_client(f"{SRV}/set_parameters_atomically", rt.SetParametersAtomicallyRequest,
                              rt.SetParametersAtomicallyResponse)
    get = p.service_client(f"{SRV}/get_parameters", rt.GetParametersRequest, rt.GetParametersResponse)
    ls = p.service_client(f"{SRV}/list_parameters", rt.ListParametersRequest, rt.ListParametersResponse)

    def param(name, value):
        return rt.Parameter(name=name, value=value)

    r = p.call(atomic, rt.SetParametersAtomicallyRequest(parameters=[
        param("environment.wind.speed_mps", _double(9.0)),
        param("environment.current.speed_mps", _double(-1.0)),
    ])).result
    assert not r.successful and "current.speed_mps" in r.reason, r
    v = p.call(get, rt.GetParametersRequest(names=["environment.wind.speed_mps"])).values[0]
    assert v.double_value == 5.0, "nothing changed"

    names = set(p.call(ls, rt.ListParametersRequest()).result.names)
    assert "environment.waves.tp_s" in names and "environment.waves.t1_s" not in names
    r = p.call(atomic, rt.SetParametersAtomicallyRequest(parameters=[
        param("environment.waves.spectrum", rt.ParameterValue(type=rt.PARAMETER_STRING, string_value="ittc")),
        param("environment.waves.t1_s", _double(5.0)),
        param("environment.waves.tp_s", rt.ParameterValue(type=rt.PARAMETER_NOT_SET)),
    ])).result
    assert r.successful, r.reason
    names = set(p.call(ls, rt.ListParametersRequest()).result.names)
    assert "environment.waves.t1_s" in names and "environment.waves.tp_s" not in names
    ev = Peer.take_until(events, lambda e: e.node == SRV and e.deleted_parameters, timeout=3)[0]
    assert [x.name for x in ev.deleted_parameters] == ["environment.waves.tp_s"]
    assert {x.name: x.value.double_value for x in ev.new_parameters} == {"environment.waves.t1_s": 5.0}
    assert {x.name: x.value.string_value for x in ev.changed_parameters} == {"environment.waves.spectrum": "ittc"}
