"""`simulation.realtime_priority`: the node's tick thread runs under SCHED_FIFO at the priority
asked for (read back from the kernel, not from the node), and /diagnostics says so; where the
kernel refuses it (no CAP_SYS_NICE), /diagnostics says that and the node runs on; without the
setting it runs under the normal policy."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml, sim_binary, stamp_ns


def _tick_thread(pid):
    for task in pathlib.Path(f"/proc/{pid}/task").iterdir():
        if (task / "comm").read_text().strip() == "sim-loop":
            return int(task.name)
    raise AssertionError("no sim-loop thread")


def _diag_value(p, key):
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    Peer.wait_matched(diag)
    d = Peer.take_until(diag, count=1, timeout=5)[0]
    return {kv.key: kv.value for kv in d.status[0].values}[key]


# Run as root, a process has CAP_SYS_NICE, which SCHED_FIFO needs; setpriv drops it from the
# bounding and inheritable sets before exec, so the node runs without it.
NO_SYS_NICE = ["setpriv", "--inh-caps=-sys_nice", "--bounding-set=-sys_nice"]
PROBE = "import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))"


def _kernel_grants_fifo(prefix=()):
    """Whether a process started with `prefix` may take SCHED_FIFO (CAP_SYS_NICE and an RT
    budget in its cgroup), asked of the kernel by a throwaway child process."""
    return subprocess.run([*prefix, sys.executable, "-c", PROBE], capture_output=True).returncode == 0


def _priority_scenario():
    return scenario_yaml(mode="realtime", rate_hz=50).replace("simulation:\n", "simulation:\n  realtime_priority: 20\n", 1)


def _other_threads_normal(pid, tid):
    # The other threads (publisher, DDS, tokio) keep the normal policy either way.
    others = [int(t.name) for t in pathlib.Path(f"/proc/{pid}/task").iterdir() if int(t.name) != tid]
    assert others and all(os.sched_getscheduler(t) == os.SCHED_OTHER for t in others)


def test_tick_thread_runs_at_the_realtime_priority_asked_for(sim):
    if not _kernel_grants_fifo():
        pytest.skip("this kernel refuses SCHED_FIFO even to this process (no CAP_SYS_NICE or no RT budget): "
                    "the granted branch cannot run here; the refusal branch runs below")
    node = sim(_priority_scenario())
    tid = _tick_thread(node.proc.pid)
    assert os.sched_getscheduler(tid) == os.SCHED_FIFO
    assert os.sched_getparam(tid).sched_priority == 20
    assert _diag_value(node.peer, "realtime_priority") == "SCHED_FIFO 20"
    _other_threads_normal(node.proc.pid, tid)


def test_refused_realtime_priority_is_reported_and_the_node_runs_on(sim, tmp_path, monkeypatch):
    assert shutil.which("setpriv"), "setpriv (util-linux) is needed to drop CAP_SYS_NICE"
    assert not _kernel_grants_fifo(NO_SYS_NICE), "setpriv did not take SCHED_FIFO away"
    # The node exec'd through setpriv: the same pid, without CAP_SYS_NICE.
    wrapper = tmp_path / "vessel-sim-no-sys-nice"
    wrapper.write_text(f"#!/bin/sh\nexec {' '.join(NO_SYS_NICE)} {sim_binary()} \"$@\"\n")
    wrapper.chmod(0o755)
    monkeypatch.setenv("VESSEL_SIM_BIN", str(wrapper))
    node = sim(_priority_scenario())
    status = pathlib.Path(f"/proc/{node.proc.pid}/status").read_text()
    cap_bnd = int(next(line.split()[1] for line in status.splitlines() if line.startswith("CapBnd:")), 16)
    assert not cap_bnd & (1 << 23), "CAP_SYS_NICE (23) still in the node's bounding set"
    tid = _tick_thread(node.proc.pid)
    # Refused: said so on /diagnostics, and the node runs on at the normal policy.
    assert os.sched_getscheduler(tid) == os.SCHED_OTHER
    said = _diag_value(node.peer, "realtime_priority")
    assert said.startswith("refused: "), said
    odom = node.peer.reader("/otter/odom", rt.Odometry, qos=COLLECT_QOS)
    Peer.wait_matched(odom)
    ticks = Peer.take_until(odom, count=20, timeout=5)
    assert len({stamp_ns(o.header.stamp) for o in ticks}) == 20 and node.alive(), "it runs on"
    _other_threads_normal(node.proc.pid, tid)


def test_without_the_setting_the_tick_thread_is_not_realtime(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    assert os.sched_getscheduler(_tick_thread(node.proc.pid)) == os.SCHED_OTHER
    assert _diag_value(node.peer, "realtime_priority") == "off"
