"""Batch table formats: the .npy structured array that `vessel-sim batch` writes equals its
CSV to the last bit, as numpy and pandas read them (pandas' default parser and Python's
correctly rounded float() both), column names and order included; and the CSV's
every float is the shortest text that reads back to its bits. No DDS."""
import math
import struct
import subprocess

import numpy as np
import pandas as pd

from conftest import REPO, sim_binary


def run(tmp_path, scenario, duration_s, fmt, every=1, by_flag=False):
    out = tmp_path / (f"run_{fmt}.dat" if by_flag else f"run.{fmt}")
    cmd = [str(sim_binary()), "batch", scenario, "--duration", str(duration_s),
           "--out", str(out), "--every", str(every)]
    if by_flag:
        cmd += ["--format", fmt]
    subprocess.run(cmd, check=True, timeout=300)
    return out


def bits(x):
    return struct.unpack("<q", struct.pack("<d", x))[0]


def check_same(csv_path, npy_path):
    table = np.load(npy_path)
    text = csv_path.read_text().splitlines()
    header = text[0].split(",")
    # Names and order as the CSV header, every field float64.
    assert list(table.dtype.names) == header
    assert all(table.dtype[n] == np.dtype("<f8") for n in header)
    assert table.shape == (len(text) - 1,)
    # Python's float() is correctly rounded: the CSV text's exact value, bit for bit.
    nan_seen = 0
    for i, line in enumerate(text[1:]):
        cells = line.split(",")
        assert len(cells) == len(header)
        for name, cell in zip(header, cells):
            v = float(cell)
            w = float(table[name][i])
            if math.isnan(v):
                assert math.isnan(w), (i, name)
                nan_seen += 1
            else:
                assert bits(v) == bits(w), (i, name, cell, repr(w))
                # Shortest round trip: Python's repr has no more digits than the CSV.
                digits = lambda s: len(s.lstrip("-").replace(".", "").split("e")[0].strip("0"))
                assert digits(cell) <= digits(repr(v).removesuffix(".0")), (cell, repr(v))
    # pandas in one call each (its default parser is exact from pandas 3), to the last bit.
    from_csv = pd.read_csv(csv_path)
    from_npy = pd.DataFrame(np.load(npy_path))
    assert list(from_csv.columns) == list(from_npy.columns) == header
    a = from_csv.to_numpy(dtype=np.float64)
    b = from_npy.to_numpy(dtype=np.float64)
    assert a.shape == b.shape
    assert np.array_equal(a.view(np.int64)[~np.isnan(a)], b.view(np.int64)[~np.isnan(b)])
    assert np.array_equal(np.isnan(a), np.isnan(b))
    return table, nan_seen


def test_npy_equals_csv_to_the_last_bit_default_scenario(tmp_path):
    # Wind, waves, current and the Otter's sensors (their flags as 0.0 / 1.0).
    csv = run(tmp_path, "default", 20.0, "csv")
    npy = run(tmp_path, "default", 20.0, "npy")
    table, _ = check_same(csv, npy)
    assert table.shape == (2001,)
    assert np.all(np.diff(table["t"]) > 0)
    assert np.any(table["waves_X"] != 0.0) and np.any(table["wind_vel_N"] != 0.0)


def test_npy_equals_csv_with_fins_and_every_nth_step_by_flag(tmp_path):
    # REMUS 100: fins, DVL and pressure columns; --format instead of the extension; the
    # last step written although not a multiple of --every.
    scenario = str(REPO / "config/scenarios/remus100_transit.yaml")
    csv = run(tmp_path, scenario, 10.01, "csv", every=7, by_flag=True)
    npy = run(tmp_path, scenario, 10.01, "npy", every=7, by_flag=True)
    assert npy.read_bytes()[:6] == b"\x93NUMPY"
    assert csv.read_text().startswith("t,N,E,D,")
    table, _ = check_same(csv, npy)
    steps = round(10.01 * 100)
    assert table.shape == (1 + steps // 7 + (steps % 7 != 0),)
    assert any(n.endswith("_deflection") for n in table.dtype.names)
    assert math.isclose(table["t"][-1], 10.01, abs_tol=1e-9)


def test_unknown_format_is_refused_with_the_choices(tmp_path):
    r = subprocess.run([str(sim_binary()), "batch", "default", "--duration", "1", "--format", "parquet"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "--format" in r.stderr and "csv, npy, mcap" in r.stderr


def test_plot_tool_reads_the_npy_as_the_csv(tmp_path):
    import loop_support  # noqa: F401  (puts tools/ on sys.path)
    import plot

    csv = run(tmp_path, "default", 3.0, "csv")
    npy = run(tmp_path, "default", 3.0, "npy")
    a, b = plot.load(csv), plot.load(npy)
    assert list(a) == list(b)
    for name in a:
        assert np.array_equal(a[name], b[name], equal_nan=True), name
