"""The command line where it starts the node (DDS: in the netns): `run --duration` over the
scenario's duration, `run default`; the exit summary's real-time factor over running time
with the paused time apart; no "ROS_DISTRO is not set" warning, the distribution being fixed
by the build; the rosbag2 metadata of a batch MCAP and of a `--record` MCAP naming that
distribution, read back with Foxglove's mcap reader.

The distribution the binary was built for is $VESSEL_SIM_DISTRO (jazzy unless set), as in
test_node_distro."""
import json
import os
import pathlib
import subprocess
import time

import pytest
from mcap.reader import make_reader
from ruamel.yaml import YAML

import ros_types as rt
from conftest import COLLECT_QOS, REPO, Peer, next_domain, scenario_yaml, sim_binary

DISTRO = os.environ.get("VESSEL_SIM_DISTRO", "jazzy")
OTHER = {"jazzy": "humble", "humble": "jazzy"}[DISTRO]


def summary_of(log):
    """The node's exit summary: the JSON line with "summary": "vessel-sim"."""
    for line in reversed(log.splitlines()):
        if line.startswith("{") and '"summary":"vessel-sim"' in line:
            return json.loads(line)
    raise AssertionError(f"no exit summary in:\n{log}")


def run_to_end(tmp_path, args, env=None, timeout=120):
    """`vessel-sim run ARGS` on a domain of its own, to its end (the duration); its log."""
    full = {k: v for k, v in os.environ.items() if k not in ("ROS_DISTRO", "RUST_LOG")}
    full["ROS_DOMAIN_ID"] = str(next_domain())
    full.update(env or {})
    p = subprocess.run([str(sim_binary()), "run", *args], capture_output=True, text=True,
                       env=full, cwd=tmp_path, timeout=timeout)
    assert p.returncode == 0, p.stderr
    return p.stderr


def test_run_duration_overrides_the_scenarios(tmp_path):
    f = tmp_path / "long.yaml"
    f.write_text(scenario_yaml(mode="as_fast_as_possible", rate_hz=100, duration_s=3600))
    s = summary_of(run_to_end(tmp_path, [str(f), "--duration", "0.5"]))
    assert s["mode"] == "as_fast_as_possible"
    assert s["ticks"] == 50 and s["sim_time_s"] == pytest.approx(0.5, abs=1e-9), s
    # `run default` is the embedded default scenario (as `batch default`), here 0.3 s of it.
    rate = YAML(typ="safe").load((REPO / "config/scenarios/default.yaml").read_text())["simulation"]["rate_hz"]
    t0 = time.monotonic()
    s = summary_of(run_to_end(tmp_path, ["default", "--duration", "0.3"]))
    assert s["ticks"] == round(0.3 * rate) and s["sim_time_s"] == pytest.approx(0.3, abs=1e-9), s
    assert time.monotonic() - t0 < 60


def test_exit_summary_real_time_factor_is_over_running_time(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    p = node.peer
    srv = "/otter/vessel_sim"
    pause = p.service_client(f"{srv}/pause", rt.SetBoolRequest, rt.SetBoolResponse)
    step = p.service_client(f"{srv}/step", rt.TriggerRequest, rt.TriggerResponse)
    clock = p.reader("/clock", rt.Clock, qos=COLLECT_QOS)
    Peer.wait_matched(clock)
    Peer.take_until(clock, timeout=10)
    time.sleep(1.0)
    assert p.call(pause, rt.SetBoolRequest(data=True)).message == "paused"
    t_paused = time.monotonic()
    time.sleep(2.5)
    assert p.call(step, rt.TriggerRequest()).success
    assert p.call(pause, rt.SetBoolRequest(data=False)).message == "running"
    paused_s = time.monotonic() - t_paused
    time.sleep(1.0)
    assert node.stop() == 0
    s = summary_of(node.log())
    # Real time while running: paced at 1, the 2.5 s paused (and its one step) apart.
    assert s["real_time_factor"] == pytest.approx(1.0, abs=0.05), s
    assert s["paused_wall_s"] == pytest.approx(paused_s, abs=0.3), (s, paused_s)
    assert s["paused_ticks"] == 1, s
    assert s["wall_s"] > s["paused_wall_s"] + 1.5, s
    # The keys the summary always had are all there.
    assert {"mode", "ticks", "sim_time_s", "wall_s", "overruns", "jitter_us", "publish_failures",
            "lockstep_timeouts", "watchdog_trips", "max_step_us", "max_publish_us"} <= set(s), s


def test_no_warning_that_ros_distro_is_unset_but_a_mismatch_is_reported(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(scenario_yaml(mode="as_fast_as_possible", rate_hz=50))
    log = run_to_end(tmp_path, [str(f), "--duration", "0.2"], env={"RUST_LOG": "info"})
    assert "ROS_DISTRO is not set" not in log, log
    summary_of(log)
    log = run_to_end(tmp_path, [str(f), "--duration", "0.2"], env={"RUST_LOG": "info", "ROS_DISTRO": OTHER})
    assert f"ROS_DISTRO='{OTHER}' but ros2-client was built for '{DISTRO}'" in log, log


def rosbag2_metadata(bag):
    with open(bag, "rb") as fh:
        (meta,) = [m for m in make_reader(fh).iter_metadata() if m.name == "rosbag2"]
    return meta.metadata, YAML(typ="safe").load(meta.metadata["serialized_metadata"])


def test_batch_and_recorded_mcap_name_the_ros_distribution(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(scenario_yaml(mode="as_fast_as_possible", rate_hz=50))
    batch = tmp_path / "batch.mcap"
    subprocess.run([str(sim_binary()), "batch", str(f), "--duration", "0.5", "--out", str(batch)],
                   check=True, timeout=120)
    recorded = tmp_path / "recorded.mcap"
    run_to_end(tmp_path, [str(f), "--duration", "0.5", "--record", str(recorded)])
    for bag in (batch, recorded):
        record, info = rosbag2_metadata(bag)
        # Jazzy's reader (ros2 bag info's "ROS Distro") takes serialized_metadata's
        # ros_distro, then the record's ROS_DISTRO, the key Humble and Iron write.
        assert info["ros_distro"] == DISTRO, (bag, info)
        assert record["ROS_DISTRO"] == DISTRO, (bag, record)
        assert info["relative_file_paths"] == [pathlib.Path(bag).name]
        assert info["message_count"] > 0
