"""Node benchmark (not a timed test): the node at 100 Hz real time with the full
environment for DURATION seconds (default 300), then as fast as possible.

Reports: tick jitter p50/p99/max and overruns (the node's own exit summary, every tick),
CPU share and RSS (/proc), command-to-state latency over DDS (a Cyclone peer sends
cmd_wrench with a unique force and waits for the tick that carries it on wrench/thrust,
published with odom in the same tick), and the real-time factor of as_fast_as_possible.

Run inside a loopback-only network namespace: tests/bench/run_node_bench.sh [DURATION_S].
"""

import json
import os
import pathlib
import statistics
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "py"))

import ros_types as rt  # noqa: E402
from conftest import COLLECT_QOS, Peer, scenario_yaml, start_node  # noqa: E402

NS = "/otter"
FULL_ENV = """wind: {speed_mps: 8.0, direction_from_deg: 30}
current: {speed_mps: 0.4, direction_to_deg: 120}
waves: {spectrum: jonswap, hs_m: 1.0, tp_s: 5.0, direction_from_deg: 20}"""
CLK_TCK = os.sysconf("SC_CLK_TCK")


def proc_cpu_s(pid):
    f = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / CLK_TCK


def proc_rss_mb(pid):
    st = {}
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        k, _, v = line.partition(":")
        st[k] = v.strip()
    return int(st["VmRSS"].split()[0]) / 1024, int(st["VmHWM"].split()[0]) / 1024


def summary_of(node):
    for line in reversed(node.log().splitlines()):
        if line.startswith('{"summary"'):
            return json.loads(line)
    raise RuntimeError("no summary line in the node's log")


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(p / 100 * (len(xs) - 1)))]


def realtime_run(duration_s, priority=None):
    text = scenario_yaml(mode="realtime", rate_hz=100, publish_rate_hz=100, environment=FULL_ENV)
    if priority:
        text = text.replace("simulation:\n", f"simulation:\n  realtime_priority: {priority}\n", 1)
    node = start_node(text)
    pid = node.proc.pid
    p = node.peer
    thrust = p.reader(f"{NS}/wrench/thrust", rt.WrenchStamped, qos=COLLECT_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    Peer.wait_matched(thrust)
    Peer.wait_matched(cmd)
    time.sleep(1.0)
    cpu0, t0 = proc_cpu_s(pid), time.monotonic()
    latencies_ms = []
    rss_max = 0.0
    i = 0
    end = t0 + duration_s
    while time.monotonic() < end:
        i += 1
        x = 10.0 + (i % 1000) * 0.001
        thrust.take(N=1000)
        sent = time.monotonic()
        cmd.write(rt.Wrench(force=rt.Vector3(x, 0, 0)))
        got = None
        while got is None and time.monotonic() - sent < 0.5:
            for m in thrust.take(N=100):
                if m.wrench.force.x == x:
                    got = time.monotonic()
            if got is None:
                time.sleep(0.0002)
        if got is not None:
            latencies_ms.append((got - sent) * 1e3)
        if i % 50 == 0:
            rss_max = max(rss_max, proc_rss_mb(pid)[0])
        time.sleep(0.1 - (time.monotonic() - sent) % 0.1)
    cpu1, t1 = proc_cpu_s(pid), time.monotonic()
    rss, hwm = proc_rss_mb(pid)
    node.stop()
    s = summary_of(node)
    return {
        "duration_s": round(t1 - t0, 1),
        "tick_jitter_us": s["jitter_us"],
        "overruns": s["overruns"],
        "max_step_us": s["max_step_us"],
        "max_publish_us": s["max_publish_us"],
        "ticks": s["ticks"],
        "cpu_share_of_one_core": round((cpu1 - cpu0) / (t1 - t0), 4),
        "rss_mb": round(rss, 1),
        "rss_peak_mb": round(hwm, 1),
        "latency_ms": {
            "n": len(latencies_ms),
            "p50": round(statistics.median(latencies_ms), 3),
            "p99": round(pct(latencies_ms, 99), 3),
            "max": round(max(latencies_ms), 3),
        },
        "commands_lost": i - len(latencies_ms),
    }


def afap_run(sim_s):
    node = start_node(scenario_yaml(mode="as_fast_as_possible", rate_hz=100, publish_rate_hz=100,
                                    environment=FULL_ENV, duration_s=sim_s))
    p = node.peer
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    Peer.wait_matched(odom)
    n = 0
    while node.proc.poll() is None:
        n += len(odom.take(N=1000))
        time.sleep(0.01)
    s = summary_of(node)
    return {"sim_time_s": s["sim_time_s"], "wall_s": s["wall_s"], "real_time_factor": s["real_time_factor"],
            "odom_received_by_peer": n, "publish_failures": s["publish_failures"]}


if __name__ == "__main__":
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 300.0
    priority = int(sys.argv[2]) if len(sys.argv) > 2 else None  # simulation.realtime_priority
    out = {"realtime_100hz": realtime_run(duration, priority), "as_fast_as_possible": afap_run(600.0)}
    print(json.dumps(out, indent=2))
