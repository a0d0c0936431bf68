"""The command flood as a benchmark: the node in real time at 100 Hz (REMUS 100), a
cyclonedds peer alternating quiet phases and floods of mixed `cmd_wrench` (good, NaN,
+-Inf, beyond tau_max) at RATE commands/s, CYCLES times. Reports the median and range of
the 1 s windows' p99 tick jitter (/diagnostics) in each kind of phase, overruns, the rate
the node counted, and the CPU of the node and of the writer during the floods.

    tests/bench/run_flood.sh [RATE [PHASE_S [CYCLES [realtime_priority]]]]   # as root
"""

import json
import math
import os
import pathlib
import statistics
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "py"))

from cyclonedds._clayer import ddspy_write  # noqa: E402
from cyclonedds.core import Policy, Qos  # noqa: E402
from cyclonedds.util import duration  # noqa: E402

import ros_types as rt  # noqa: E402
from conftest import COLLECT_QOS, Peer, scenario_yaml, start_node  # noqa: E402

NS = "/otter"
KEEP_ALL = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepAll, Policy.Durability.Volatile)


def cpu_s(pid):
    f = open(f"/proc/{pid}/stat").read()
    f = f[f.rindex(")") + 2:].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")


def main():
    rate = float(sys.argv[1]) if len(sys.argv) > 1 else 50_000
    phase_s = float(sys.argv[2]) if len(sys.argv) > 2 else 5.0
    cycles = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    priority = sys.argv[4] if len(sys.argv) > 4 else None
    text = scenario_yaml(mode="realtime", rate_hz=100, namespace=NS, vessel="remus100",
                         ros_extra="command_timeout_s: 300.0")
    if priority:
        text = text.replace("simulation:\n", f"simulation:\n  realtime_priority: {priority}\n")
    node = start_node(text)
    p = node.peer
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench", rt.Wrench, qos=KEEP_ALL)
    Peer.wait_matched(diag)
    Peer.wait_matched(cmd)
    samples = [rt.Wrench(force=rt.Vector3(5.0, 0, 0)), rt.Wrench(force=rt.Vector3(math.nan, 0, 0)),
               rt.Wrench(torque=rt.Vector3(0, math.inf, 0)), rt.Wrench(force=rt.Vector3(0, -math.inf, 0)),
               rt.Wrench(force=rt.Vector3(1e6, 0, 0))]
    kinds = []
    for m in samples:  # serialised once, as DataWriter.write would
        b = m.serialize(use_version_2=cmd._use_version_2)
        kinds.append(b.ljust((len(b) + 3) & ~3, b"\0"))
    windows = {"quiet": [], "flood": []}
    cpu = {"node_s": 0.0, "writer_s": 0.0, "wall_s": 0.0}
    sent = 0

    def phase(kind, seconds):
        nonlocal sent
        while diag.take(N=1000):
            pass
        t0 = time.monotonic()
        c0 = (cpu_s(node.proc.pid), cpu_s(os.getpid()))
        first, n = True, 0
        while (elapsed := time.monotonic() - t0) < seconds:
            if kind == "flood":
                target = min(int(elapsed * rate) + 100, n + 100)  # no unbounded catch-up
                while n < target:
                    ddspy_write(cmd._ref, kinds[n % 5])
                    n += 1
            for d in diag.take(N=100):
                if not first:  # the first window began before the phase
                    windows[kind].append({kv.key: kv.value for kv in d.status[0].values})
                first = False
            time.sleep(max(0.0, n / rate - (time.monotonic() - t0)) if kind == "flood" else 0.02)
        if kind == "flood":
            cpu["node_s"] += cpu_s(node.proc.pid) - c0[0]
            cpu["writer_s"] += cpu_s(os.getpid()) - c0[1]
            cpu["wall_s"] += time.monotonic() - t0
            sent += n

    for _ in range(cycles):
        phase("quiet", phase_s)
        phase("flood", phase_s)
    node.stop()
    out = {"rate_asked": rate, "sent_per_s": round(sent / cpu["wall_s"]), "realtime_priority": priority}
    for kind, ws in windows.items():
        p99 = [float(w["tick_jitter_p99_us"]) for w in ws]
        out[kind] = {"windows": len(ws), "p99_median_us": round(statistics.median(p99), 1),
                     "p99_range_us": [round(min(p99)), round(max(p99))],
                     "max_us": round(max(float(w["tick_jitter_max_us"]) for w in ws))}
    counted = [int(w["commands_received"]) + int(w["commands_dropped"]) for w in windows["flood"]]
    per_window = sorted(b - a for a, b in zip(counted, counted[1:]) if b - a < 1.5 * rate)
    out["counted_per_s_median"] = statistics.median(per_window) if per_window else None
    out["overruns"] = int(windows["flood"][-1]["overruns"])
    out["cpu_during_flood_pct"] = {"node": round(100 * cpu["node_s"] / cpu["wall_s"]),
                                   "writer": round(100 * cpu["writer_s"] / cpu["wall_s"])}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
