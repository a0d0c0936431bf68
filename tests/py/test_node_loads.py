"""The environment's loads over DDS, by content and per stamp: the first-order wave heave
force follows the published wave elevation with the slope rho g A_wp (A_wp from the vessel
file's pontoons), `wrench/environment` is wind + waves + drift + current at every stamp, the
elevation point sits where the step's environment sample read it (the odometry position a
step before), and the supply vessel's drift pushes it the
way the waves travel."""

import math

import numpy as np

import ros_types as rt
import vessel_files
from conftest import COLLECT_QOS, Peer, scenario_yaml, stamp_ns

NS = "/otter"
LOADS = ("wind", "waves", "drift", "current", "environment")
# Tp 8 s: 100 m waves on a 2 m hull, the long-wave limit in which a Froude-Krylov heave
# force is rho g A_wp zeta (depth decay e^{-k d} and the pontoon length cost under 2 %).
OTTER_SEA = """wind: {speed_mps: 8.0, direction_from_deg: 45}
current: {speed_mps: 0.4, direction_to_deg: 90}
waves: {spectrum: jonswap, hs_m: 1.0, tp_s: 8.0, direction_from_deg: 30, n_frequencies: 100}"""
# Propellers at different speeds: the Otter moves and turns, so x, y and the heading change
# (the course-stable Otter turns about 0.4 rad in the 24 s at 70/55 rad/s: 80/40 turns it more).
OTTER_COMMANDS = "commands:\n  thruster_speed: {port: 80.0, starboard: 40.0}\n"


def _collect(sim, text, ns, seconds):
    node = sim(text)
    p = node.peer
    readers = {name: p.reader(f"{ns}/wrench/{name}", rt.WrenchStamped, qos=COLLECT_QOS) for name in LOADS}
    readers["elevation"] = p.reader(f"{ns}/environment/wave_elevation", rt.PointStamped, qos=COLLECT_QOS)
    readers["odom"] = p.reader(f"{ns}/odom", rt.Odometry, qos=COLLECT_QOS)
    for r in readers.values():
        Peer.wait_matched(r)
    got = Peer.collect(readers, seconds)
    by_stamp = {k: {stamp_ns(m.header.stamp): m for m in v} for k, v in got.items()}
    common = sorted(set.intersection(*(set(v) for v in by_stamp.values())))
    return by_stamp, common


def _six(w):
    f, t = w.wrench.force, w.wrench.torque
    return np.array([f.x, f.y, f.z, t.x, t.y, t.z])


def _check_environment_is_the_sum(by, stamps):
    worst = 0.0
    for s in stamps:
        total = sum(_six(by[name][s]) for name in ("wind", "waves", "drift", "current"))
        env = _six(by["environment"][s])
        scale = max(np.abs(total).max(), 1.0)
        worst = max(worst, np.abs(env - total).max() / scale)
    assert worst < 1e-12, f"environment != wind + waves + drift + current: {worst:.2e} of the largest component"
    return worst


