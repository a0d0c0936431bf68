"""`simulation.realtime_priority`: the node's tick thread runs under SCHED_FIFO at the priority
asked for (read back from the kernel, not from the node), and /diagnostics says so; where the
kernel refuses it (no CAP_SYS_NICE), /diagnostics says that and the node runs on; without the
setting it runs under the normal policy."""

import os
import pathlib
import subprocess
import sys

import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml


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


def _kernel_grants_fifo():
    """Whether this machine lets a process take SCHED_FIFO (root with CAP_SYS_NICE and an RT
    budget in its cgroup), asked of the kernel by a throwaway child process."""
    probe = "import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))"
    return subprocess.run([sys.executable, "-c", probe], capture_output=True).returncode == 0


def test_tick_thread_runs_at_the_realtime_priority_asked_for(sim):
    text = scenario_yaml(mode="realtime", rate_hz=50).replace("simulation:\n", "simulation:\n  realtime_priority: 20\n", 1)
    node = sim(text)
    tid = _tick_thread(node.proc.pid)
    others = [int(t.name) for t in pathlib.Path(f"/proc/{node.proc.pid}/task").iterdir() if int(t.name) != tid]
    if _kernel_grants_fifo():
        assert os.sched_getscheduler(tid) == os.SCHED_FIFO
        assert os.sched_getparam(tid).sched_priority == 20
        assert _diag_value(node.peer, "realtime_priority") == "SCHED_FIFO 20"
    else:
        # Refused: said so on /diagnostics, and the node runs on at the normal policy.
        assert os.sched_getscheduler(tid) == os.SCHED_OTHER
        assert _diag_value(node.peer, "realtime_priority").startswith("refused: ")
        assert node.alive()
    # The other threads (publisher, DDS, tokio) keep the normal policy either way.
    assert others and all(os.sched_getscheduler(t) == os.SCHED_OTHER for t in others)


def test_without_the_setting_the_tick_thread_is_not_realtime(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    assert os.sched_getscheduler(_tick_thread(node.proc.pid)) == os.SCHED_OTHER
    assert _diag_value(node.peer, "realtime_priority") == "off"
