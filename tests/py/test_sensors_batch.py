"""Sensor outputs of batch runs (CSV) against independent references: Allan deviations and
Gauss-Markov fits with allantools, the GNSS map against geographiclib's geodesic direct
problem, and a timeline outage. No DDS: the batch CSV is the record."""
import math
import subprocess

import allantools
import numpy as np
from geographiclib.geodesic import Geodesic
from scipy.optimize import curve_fit

from conftest import sim_binary

WGS84 = Geodesic.WGS84

# The catalogue Otter's IMU (Xsens MTi-630 figures in config/vessels/otter_consistent.yaml).
ACCEL_DENSITY = 5.884e-4   # m/s^2/sqrt(Hz)
GYRO_DENSITY = 1.2217e-4   # rad/s/sqrt(Hz)


def batch(tmp_path, text, duration_s, every=1, name="s"):
    scenario = tmp_path / f"{name}.yaml"
    scenario.write_text(text)
    out = tmp_path / f"{name}.csv"
    subprocess.run([str(sim_binary()), "batch", str(scenario), "--duration", str(duration_s),
                    "--out", str(out), "--every", str(every)], check=True, timeout=600)
    return np.genfromtxt(out, delimiter=",", names=True)


def log_adev_white_plus_gauss_markov(tau, density, sigma, tc):
    """log of the Allan deviation of white noise (density) plus a first-order Gauss-Markov
    process (sigma, correlation time tc): AVAR = N^2/tau + q tc^2/tau^2 (2x - 3 + 4e^-x - e^-2x)."""
    x = tau / tc
    avar = density ** 2 / tau + sigma ** 2 * tc ** 2 / tau ** 2 * (2 * x - 3 + 4 * np.exp(-x) - np.exp(-2 * x))
    return 0.5 * np.log(avar)


def fit_gauss_markov(series, rate_hz, guess):
    """(density, sigma, tc) fitted to allantools' overlapping Allan deviation from 1/rate to T/10."""
    taus = np.logspace(math.log10(1.0 / rate_hz), math.log10(len(series) / rate_hz / 10.0), 40)
    t, adev, err, _ = allantools.oadev(series, rate=rate_hz, data_type="freq", taus=taus)
    # Each point weighted by allantools' own error estimate (relative, in log space).
    p, _ = curve_fit(log_adev_white_plus_gauss_markov, t, np.log(adev), sigma=err / adev,
                     p0=[2 * g for g in guess], bounds=(0, np.inf))
    return p


STATIC = """simulation: {rate_hz: 10, seed: 7}
vessel: otter_consistent
sensors:
  - name: imu_gm            # a bias short-lived enough for 2 hours to resolve it
    type: imu
    rate_hz: 10
    accelerometer: {noise_density: 1.0e-4, bias_sigma: 2.0e-3, bias_correlation_s: 5.0}
    gyro: {noise_density: 1.0e-5, bias_sigma: 2.0e-4, bias_correlation_s: 5.0}
"""


def test_imu_allan_deviation_and_gauss_markov_bias_on_a_two_hour_static_record(tmp_path):
    d = batch(tmp_path, STATIC, 7200)
    # Static: the craft never moves (calm, at its equilibrium).
    for c in ("N", "E", "D", "u", "w", "p", "q", "r"):
        assert np.all(d[c] == 0.0), c
    one_sample_per_step = d["imu_stamp"] == d["t"]
    assert one_sample_per_step.all()
    for axis in ("fx", "fy", "fz"):
        _, adev, _, _ = allantools.oadev(d[f"imu_{axis}"], rate=10, data_type="freq", taus=[1.0])
        assert abs(adev[0] / ACCEL_DENSITY - 1) < 0.10, (axis, adev[0])
    for axis in ("wx", "wy", "wz"):
        _, adev, _, _ = allantools.oadev(d[f"imu_{axis}"], rate=10, data_type="freq", taus=[1.0])
        assert abs(adev[0] / GYRO_DENSITY - 1) < 0.10, (axis, adev[0])
    # Level at rest: the mean specific force is g up (fz = -g in the sensor's FRD axes).
    assert abs(d["imu_fz"].mean() + 9.81) < 1e-3
    for axis, sigma in (("fx", 2.0e-3), ("fz", 2.0e-3), ("wy", 2.0e-4), ("wz", 2.0e-4)):
        x = d[f"imu_gm_{axis}"] - (-9.81 if axis == "fz" else 0.0)
        density = 1.0e-4 if axis.startswith("f") else 1.0e-5
        _, s, tc = fit_gauss_markov(x, 10.0, (density, sigma, 5.0))
        assert abs(s / sigma - 1) < 0.15, (axis, s)
        assert abs(tc / 5.0 - 1) < 0.15, (axis, tc)


