"""Two nodes in two namespaces side by side on one domain, one tf tree; and the
command line: remaps, parameters, refusal of bad files and arguments."""

import subprocess
import time

import ros_types as rt
from conftest import COLLECT_QOS, Peer, next_domain, scenario_yaml, sim_binary, start_node, stamp_ns


def test_two_vessels_in_two_namespaces(sim):
    domain = next_domain()
    peer = Peer(domain)
    text = scenario_yaml(mode="realtime", rate_hz=50, namespace="/ignored")
    a = sim(text, ros_args=["-r", "__ns:=/alpha"], domain=domain, peer=peer)
    b = sim(text, ros_args=["-r", "__ns:=/bravo", "-r", "__node:=sim_b"], domain=domain, peer=peer)
    assert a.alive() and b.alive()
    assert len(peer.wait_remote("pub", "rt/clock", 2)) == 2
    for ns in ("/alpha", "/bravo"):
        assert len(peer.wait_remote("pub", f"rt{ns}/odom", 1)) == 1
        assert len(peer.wait_remote("sub", f"rt{ns}/cmd_wrench", 1)) == 1
    assert len(peer.wait_remote("sub", "rq/bravo/sim_b/resetRequest", 1)) == 1
    oa = peer.reader("/alpha/odom", rt.Odometry, qos=COLLECT_QOS)
    ob = peer.reader("/bravo/odom", rt.Odometry, qos=COLLECT_QOS)
    tf = peer.reader("/tf", rt.TFMessage, qos=COLLECT_QOS)
    cmd = peer.writer("/alpha/cmd_wrench", rt.Wrench)
    for e in (oa, ob, tf, cmd):
        Peer.wait_matched(e)
    # alpha pushed at 20 Hz until it makes 0.3 m/s ahead.
    deadline = time.monotonic() + 10
    ma = None
    while ma is None or ma.twist.twist.linear.x <= 0.3:
        assert time.monotonic() < deadline, f"alpha is pushed: {ma and ma.twist.twist.linear}"
        cmd.write(rt.Wrench(force=rt.Vector3(80.0, 0, 0)))
        ma = (oa.take(N=1000) or [ma])[-1]
        time.sleep(0.05)
    mb = Peer.latest(ob)
    assert ma.child_frame_id == "alpha/base_link" and mb.child_frame_id == "bravo/base_link"
    # bravo only settles from its initial draft (a few cm/s of surge from the pitch coupling).
    assert abs(mb.twist.twist.linear.x) < 0.2 * ma.twist.twist.linear.x, "bravo is not pushed"
    children = {t.child_frame_id for m in Peer.collect({"t": tf}, 0.3)["t"] for t in m.transforms}
    assert children == {"alpha/base_link", "bravo/base_link"}


def test_remap_and_parameter_arguments(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50),
               ros_args=["-r", "cmd_wrench:=/controller/wrench", "-r", "odom:=/otter/state", "-p", "use_sim_time:=true"])
    p = node.peer
    assert len(p.wait_remote("sub", "rt/controller/wrench", 1)) == 1
    assert len(p.wait_remote("pub", "rt/otter/state", 1)) == 1
    assert p.remote("pub", "rt/otter/odom") == []
    get = p.service_client("/otter/vessel_sim/get_parameters", rt.GetParametersRequest, rt.GetParametersResponse)
    r = p.call(get, rt.GetParametersRequest(names=["use_sim_time", "nonexistent"]))
    assert [v.type for v in r.values] == [rt.PARAMETER_BOOL, rt.PARAMETER_NOT_SET]
    assert r.values[0].bool_value is True


