"""Soak (a benchmark, not a timed test): SIM_HOURS of simulated time in as_fast_as_possible
with the full environment, every topic published at the loop rate and a cyclonedds
subscriber taking all of them. Reports the node's RSS over time (sampled every wall
second, against the simulated time then), its growth after the first simulated minute,
overruns, and the last /clock against the tick count of the node's exit summary.

    tests/bench/run_soak.sh 24            # 24 h simulated, as root (private network namespace)
    ... soak.py 1 --check                 # the short soak of tests/run_all.sh: asserts
                                          # RSS flat within 2 MB and /clock = ticks x step
    tests/bench/run_soak.sh 2 --reliable  # the subscriber with rclpy's default QoS
"""

import json
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "py"))

from cyclonedds.core import Policy, Qos  # noqa: E402

import ros_types as rt  # noqa: E402
from conftest import ROS_DEFAULT_QOS, Peer, scenario_yaml, stamp_ns, start_node  # noqa: E402
from node_bench import FULL_ENV, proc_rss_mb, summary_of  # noqa: E402

NS = "/otter"
RATE_HZ = 100
# rclcpp's SensorDataQoS: best effort, keep-last 5. `--reliable` subscribes with rclpy's
# default instead (reliable, keep-last 10: what a controller gets without choosing), which
# the node's writers wait for in as_fast_as_possible (lossless).
SENSOR_QOS = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(5))
TOPICS = {
    "/clock": rt.Clock, f"{NS}/odom": rt.Odometry, f"{NS}/pose": rt.PoseStamped,
    f"{NS}/twist": rt.TwistStamped, f"{NS}/accel": rt.AccelStamped,
    f"{NS}/environment/wind": rt.Vector3Stamped, f"{NS}/environment/current": rt.Vector3Stamped,
    f"{NS}/environment/wave_elevation": rt.PointStamped, "/tf": rt.TFMessage,
    "/diagnostics": rt.DiagnosticArray,
    **{f"{NS}/wrench/{w}": rt.WrenchStamped
       for w in ("wind", "waves", "drift", "current", "thrust", "environment")},
}


def soak(sim_hours, qos):
    duration_s = sim_hours * 3600.0
    text = scenario_yaml(mode="as_fast_as_possible", rate_hz=RATE_HZ, publish_rate_hz=RATE_HZ,
                         environment=FULL_ENV, duration_s=duration_s)
    node = start_node(text)
    p = node.peer
    readers = {name: p.reader(name, cls, qos=qos) for name, cls in TOPICS.items()}
    received = dict.fromkeys(TOPICS, 0)
    samples = []  # (wall s, simulated s, RSS MB)
    last_clock_ns = 0
    t0 = time.monotonic()
    next_sample = t0
    while node.alive():
        for name, r in readers.items():
            got = [m for m in r.take(N=1000) if isinstance(m, TOPICS[name])]
            received[name] += len(got)
            if name == "/clock" and got:
                last_clock_ns = max(last_clock_ns, max(stamp_ns(c.clock) for c in got))
        now = time.monotonic()
        if now >= next_sample:
            try:
                rss, _ = proc_rss_mb(node.proc.pid)
            except (FileNotFoundError, ProcessLookupError, KeyError):
                break
            samples.append((now - t0, last_clock_ns * 1e-9, rss))
            next_sample += 1.0
        time.sleep(0.002)
    node.proc.wait(30)
    # What the writers still had at exit (they outlive the loop while readers are matched).
    for name, r in readers.items():
        got = [m for m in r.take(N=10000) if isinstance(m, TOPICS[name])]
        received[name] += len(got)
        if name == "/clock" and got:
            last_clock_ns = max(last_clock_ns, max(stamp_ns(c.clock) for c in got))
    summary = summary_of(node)
    # After the first minute (wall), or the first tenth of a shorter run; with a reliable
    # subscriber at least 10 s: RustDDS's reliable writers keep every sample, acknowledged or
    # not, until their cache cleaning every 6 s, so RSS grows for the first 6 s to about 6 s
    # of samples written, and stays there.
    settle = min(60.0, 0.1 * (samples[-1][0] if samples else 0.0))
    if qos is ROS_DEFAULT_QOS:
        settle = max(settle, 10.0)
    after = [s for s in samples if s[0] >= settle]
    assert len(after) >= 3, f"{len(after)} RSS samples after {settle:.1f} s: run longer"
    base = after[0][2]
    result = {
        "sim_hours": sim_hours,
        "subscriber": "reliable, keep-last 10" if qos is ROS_DEFAULT_QOS else "best effort, keep-last 5",
        "wall_s": round(summary["wall_s"], 1),
        "real_time_factor": round(summary["real_time_factor"], 1),
        "ticks": summary["ticks"],
        "overruns": summary["overruns"],
        "publish_failures": summary["publish_failures"],
        "last_clock_s": last_clock_ns * 1e-9,
        "ticks_times_step_s": summary["ticks"] / RATE_HZ,
        "rss_first_mb": samples[0][2] if samples else None,
        "rss_after_settling_mb": base,
        "rss_max_after_first_minute_mb": max((s[2] for s in after), default=float("nan")),
        "rss_growth_after_first_minute_mb": round(max((s[2] for s in after), default=base) - base, 2),
        "rss_last_mb": samples[-1][2] if samples else None,
        "received": received,
        "rss_over_time": [(round(w, 1), round(s, 1), round(r, 2)) for w, s, r in samples[:: max(1, len(samples) // 30)]],
    }
    return node, result


def main():
    sim_hours = float(sys.argv[1]) if len(sys.argv) > 1 else 24.0
    check = "--check" in sys.argv
    node, r = soak(sim_hours, ROS_DEFAULT_QOS if "--reliable" in sys.argv else SENSOR_QOS)
    print(json.dumps(r, indent=1))
    if check:
        assert node.proc.returncode == 0, node.log()[-2000:]
        assert r["ticks"] == round(sim_hours * 3600 * RATE_HZ), r["ticks"]
        assert abs(r["last_clock_s"] - r["ticks_times_step_s"]) < 1e-6, (r["last_clock_s"], r["ticks"])
        assert r["rss_growth_after_first_minute_mb"] <= 2.0, r["rss_over_time"]
        assert all(n > 0 for n in r["received"].values()), r["received"]
        assert r["overruns"] == 0
        print(f"soak: {sim_hours} h simulated in {r['wall_s']} s, RSS {r['rss_after_settling_mb']:.1f} -> "
              f"{r['rss_last_mb']:.1f} MB (growth {r['rss_growth_after_first_minute_mb']} MB), "
              f"/clock {r['last_clock_s']:.2f} s = {r['ticks']} ticks: ok")


if __name__ == "__main__":
    main()
