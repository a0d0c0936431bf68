"""The examples' estimators (examples/sensor_estimation.py) against an independent rotation
library (scipy.spatial.transform), geodesy (geographiclib) and the closed-form behaviour of a
complementary filter."""

import math

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic
from scipy.spatial.transform import Rotation

import loop_support  # noqa: F401  (puts examples/ on the path)
import marine_frames
import sensor_estimation as se

RNG = np.random.default_rng(12)


def body_to_ned(phi, theta, psi):
    """R(Theta), zyx: scipy's intrinsic Z-Y-X."""
    return Rotation.from_euler("ZYX", [psi, theta, phi])


@pytest.mark.parametrize("declination_deg", [0.0, 3.9, -15.0])
def test_tilt_compensated_heading_recovers_the_heading_of_any_attitude(declination_deg):
    f_nt, inc, dec = 51600e-9, math.radians(74.6), math.radians(declination_deg)
    m_ned = f_nt * np.array([math.cos(inc) * math.cos(dec), math.cos(inc) * math.sin(dec), math.sin(inc)])
    for _ in range(200):
        phi, theta = RNG.uniform(-0.6, 0.6, 2)
        psi = RNG.uniform(-math.pi, math.pi)
        m_body = body_to_ned(phi, theta, psi).inv().apply(m_ned)
        got = se.tilt_compensated_heading(m_body, phi, theta, dec)
        assert abs(se.wrap_pi(got - psi)) < 1e-12, (phi, theta, psi, got)


def test_euler_yaw_rate_is_the_rate_of_the_attitude_yaw():
    for _ in range(100):
        phi, theta, psi = RNG.uniform(-0.5, 0.5), RNG.uniform(-0.5, 0.5), RNG.uniform(-3, 3)
        omega = RNG.uniform(-0.4, 0.4, 3)
        dt = 1e-6
        r0 = body_to_ned(phi, theta, psi)
        # Body rates: R_dot = R [omega]x, i.e. R(t + dt) = R exp([omega dt]x).
        r1 = r0 * Rotation.from_rotvec(omega * dt)
        psi1 = r1.as_euler("ZYX")[0]
        numeric = se.wrap_pi(psi1 - psi) / dt
        assert abs(se.euler_yaw_rate(phi, theta, omega[1], omega[2]) - numeric) < 1e-5


def test_lever_arm_depth_and_velocity_are_the_rotated_arm_and_omega_cross_r():
    for _ in range(50):
        phi, theta, psi = RNG.uniform(-0.5, 0.5, 3)
        r = RNG.uniform(-1, 1, 3)
        assert abs(se.lever_arm_depth(r, phi, theta) - body_to_ned(phi, theta, psi).apply(r)[2]) < 1e-12
        w = RNG.uniform(-1, 1, 3)
        assert np.allclose(se.lever_arm_velocity(w, r), np.cross(w, r), atol=1e-15)


def test_estimate_quaternions_read_back_as_the_angles_in_both_conventions():
    for _ in range(50):
        phi, theta, psi = RNG.uniform(-0.5, 0.5), RNG.uniform(-0.5, 0.5), RNG.uniform(-3, 3)
        q = se.quaternion_ned_frd(phi, theta, psi)
        assert np.allclose(Rotation.from_quat(q).as_matrix(), body_to_ned(phi, theta, psi).as_matrix(), atol=1e-12)
        ned = marine_frames.state6_from_ned_frd((0, 0, 0), q, (0, 0, 0), (0, 0, 0))
        enu = marine_frames.state6_from_enu_flu((0, 0, 0), se.quaternion_enu_flu(phi, theta, psi), (0, 0, 0), (0, 0, 0))
        for s in (ned, enu):
            assert abs(s.phi_rad - phi) < 1e-12 and abs(s.theta_rad - theta) < 1e-12
            assert abs(se.wrap_pi(s.horizontal.psi_rad - psi)) < 1e-12