def test_otter_wave_heave_force_follows_the_elevation_and_loads_add_up(sim):
    text = scenario_yaml(mode="faster_than_realtime", factor=4.0, rate_hz=50, vessel="otter_consistent",
                         environment=OTTER_SEA) + OTTER_COMMANDS
    by, stamps = _collect(sim, text, NS, 6.0)
    assert len(stamps) >= 800, f"{len(stamps)} stamps on every topic (24 s simulated expected)"

    # The elevation point is where the step ending at its stamp sampled the environment:
    # the odometry position (ENU) of the stamp before (every 50 Hz tick is published), and
    # it moved.
    step_ns = 20_000_000
    after = [s for s in stamps if s - step_ns in by["odom"]]
    assert len(after) >= 0.9 * len(stamps), f"{len(after)} of {len(stamps)} stamps follow a published one"
    xy = np.array([[by["odom"][s - step_ns].pose.pose.position.x, by["odom"][s - step_ns].pose.pose.position.y]
                   for s in after])
    pt = np.array([[by["elevation"][s].point.x, by["elevation"][s].point.y] for s in after])
    assert np.array_equal(pt, xy), f"elevation x, y off the odometry a step before by {np.abs(pt - xy).max()} m"
    assert np.hypot(*(xy[-1] - xy[0])) > 5.0, "the craft moved"

    # Heave: FLU z up, like the elevation. F_z = rho g A_wp zeta in the long-wave limit.
    v = vessel_files.load("otter_consistent")
    w = v["waves"]
    a_wp = sum(p["length_m"] * p["beam_m"] for p in w["pontoons"])
    rho_g_awp = w["rho_kg_m3"] * w["g_mps2"] * a_wp
    zeta = np.array([by["elevation"][s].point.z for s in stamps])
    fz = np.array([by["waves"][s].wrench.force.z for s in stamps])
    assert zeta.std() > 0.1, "a sea of Hs 1 m: std(zeta) ~ 0.25 m"
    corr = np.corrcoef(zeta, fz)[0, 1]
    slope = np.polyfit(zeta, fz, 1)[0]
    print(f"otter: {len(stamps)} stamps, heave force vs elevation: correlation {corr:.5f}, "
          f"slope {slope:.1f} N/m, rho g A_wp {rho_g_awp:.1f} N/m (A_wp {a_wp} m^2), ratio {slope / rho_g_awp:.4f}")
    assert corr > 0.99, corr
    assert abs(slope / rho_g_awp - 1.0) < 0.03, (slope, rho_g_awp)

    # Every load is there, and the environment is their sum (the Otter has no drift tables).
    for name in ("wind", "waves", "current"):
        mags = [np.abs(_six(by[name][s])).max() for s in stamps]
        assert min(mags[len(mags) // 2:]) > 0.1, f"wrench/{name} is zero"
    assert all(np.abs(_six(by["drift"][s])).max() == 0.0 for s in stamps), "Froude-Krylov only: no drift"
    worst = _check_environment_is_the_sum(by, stamps)
    print(f"otter: environment - sum of its parts: {worst:.1e} of the largest")
    # The wind from NE pushes toward SW; the current flows East: both show in their sign in
    # the world frame through the craft's heading.
    yaw = [2 * math.atan2(by["odom"][s].pose.pose.orientation.z, by["odom"][s].pose.pose.orientation.w) for s in stamps]
    print(f"otter: heading range {max(yaw) - min(yaw):.2f} rad")
    assert max(yaw) - min(yaw) > 0.5, "the craft turned: BODY loads seen from several headings"


def test_supply_drift_pushes_with_the_waves_and_loads_add_up(sim):
    # Head sea on the supply vessel (heading North, waves from North): mean drift astern.
    sea = """wind: {speed_mps: 10.0, direction_from_deg: 60}
current: {speed_mps: 0.5, direction_to_deg: 100}
waves: {spectrum: jonswap, hs_m: 3.0, tp_s: 9.0, direction_from_deg: 0, n_frequencies: 60}"""
    ns = "/supply"
    text = scenario_yaml(mode="faster_than_realtime", factor=10.0, rate_hz=20, vessel="supply", namespace=ns,
                         environment=sea)
    by, stamps = _collect(sim, text, ns, 6.0)
    assert len(stamps) >= 800, len(stamps)
    drift = np.array([_six(by["drift"][s]) for s in stamps])
    waves = np.array([_six(by["waves"][s]) for s in stamps])
    print(f"supply: {len(stamps)} stamps, mean drift surge {drift[:, 0].mean():.0f} N, "
          f"std first-order surge {waves[:, 0].std():.0f} N")
    assert np.abs(drift).max() > 1e3 and np.abs(waves).max() > 1e4, "drift and first-order loads are there"
    assert drift[:, 0].mean() < 0.0, "a head sea pushes the ship astern"
    for name in ("wind", "current"):
        assert min(np.abs(_six(by[name][s])).max() for s in stamps) > 1.0, f"wrench/{name} is zero"
    _check_environment_is_the_sum(by, stamps)
