"""Batch output speed, measured in one run: the Otter turning in calm water
(config/scenarios/otter_turn_calm.yaml, 100 Hz RK4, its IMU, GNSS and compass sampled every
step) for a long simulated time, as steps/s of the whole `vessel-sim batch` process:
.npy every step, CSV every step, physics only (`--every` larger than the run: the first and
last rows), and the MCAP bag at the publish rate. The cases alternate, REPEATS times each,
so that load from other work falls on all of them alike; best and median are printed.

usage: python3 tests/bench/batch_bench.py [SIMULATED_S [REPEATS]]   (default 3600 s, 3)
"""
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
BIN = REPO / "target" / "release" / "vessel-sim"
SCENARIO = REPO / "config" / "scenarios" / "otter_turn_calm.yaml"
RATE_HZ = 100  # the scenario's simulation.rate_hz (one substep)


def run_once(out, extra):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([str(BIN), "batch", str(SCENARIO), "--duration", str(SIMULATED_S), "--out", str(out), *extra],
                   check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    size = out.stat().st_size
    out.unlink()
    return wall, cpu, size


if __name__ == "__main__":
    SIMULATED_S = float(sys.argv[1]) if len(sys.argv) > 1 else 3600.0
    REPEATS = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    steps = round(SIMULATED_S * RATE_HZ)
    subprocess.run(["cargo", "build", "--release", "--manifest-path", str(REPO / "Cargo.toml")], check=True)
    cases = [
        ("npy, every step", "run.npy", []),
        ("CSV, every step", "run.csv", []),
        ("physics only (--every > steps)", "run.csv", ["--every", str(10 * steps)]),
        ("MCAP, the node's topics (publish rate)", "run.mcap", []),
    ]
    results = {name: [] for name, _, _ in cases}
    with tempfile.TemporaryDirectory(prefix="batch-bench-", dir=os.environ.get("BENCH_DIR")) as d:
        for _ in range(REPEATS):
            for name, file, extra in cases:
                results[name].append(run_once(pathlib.Path(d) / file, extra))
    print(f"\nOtter calm turn, {SIMULATED_S:g} s simulated = {steps:,} steps at {RATE_HZ} Hz, "
          f"{REPEATS} runs each; load {os.getloadavg()[0]:.2f}")
    print(f"{'case':36} {'best steps/s':>13} {'median steps/s':>15} {'wall s (best)':>14} {'CPU s (best)':>13} {'file MB':>8}")
    for name, _, _ in cases:
        r = results[name]
        best = min(r)
        med = statistics.median(x[0] for x in r)
        print(f"{name:36} {steps / best[0]:13,.0f} {steps / med:15,.0f} {best[0]:14.3f} "
              f"{min(x[1] for x in r):13.3f} {best[2] / 1e6:8.1f}")