def test_complementary_heading_tracks_a_turn_and_a_gyro_bias_costs_bias_times_tau():
    # A constant turn, exact compass at 10 Hz, gyro at 10 Hz with a bias b: a first-order
    # complementary filter settles at an error of b * tau (for h << tau), and with b = 0
    # it follows the turn exactly.
    tau, h, rate = 2.0, 0.1, math.radians(5.0)
    for bias, want in [(0.0, 0.0), (math.radians(0.5), math.radians(0.5) * tau)]:
        f = se.ComplementaryHeading(tau)
        for k in range(600):
            t = k * h
            f.rate(t, rate + bias)
            f.compass(t, se.wrap_pi(rate * t))
        t_end = 599 * h
        err = se.wrap_pi(f.at(t_end) - rate * t_end)
        # Discrete filter: error b h e^(-h/tau) / (1 - e^(-h/tau)) = b tau (1 - h/(2 tau) + ...).
        a = math.exp(-h / tau)
        exact = bias * h * a / (1.0 - a)
        assert abs(err - exact) < 1e-9, (bias, err, exact)
        assert abs(err - want) <= bias * h + 1e-12, (bias, err, want)
    # Extrapolation between samples with the last rate.
    assert abs(f.at(t_end + 0.05) - f.at(t_end) - (rate + bias) * 0.05) < 1e-12


def test_depth_from_pressure_removes_the_atmosphere_and_the_lever_arm():
    est = se.DepthImu(depth_sensor_lever_arm_m=(-0.3, 0.0, 0.05), water_density_kgpm3=1026.0, gravity_mps2=9.81)
    assert est.estimate() is None
    phi, theta, z_co = 0.05, math.radians(-20.0), 15.0
    z_sensor = z_co + body_to_ned(phi, theta, 0.3).apply([-0.3, 0.0, 0.05])[2]
    est.imu((0.0, 0.01, 0.0), phi, theta, 0.3)
    est.pressure(101_325.0 + 1026.0 * 9.81 * z_sensor)
    got = est.estimate()
    assert abs(got.down_m - z_co) < 1e-9 and got.q_radps == 0.01


def test_tick_gate_releases_what_was_stamped_before_the_previous_tick_less_latency_in_a_fixed_order():
    seen = []
    gate = se.TickGate(latency_s=0.1)
    # Arrival order shuffled; one instant carries two sensors (rank 0 before rank 1).
    for stamp_ms, rank in [(200, 1), (100, 0), (200, 0), (50, 1), (300, 0)]:
        gate.add(stamp_ms * 1_000_000, rank, lambda s=stamp_ms, r=rank: seen.append((s, r)))
    assert gate.release(250_000_000) == 0  # the first tick: no previous one
    assert gate.release(250_000_000) == 0  # offered again: the same tick
    assert gate.release(300_000_000) == 2  # stamped before 0.25 s - 0.1 s
    assert seen == [(50, 1), (100, 0)]
    assert gate.release(350_000_000) == 0  # before 0.3 s - 0.1 s: not 0.2 s itself
    assert gate.release(400_000_000) == 2
    assert seen[2:] == [(200, 0), (200, 1)] and gate.late == 0
    gate.add(240_000_000, 0, lambda: seen.append((240, 0)))  # came after the tick due to use it
    assert gate.late == 1
    assert gate.release(450_000_000) == 1 and seen[-1] == (240, 0)


@pytest.mark.parametrize("lat0, lon0", [(63.44, 10.40), (-33.86, 151.21), (0.5, 179.99), (85.0, 0.0)])
def test_small_distance_map_departs_from_the_geodesic_as_the_parallels_curve(lat0, lon0):
    # The simulator's plane is the azimuthal equidistant map (geodesics from the origin); the
    # radii-of-curvature map departs from it by about d^2 tan(lat0) / (2 R) (the parallel
    # curves away from the geodesic that starts along it), plus ellipsoidal terms of 1 mm/km^2.
    m = se.SmallDistanceMap(lat0, lon0)
    for azimuth_deg in range(0, 360, 15):
        for s_m in (100.0, 500.0, 2000.0):
            g = Geodesic.WGS84.Direct(lat0, lon0, azimuth_deg, s_m)
            n, e = m.north_east(g["lat2"], g["lon2"])
            want = (s_m * math.cos(math.radians(azimuth_deg)), s_m * math.sin(math.radians(azimuth_deg)))
            bound = 1.25 * (s_m**2 * abs(math.tan(math.radians(lat0))) / (2 * 6.371e6) + 1e-3 * (s_m / 1000.0) ** 2)
            assert math.hypot(n - want[0], e - want[1]) < bound, (azimuth_deg, s_m, n, e)