GNSS_NOISE = """simulation: {rate_hz: 10, seed: 3}
vessel: otter_consistent
origin: {lat_deg: 63.44, lon_deg: 10.40, height_m: 20.0}
sensors:
  - name: gnss_gm
    type: gnss
    rate_hz: 5
    position_m: [-0.3, 0.0, -0.8]
    horizontal: {white_sigma: 0.2, bias_sigma: 1.0, bias_correlation_s: 3.0}
    vertical: {white_sigma: 0.4, bias_sigma: 2.0, bias_correlation_s: 3.0}
"""


def test_gnss_noise_sigma_and_correlation_time(tmp_path):
    d = batch(tmp_path, GNSS_NOISE, 14400)
    # One row per fix (5 Hz from a 10 Hz record).
    fresh = np.concatenate([[True], np.diff(d["gnss_gm_stamp"]) > 0])
    lat, lon, h = d["gnss_gm_lat"][fresh], d["gnss_gm_lon"][fresh], d["gnss_gm_height"][fresh]
    north, east = np.empty(len(lat)), np.empty(len(lat))
    for i, (a, b) in enumerate(zip(lat, lon)):
        g = WGS84.Inverse(63.44, 10.40, a, b)
        north[i] = g["s12"] * math.cos(math.radians(g["azi1"]))
        east[i] = g["s12"] * math.sin(math.radians(g["azi1"]))
    north -= -0.3                      # the antenna's true place (the craft at rest at the origin)
    up = h - (20.0 + 0.8)
    for series, (white, sigma) in ((north, (0.2, 1.0)), (east, (0.2, 1.0)), (up, (0.4, 2.0))):
        # The autocovariance at lags >= 1 sample is the Gauss-Markov part alone (white noise
        # is uncorrelated): sigma^2 exp(-lag / tc); fitted over the first 3 s of lags.
        x = series - series.mean()
        lags = np.arange(1, 16)
        acov = np.array([np.mean(x[:-k] * x[k:]) for k in lags])
        slope, intercept = np.polyfit(lags / 5.0, np.log(acov), 1)
        s, tc = math.sqrt(math.exp(intercept)), -1.0 / slope
        assert abs(s / sigma - 1) < 0.10, s
        assert abs(tc / 3.0 - 1) < 0.10, tc
        total = math.sqrt(white ** 2 + sigma ** 2)
        assert abs(series.std() / total - 1) < 0.10, series.std()


def antenna_ned(d, r):
    """N, E, D of a lever arm r (BODY) from the CSV's eta, with R = Rz Ry Rx (zyx)."""
    out = np.empty((len(d), 3))
    for i, row in enumerate(d):
        cf, sf = math.cos(row["phi"]), math.sin(row["phi"])
        ct, st = math.cos(row["theta"]), math.sin(row["theta"])
        cp, sp = math.cos(row["psi"]), math.sin(row["psi"])
        rz = np.array([[cp, -sp, 0], [sp, cp, 0], [0, 0, 1]])
        ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
        rx = np.array([[1, 0, 0], [0, cf, -sf], [0, sf, cf]])
        out[i] = np.array([row["N"], row["E"], row["D"]]) + rz @ ry @ rx @ np.array(r)
    return out