def test_parameters_list_and_reject_bad_values(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    p = node.peer
    ls = p.service_client("/otter/vessel_sim/list_parameters", rt.ListParametersRequest, rt.ListParametersResponse)
    r = p.call(ls, rt.ListParametersRequest())
    assert "use_sim_time" in r.result.names
    st = p.service_client("/otter/vessel_sim/set_parameters", rt.SetParametersRequest, rt.SetParametersResponse)
    r = p.call(st, rt.SetParametersRequest(parameters=[
        rt.Parameter(name="use_sim_time", value=rt.ParameterValue(type=rt.PARAMETER_BOOL, bool_value=True)),
        rt.Parameter(name="no_such_thing", value=rt.ParameterValue(type=rt.PARAMETER_DOUBLE, double_value=1.0)),
        rt.Parameter(name="environment.no_such_section.x", value=rt.ParameterValue(type=rt.PARAMETER_DOUBLE, double_value=1.0)),
    ]))
    assert [x.successful for x in r.results] == [True, False, False]
    assert "unknown parameter" in r.results[1].reason
    # Validated like the scenario file: the reason names the key.
    assert "no_such_section" in r.results[2].reason
    get = p.service_client("/otter/vessel_sim/get_parameters", rt.GetParametersRequest, rt.GetParametersResponse)
    assert p.call(get, rt.GetParametersRequest(names=["use_sim_time"])).values[0].bool_value is True


def _run(args, timeout=20, env=None):
    return subprocess.run([str(sim_binary()), *args], capture_output=True, text=True, timeout=timeout, env=env)


def test_check_accepts_good_files_and_refuses_bad_ones_with_the_reason(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text(scenario_yaml())
    r = _run(["check", str(good)])
    assert r.returncode == 0 and "ok" in r.stdout and "/otter/vessel_sim" in r.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text(scenario_yaml().replace("publish_rate_hz: 100", "publish_rate_hz: 30"))
    r = _run(["check", str(bad)])
    assert r.returncode == 2 and "publish_rate_hz" in r.stderr
    typo = tmp_path / "typo.yaml"
    text = scenario_yaml().replace("  namespace: /otter", "  namespace: /otter\n  nmespace: /x")
    typo.write_text(text)
    line = text.splitlines().index("  nmespace: /x") + 1
    r = _run(["check", str(typo)])
    assert r.returncode == 2 and f"typo.yaml:{line}: ros.nmespace" in r.stderr, r.stderr
    r = _run(["check", str(good), "--ros-args", "-r", "__ns:=no_slash"])
    assert r.returncode == 2 and "__ns" in r.stderr
    r = _run(["run", str(good), "--ros-args", "--bogus"])
    assert r.returncode == 2 and "unknown argument" in r.stderr
    r = _run(["run", str(good), "--ros-args", "-p", "environment.nope:=3"], env={"ROS_DOMAIN_ID": str(next_domain())})
    assert r.returncode == 2 and "environment.nope" in r.stderr
    # A bad value is refused like the file's, by `check` too, before any DDS participant exists.
    r = _run(["check", str(good), "--ros-args", "-p", "environment.current.speed_mps:=-0.5"])
    assert r.returncode == 2 and "environment.current.speed_mps" in r.stderr, r.stderr


def test_default_scenario_runs_with_no_arguments():
    domain = next_domain()
    node = start_node(None, domain=domain)
    try:
        # The embedded default has no `ros:` section: the root namespace.
        odom = node.peer.reader("/odom", rt.Odometry)
        Peer.wait_matched(odom)
        got = Peer.take_until(odom, count=3)
        # Real time: the clock starts at the wall time of start-up.
        assert abs(stamp_ns(got[-1].header.stamp) * 1e-9 - time.time()) < 5.0
    finally:
        node.stop()


def test_every_shipped_scenario_passes_check():
    """Each scenario in the repo runs as a node too (ROS settings included), not only in batch."""
    from conftest import REPO

    files = sorted((REPO / "config" / "scenarios").glob("*.yaml")) + sorted((REPO / "examples" / "scenarios").glob("*.yaml"))
    assert len(files) >= 7
    for f in files:
        r = _run(["check", str(f)])
        assert r.returncode == 0 and r.stdout.strip().endswith("ok"), f"{f.name}: {r.stderr}"