def test_body_to_ned_is_the_attitude_rotation():
    for _ in range(50):
        phi, theta, psi = RNG.uniform(-1, 1, 3)
        r = RNG.uniform(-1, 1, 3)
        assert np.allclose(se.body_to_ned(r, phi, theta, psi), body_to_ned(phi, theta, psi).apply(r), atol=1e-14)


def test_gnss_position_of_co_is_the_antenna_fix_less_its_lever_arm():
    lat0, lon0, arm = 63.44, 10.40, (-0.3, 0.1, -0.8)
    est = se.CompassGyroGnss(gnss_lever_arm_m=arm, origin=se.SmallDistanceMap(lat0, lon0))
    phi, theta, psi, north, east = 0.1, -0.05, math.radians(60.0), 30.0, -40.0  # the map: 0.4 mm off at 50 m
    antenna = np.array([north, east, 0.0]) + body_to_ned(phi, theta, psi).apply(arm)
    g = Geodesic.WGS84.Direct(lat0, lon0, math.degrees(math.atan2(antenna[1], antenna[0])), math.hypot(*antenna[:2]))
    f_nt, inc = 50000e-9, math.radians(60.0)
    m_body = body_to_ned(phi, theta, psi).inv().apply(f_nt * np.array([math.cos(inc), 0.0, math.sin(inc)]))
    est.imu(10.0, (0.0, 0.0, 0.0), phi, theta)
    est.magnetometer(10.0, m_body)
    est.gnss_velocity(10.0, 1.0, 0.5)
    est.gnss_fix(10.0, True, g["lat2"], g["lon2"])
    got = est.estimate(10.0)
    assert abs(got.psi_rad - psi) < 1e-12
    assert math.hypot(got.north_m - north, got.east_m - east) < 0.002, (got.north_m, got.east_m)
    # Between fixes the position moves on with the GNSS velocity.
    later = est.estimate(10.2)
    assert abs(later.north_m - got.north_m - 0.2) < 1e-12 and abs(later.east_m - got.east_m - 0.1) < 1e-12
    # An outage: beyond max_velocity_age_s (1 s) the speed is stale, and the position moves on
    # with the mean velocity: the two samples 10 s apart weighed 1 - e^-1 to the newer.
    assert got.speed_fresh and est.estimate(11.0).speed_fresh and not est.estimate(11.05).speed_fresh
    est.gnss_velocity(20.0, 2.0, -0.5)
    est.gnss_fix(20.0, True, g["lat2"], g["lon2"])
    w = 1.0 - math.exp(-1.0)
    mean = (1.0 + w * (2.0 - 1.0), 0.5 + w * (-0.5 - 0.5))
    base = est.estimate(20.0)
    out = est.estimate(25.0)
    assert not out.speed_fresh
    assert abs(out.north_m - base.north_m - 5.0 * mean[0]) < 1e-9 and abs(out.east_m - base.east_m - 5.0 * mean[1]) < 1e-9


def test_otter_speed_loop_holds_its_thrust_without_a_speed_measurement():
    from otter_autopilot.control_law import HeadingSpeedAutopilot

    law = HeadingSpeedAutopilot()
    law.set_setpoint(0.0, 1.5)
    for k in range(400):  # 20 s at 20 Hz, the craft slower than asked: the integral grows
        law.update(k * 0.05, 0.0, 0.0, 1.2)
    held = [law.update(20.0 + k * 0.05, 0.0, 0.0, None).tau_x_n for k in range(1, 200)]
    # Reference settled at 1.5 m/s: feed-forward plus the held integral, the same every tick.
    assert max(held) - min(held) < 1e-9
    m, s = law.model, law.speed
    assert abs(held[0] - (m.surge_damping_nspm * 1.5 - s.ki * law._int_u)) < 1e-9
    assert law._int_u < -1.0  # it had integrated the shortfall (and kept it)
    # A measured shortfall pushes harder again.
    again = law.update(30.0, 0.0, 0.0, 1.2).tau_x_n
    assert again > held[-1]