TRACK = """simulation: {{rate_hz: 10}}
vessel: otter_consistent
origin: {{lat_deg: {lat}, lon_deg: {lon}, height_m: 12.5}}
initial: {{eta: {{yaw_deg: {yaw}}}, nu: {{u_mps: 2.8}}}}
commands: {{thruster_speed: {{port: 100, starboard: 100}}}}
sensors:
  - {{name: gnss_ideal, type: gnss, rate_hz: 10, position_m: [-0.3, 0.1, -0.8]}}
"""


def test_gnss_noiseless_track_matches_geodesic_direct_in_both_hemispheres_near_a_pole_and_the_antimeridian(tmp_path):
    # (origin, heading): north-east off Trondheim, south-west off Sydney, across the North
    # Pole from 1.1 km south of it, east across the antimeridian just south of the equator.
    cases = [(63.44, 10.40, 40), (-33.86, 151.21, 200), (89.99, 0.0, 10), (-0.5, 179.995, 70)]
    for k, (lat0, lon0, yaw) in enumerate(cases):
        d = batch(tmp_path, TRACK.format(lat=lat0, lon=lon0, yaw=yaw), 3700, every=10, name=f"track{k}")
        p = antenna_ned(d, [-0.3, 0.1, -0.8])
        s = np.hypot(p[:, 0], p[:, 1])
        assert s.max() > 10_000.0, s.max()
        worst = 0.0
        for i, row in enumerate(d):
            ref = WGS84.Direct(lat0, lon0, math.degrees(math.atan2(p[i, 1], p[i, 0])), s[i])
            err = WGS84.Inverse(ref["lat2"], ref["lon2"], row["gnss_ideal_lat"], row["gnss_ideal_lon"])["s12"]
            worst = max(worst, err)
            assert abs(row["gnss_ideal_height"] - (12.5 - p[i, 2])) < 1e-3
            assert -180.0 <= row["gnss_ideal_lon"] <= 180.0
            assert row["gnss_ideal_fix"] == 1
        assert worst < 1e-3, (lat0, lon0, worst)
        if lon0 > 179:
            assert (d["gnss_ideal_lon"] < 0).any(), "the track crosses the antimeridian"
        if lat0 > 89:
            assert d["gnss_ideal_lon"].max() - d["gnss_ideal_lon"].min() > 90, "the track passes the pole"


OUTAGE = """simulation: {rate_hz: 10}
vessel: otter_consistent
timeline:
  - at_s: 60
    sensor_faults: [{sensor: gnss, fault: outage, duration_s: 30}]
"""


def test_a_timeline_outage_shows_no_fix_for_exactly_its_duration(tmp_path):
    d = batch(tmp_path, OUTAGE, 120)
    during = (d["t"] >= 60 - 1e-9) & (d["t"] < 90 - 1e-9)
    assert during.sum() == 300
    assert np.all(d["gnss_fix"][during] == 0)
    assert np.all(d["gnss_fix"][~during] == 1)
    # No sample is taken during it: the stamp holds the last one before (5 Hz: 59.8 s).
    assert np.allclose(d["gnss_stamp"][during], 59.8)
    # The other sensors go on.
    assert np.all(d["imu_valid"][1:] == 1)


def test_check_lists_the_sensors_with_their_rates_and_topics(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("vessel: remus100\nsensors:\n  - {name: dvl, rate_hz: 2, topic: nav/dvl}\n")
    r = subprocess.run([str(sim_binary()), "check", str(scenario)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    line = next(l for l in r.stdout.splitlines() if l.strip().startswith("sensors:"))
    assert line.strip() == ("sensors: imu (imu, 10 Hz, sensors/imu), depth (pressure, 10 Hz, sensors/depth), "
                            "dvl (dvl, 2 Hz, nav/dvl), gnss (gnss, 5 Hz, sensors/gnss)")
