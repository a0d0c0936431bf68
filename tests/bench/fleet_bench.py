"""Fleet node benchmark (not a timed test): N Otters (otter_consistent with its IMU, GNSS and
compass) in the default scenario's sea, wind and current (100 frequencies x 5 directions),
one node at 100 Hz in real time publishing at 50 Hz, a cyclonedds peer reading every
craft's odometry; then N craft as fast as possible.

Reports per N: CPU share of one core (whole process, /proc) and per craft, RSS, tick jitter
p50/p99/max and overruns (the node's exit summary), and the real-time factor of
as_fast_as_possible. Markers are off (`ros.markers_rate_hz: 0`: rviz2's sea grid costs
about 0.5 % of a core per craft at 5 Hz).

Run inside a loopback-only network namespace:
    bash tests/netns.sh .venv/bin/python tests/bench/fleet_bench.py [DURATION_S [N ...]]
(default 60 s, N = 1 10; add 100 for the large fleet).
"""

import json
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "py"))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import ros_types as rt  # noqa: E402
from conftest import COLLECT_QOS, Peer, start_node  # noqa: E402
from node_bench import proc_cpu_s, proc_rss_mb, summary_of  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]


def fleet_scenario(n, mode="realtime", duration_s=None):
    """The default scenario's sea with n Otters 50 m apart on a line to the east."""
    default = (REPO / "config/scenarios/default.yaml").read_text()
    env = default[default.index("environment:"):]
    lines = ["simulation:", "  rate_hz: 100", f"  mode: {mode}", "  seed: 1"]
    if duration_s:
        lines.append(f"  duration_s: {duration_s}")
    lines += ["ros:", "  publish_rate_hz: 50", "  markers_rate_hz: 0",
              "origin: {lat_deg: 63.4400, lon_deg: 10.4000, height_m: 0.0}",
              "magnetic_field: {intensity_nt: 51600.0, declination_deg: 3.9, inclination_deg: 74.6}",
              "vessels:"]
    for i in range(n):
        lines += [f"  - name: v{i}", "    vessel: otter_consistent",
                  "    sensors: [{name: imu, rate_hz: 50}]",
                  f"    initial: {{eta: {{east_m: {50.0 * i}}}}}"]
    return "\n".join(lines) + "\n" + env


def realtime_run(n, duration_s):
    node = start_node(fleet_scenario(n))
    pid = node.proc.pid
    p = node.peer
    odoms = [p.reader(f"/v{i}/odom", rt.Odometry, qos=COLLECT_QOS) for i in range(n)]
    for r in odoms:
        Peer.wait_matched(r)
    time.sleep(1.0)
    cpu0, t0 = proc_cpu_s(pid), time.monotonic()
    received = 0
    while time.monotonic() < t0 + duration_s:
        for r in odoms:
            received += len(r.take(N=1000))
        time.sleep(0.05)
    cpu1, t1 = proc_cpu_s(pid), time.monotonic()
    rss, hwm = proc_rss_mb(pid)
    node.stop()
    s = summary_of(node)
    share = (cpu1 - cpu0) / (t1 - t0)
    return {
        "vessels": n,
        "duration_s": round(t1 - t0, 1),
        "cpu_share_of_one_core": round(share, 4),
        "cpu_per_vessel": round(share / n, 4),
        "tick_jitter_us": s["jitter_us"],
        "overruns": s["overruns"],
        "ticks": s["ticks"],
        "max_step_us": s["max_step_us"],
        "max_publish_us": s["max_publish_us"],
        "publish_failures": s["publish_failures"],
        "rss_mb": round(rss, 1),
        "rss_peak_mb": round(hwm, 1),
        "odom_received": received,
    }


def afap_run(n, sim_s):
    # No peer: the run may end before discovery would.
    node = start_node(fleet_scenario(n, mode="as_fast_as_possible", duration_s=sim_s), ready_topic=None)
    while node.proc.poll() is None:
        time.sleep(0.05)
    s = summary_of(node)
    return {"vessels": n, "sim_time_s": s["sim_time_s"], "wall_s": s["wall_s"],
            "real_time_factor": s["real_time_factor"]}


if __name__ == "__main__":
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0
    counts = [int(a) for a in sys.argv[2:]] or [1, 10]
    for n in counts:
        if n <= 20:
            print(json.dumps({"realtime_100hz": realtime_run(n, duration)}), flush=True)
    for n in counts:
        print(json.dumps({"as_fast_as_possible": afap_run(n, 60.0)}), flush=True)
