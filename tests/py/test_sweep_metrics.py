"""`vessel-sim sweep` open loop: every metric of the summary table against the same metric
computed by numpy from the run's own CSV (every row), for a sweep over seeds and sea states
of the default scenario (Otter, waves, wind, current); the same sweep with `.npy` tables gives
the same summary and tables equal to the CSVs to the last bit. No DDS."""
import csv
import math
import subprocess

import numpy as np

from conftest import sim_binary

SWEEP = """
scenario: default
duration_s: 20
seeds: 2
axes:
  environment.waves.hs_m: [0.5, 2.0]
random:
  environment.wind.direction_from_deg: {uniform: [0, 90]}
metrics:
  max_dist: {max: "sqrt(N^2 + E^2)"}
  min_u: {min: u}
  mean_r: {mean: r}
  rms_heading_error_deg: {rms: "deg(wrap(psi - rad(30)))", from_s: 5}
  final_north: {final: N}
  max_abs_roll_deg: {max_abs: "deg(phi)"}
  mean_abs_heave: {mean_abs: w, from_s: 2, to_s: 12}
  energy_j: {integral_abs: "port_thrust*u + starboard_thrust*u"}
  settle_u: {settle: u, target: 0.0, band: 0.5}
  final_abs_wave: {final_abs: wave_elevation}
"""


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def expected(columns, data):
    """The metrics of SWEEP by numpy, from the columns of one run."""
    c = {name: data[:, i] for i, name in enumerate(columns)}
    t = c["t"]

    def window(v, lo=-np.inf, hi=np.inf):
        keep = (t >= lo) & (t <= hi)
        return v[keep], t[keep]

    heading, _ = window(np.degrees(wrap(c["psi"] - math.radians(30))), 5)
    heave, _ = window(np.abs(c["w"]), 2, 12)
    power = np.abs(c["port_thrust"] * c["u"] + c["starboard_thrust"] * c["u"])
    inside = np.abs(c["u"] - 0.0) <= 0.5
    if not inside[-1]:
        settle = math.nan
    else:
        outside = np.nonzero(~inside)[0]
        settle = t[outside[-1] + 1] if len(outside) else t[0]
    return {
        "max_dist": np.max(np.hypot(c["N"], c["E"])),
        "min_u": np.min(c["u"]),
        "mean_r": np.mean(c["r"]),
        "rms_heading_error_deg": np.sqrt(np.mean(heading ** 2)),
        "final_north": c["N"][-1],
        "max_abs_roll_deg": np.max(np.abs(np.degrees(c["phi"]))),
        "mean_abs_heave": np.mean(heave),
        "energy_j": np.trapezoid(power, t),
        "settle_u": settle,
        "final_abs_wave": abs(c["wave_elevation"][-1]),
    }


def test_summary_metrics_equal_numpys_over_each_runs_csv(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP)
    out = tmp_path / "out"
    subprocess.run([str(sim_binary()), "sweep", str(sweep), "--out", str(out), "--quiet"], check=True, timeout=300)
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["run"]) for r in rows] == [0, 1, 2, 3]
    assert [int(r["runs"]) for r in rows] == [4] * 4, "the sweep's run count in every row"
    assert [(r["environment.waves.hs_m"], r["seed"]) for r in rows] == [
        ("0.5", "1"), ("0.5", "2"), ("2.0", "1"), ("2.0", "2")]
    checked = 0
    for r in rows:
        assert r["status"] == "ok", r
        assert 0.0 <= float(r["environment.wind.direction_from_deg"]) < 90.0
        path = out / f"run-{int(r['run']):06d}.csv"
        columns = path.open().readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        assert data.shape[0] == 20 * 100 + 1   # every step at 100 Hz and t = 0
        for name, value in expected(columns, data).items():
            got = float(r[name])
            if math.isnan(value):
                assert math.isnan(got), (name, r)
            else:
                # Sums in another order (numpy's pairwise) differ in the last bits only.
                assert math.isclose(got, value, rel_tol=1e-9, abs_tol=1e-12), (name, got, value)
            checked += 1
    assert checked == 4 * 10
    # The sea states differ where they should: the higher sea rolls the craft more.
    roll = {(r["environment.waves.hs_m"], r["seed"]): float(r["max_abs_roll_deg"]) for r in rows}
    assert roll[("2.0", "1")] > roll[("0.5", "1")] and roll[("2.0", "2")] > roll[("0.5", "2")]

    # The same sweep writing .npy tables: the same summary, each table the CSV's to the bit.
    sweep_npy = tmp_path / "sweep_npy.yaml"
    sweep_npy.write_text(SWEEP + "format: npy\nevery: 7\n")
    out_npy = tmp_path / "out_npy"
    subprocess.run([str(sim_binary()), "sweep", str(sweep_npy), "--out", str(out_npy), "--quiet"], check=True,
                   timeout=300)
    assert (out_npy / "summary.csv").read_text() == (out / "summary.csv").read_text()
    for r in rows:
        path = out / f"run-{int(r['run']):06d}.csv"
        columns = path.open().readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        table = np.load(out_npy / f"run-{int(r['run']):06d}.npy")
        assert list(table.dtype.names) == columns
        # every 7th step, t = 0 and the last: 2001 rows -> 0, 7, ..., 1995, 2000.
        keep = sorted(set(range(0, data.shape[0], 7)) | {data.shape[0] - 1})
        assert table.shape == (len(keep),)
        for i, name in enumerate(columns):
            a, b = table[name], data[keep, i]
            same = (a.view(np.uint64) == b.view(np.uint64)) | (np.isnan(a) & np.isnan(b))
            assert same.all(), name
