"""The example control laws against analytic expectations, on plants built from Fossen's
reference data (the laws' own defaults are not used as the plant)."""

import json
import math

import numpy as np
import pytest

from loop_support import reference_dir, rk4
from otter_autopilot.control_law import (
    AutopilotTuning,
    HeadingSpeedAutopilot,
    OtterModel,
    allocate,
    heading_gains,
    speed_gains,
)
from supply_dp.control_law import DpController, DpTuning, SupplyModel, pid_gains
import marine_frames


@pytest.fixture(scope="module")
def otter_ref():
    return json.loads((reference_dir() / "fossen/otter_matrices_pvs.json").read_text())


@pytest.fixture(scope="module")
def supply_ref():
    return json.loads((reference_dir() / "fossen/supply_main_mss.json").read_text())


# ---------- frames ----------

def test_enu_flu_to_ned_frd_heading_and_rates():
    # Heading 30 deg (NED, from North clockwise) is ENU yaw 60 deg (from East anticlockwise).
    yaw_enu = math.radians(60.0)
    q = (0.0, 0.0, math.sin(yaw_enu / 2), math.cos(yaw_enu / 2))
    s = marine_frames.state_from_enu_flu((3.0, 7.0, -0.1), q, (1.2, 0.3, 0.0), (0.0, 0.0, 0.05))
    assert s.north_m == 7.0 and s.east_m == 3.0
    assert s.psi_rad == pytest.approx(math.radians(30.0), abs=1e-12)
    assert (s.u_mps, s.v_mps, s.r_radps) == (1.2, -0.3, -0.05)
    assert marine_frames.frd_to_flu((1, 2, 3), (4, 5, 6)) == ((1, -2, -3), (4, -5, -6))


# ---------- Otter autopilot ----------

def _thrust(n, m: OtterModel):
    return (m.k_ahead if n >= 0 else m.k_astern) * n * abs(n)


@pytest.mark.parametrize("x_n,n_nm", [(0.0, 0.0), (150.0, 10.0), (50.0, -30.0), (-40.0, 5.0), (200.0, 0.0)])
def test_allocation_reproduces_force_and_moment(x_n, n_nm, otter_ref):
    m = OtterModel()
    a = allocate(x_n, n_nm, m)
    assert not a.saturated
    f = [_thrust(n, m) for n in a.shaft_speed_radps]
    # The moment of a thruster at y on a forward force f is -y f (r x d): PVS's B_prop row 2.
    y = (otter_ref["params"]["l1"], otter_ref["params"]["l2"])
    assert f[0] + f[1] == pytest.approx(x_n, abs=1e-9)
    assert -(y[0] * f[0] + y[1] * f[1]) == pytest.approx(n_nm, abs=1e-9)


def test_allocation_saturates_with_yaw_priority(otter_ref):
    m = OtterModel()
    a = allocate(400.0, 30.0, m)  # surge beyond two propellers' thrust
    assert a.saturated
    assert all(m.n_min_radps <= n <= m.n_max_radps for n in a.shaft_speed_radps)
    f = [_thrust(n, m) for n in a.shaft_speed_radps]
    assert m.thruster_arm_m * (f[0] - f[1]) == pytest.approx(30.0, rel=1e-9)  # moment kept
    assert max(f) == pytest.approx(m.thrust_max_n, rel=1e-9)
    b = allocate(0.0, 1e4, m)  # moment beyond reach: full differential, right sign
    f = [_thrust(n, m) for n in b.shaft_speed_radps]
    assert f == pytest.approx([m.thrust_max_n, m.thrust_min_n], rel=1e-9)
    assert otter_ref["params"]["n_max_rad_s"] == pytest.approx(m.n_max_radps, rel=1e-4)


def test_heading_and_speed_gains_place_the_poles():
    m, t = OtterModel(), AutopilotTuning()
    g = heading_gains(m, t)
    roots = np.sort(np.roots([m.yaw_inertia_kgm2, m.yaw_damping_nms + g.kd, g.kp, g.ki]).real)
    w = t.heading_bandwidth_radps
    assert roots == pytest.approx([-w, -w, -w / 10], rel=1e-4)
    s = speed_gains(m, t)
    roots = np.roots([m.surge_mass_kg, m.surge_damping_nspm + s.kp, s.ki])
    assert roots.real == pytest.approx([-t.speed_bandwidth_radps] * 2, rel=1e-4)


def _otter_plant(ref, disturbance_n_nm):
    """Decoupled surge and first-order Nomoto yaw with PVS's M and linear D; the propellers
    act instantly (their 0.1 s shaft lag is well inside the 1 rad/s loop)."""
    m_u, d_u = ref["M"][0][0], ref["D_linear"][0][0]
    m_r, d_r = ref["M"][5][5], ref["D_linear"][5][5]

    def f(x, tau):
        psi, r, u = x
        return np.array([r, (tau[1] + disturbance_n_nm - d_r * r) / m_r, (tau[0] - d_u * u) / m_u])

    return f


def _run_otter(ref, law, psi_d, u_d, duration_s, disturbance_n_nm, dt=0.02):
    plant = _otter_plant(ref, disturbance_n_nm)
    law.set_setpoint(psi_d, u_d)
    x = np.zeros(3)
    log = []
    for k in range(int(duration_s / dt)):
        out = law.update(k * dt, x[0], x[1], x[2])
        f = [_thrust(n, law.model) for n in out.shaft_speed_radps]
        tau = (f[0] + f[1], law.model.thruster_arm_m * (f[0] - f[1]))
        x = rk4(lambda s: plant(s, tau), x, dt)
        log.append((k * dt, marine_frames.wrap_pi(x[0] - psi_d), x[1], x[2]))
    return np.array(log)


def test_autopilot_turns_and_holds_heading_against_a_steady_moment(otter_ref):
    psi_d, u_d = math.radians(70.0), 1.5
    log = _run_otter(otter_ref, HeadingSpeedAutopilot(), psi_d, u_d, 80.0, disturbance_n_nm=4.0)
    t, e, r, u = log.T
    late = t > 50.0
    # The integrator removes a constant disturbance: the final error is zero, not N_d / K_p.
    assert np.max(np.abs(e[late])) < math.radians(0.05)
    assert np.max(np.abs(u[late] - u_d)) < 0.01
    assert np.max(e) < math.radians(3.0)  # overshoot while the integrator catches up
    # In calm water the reference model's turn-rate limit (12 deg/s) holds and nothing overshoots.
    t, e, r, u = _run_otter(otter_ref, HeadingSpeedAutopilot(), psi_d, u_d, 40.0, 0.0).T
    assert np.max(np.abs(r)) < math.radians(12.0) * 1.03
    assert np.max(e) < math.radians(0.01) and abs(e[-1]) < math.radians(0.01)


def test_without_integrator_the_offset_is_disturbance_over_kp(otter_ref):
    law = HeadingSpeedAutopilot()
    law.heading = type(law.heading)(kp=law.heading.kp, kd=law.heading.kd, ki=0.0)
    d = 4.0
    log = _run_otter(otter_ref, law, 0.0, 1.0, 60.0, disturbance_n_nm=d)
    # The yaw damping feed-forward sees r_ref = 0, so the offset is d / K_p, psi positive.
    assert log[-1, 1] == pytest.approx(d / law.heading.kp, rel=2e-3)


# ---------- Supply vessel DP ----------

def test_dp_error_is_taken_in_body_axes():
    law = DpController()
    law.set_setpoint(0.0, 0.0, math.radians(90.0))
    # Heading East, 2 m North of the setpoint: the setpoint lies 2 m to starboard.
    out = law.update(0.0, (2.0, 0.0, math.radians(90.0)), (0.0, 0.0, 0.0))
    assert out.error_body == pytest.approx((0.0, -2.0, 0.0), abs=1e-12)
    g = law.gains[1]
    assert not out.saturated
    assert out.tau_body[1] == pytest.approx(2.0 * g.kp, rel=1e-12)  # pushes to starboard
    assert out.position_error_m == pytest.approx(2.0)
    # Far away, the force saturates at the limit, the integrator holds still.
    far = DpController()
    out = far.update(0.0, (50.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    out = far.update(1.0, (50.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert out.saturated and out.tau_body[0] == -far.tuning.max_force_n[0]
    assert far._integral[0] == 0.0


def test_dp_wind_feed_forward_cancels_the_measured_wind():
    law = DpController()
    out = law.update(0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (3.0e4, -5.0e4, 2.0e6))
    assert out.tau_body == pytest.approx((-3.0e4, 5.0e4, -2.0e6), rel=1e-12)
    off = DpController(tuning=DpTuning(wind_feed_forward=False))
    assert off.update(0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (3.0e4, 1.0, 1.0)).tau_body == (0.0, 0.0, 0.0)


def test_dp_gains_place_the_poles():
    g = pid_gains(SupplyModel().m22_kg, 0.1)
    roots = np.sort(np.roots([SupplyModel().m22_kg, g.kd, g.kp, g.ki]).real)
    assert roots == pytest.approx([-0.1, -0.1, -0.01], rel=1e-4)


def _run_dp(supply_ref, law, duration_s, wind_on_s, dt=0.5):
    """3-DOF low-speed plant: M = M_RB + A(3.14 rad/s) from MSS's ShipX data (not the
    controller's assumed inertia), linear damping from 100 s / 100 s / 50 s time constants,
    a current-like force fixed in NED and a wind force fixed in BODY from wind_on_s."""
    mrb, a = np.array(supply_ref["MRB"]), np.array(supply_ref["A_at_last_freq (w=3.14159)"])
    idx = [0, 1, 5]
    m = (mrb + a)[np.ix_(idx, idx)]
    d = np.diag([m[0, 0] / 100.0, m[1, 1] / 100.0, m[2, 2] / 50.0])
    minv = np.linalg.inv(m)
    f_current_ned = np.array([4.0e4, -2.5e4])
    tau_wind = np.array([-3.0e4, 6.0e4, 1.5e6])

    def rhs(x, tau, wind):
        n, e, psi, u, v, r = x
        c, s = math.cos(psi), math.sin(psi)
        fc = np.array([c * f_current_ned[0] + s * f_current_ned[1], -s * f_current_ned[0] + c * f_current_ned[1], 0.0])
        nu = np.array([u, v, r])
        nu_dot = minv @ (tau + fc + wind - d @ nu)
        return np.array([c * u - s * v, s * u + c * v, r, *nu_dot])

    x = np.zeros(6)
    log = []
    for k in range(int(duration_s / dt)):
        t = k * dt
        wind = tau_wind if t >= wind_on_s else np.zeros(3)
        out = law.update(t, tuple(x[:3]), tuple(x[3:]), tuple(wind))
        tau = np.array(out.tau_body)
        x = rk4(lambda s: rhs(s, tau, wind), x, dt)
        log.append((t, math.hypot(x[0], x[1]), abs(marine_frames.wrap_pi(x[2]))))
    return np.array(log)


def test_dp_settles_on_setpoint_and_feed_forward_rejects_wind(supply_ref):
    with_ff = _run_dp(supply_ref, DpController(), 1500.0, wind_on_s=900.0)
    without = _run_dp(supply_ref, DpController(tuning=DpTuning(wind_feed_forward=False)), 1500.0, wind_on_s=900.0)
    t = with_ff[:, 0]
    # The integrators remove the steady current force: back on the setpoint before the wind.
    settled = (t > 800.0) & (t < 900.0)
    assert np.max(with_ff[settled, 1]) < 0.05 and np.max(with_ff[settled, 2]) < 1e-3
    gust = t >= 900.0
    # Feed-forward of the measured wind cancels it exactly: the linear plant does not move.
    assert np.max(with_ff[gust, 1]) < 0.05
    # Without it the vessel drifts: by about the static deflection |F| / K_p, since the
    # integrator (pole at w / 10) is slow against the proportional action.
    law = DpController()
    static = math.hypot(3.0e4 / law.gains[0].kp, 6.0e4 / law.gains[1].kp)
    assert 0.7 * static < np.max(without[gust, 1]) < 1.5 * static


def test_remus_heading_gains_place_the_poles_and_fins_saturate():
    from remus_autopilot.control_law import DepthHeadingAutopilot, RemusModel, RemusTuning

    m, tu = RemusModel(), RemusTuning()
    law = DepthHeadingAutopilot(m, tu)
    k, t, w = m.nomoto_gain_per_s, m.nomoto_time_constant_s, tu.heading_bandwidth_radps
    # T r_dot + r = K delta, delta = Kp e + Ki int e - Kd r: T s^3 + (1 + K Kd) s^2 + K Kp s + K Ki.
    roots = np.sort(np.roots([t, 1.0 + k * law.kd, k * law.kp, k * law.ki]).real)
    assert roots == pytest.approx([-w, -w, -w / 10], rel=1e-4)
    assert law.kd > 0
    # Far off in heading and depth: both fins at their limit, in the signs of the vessel file
    # (turn to starboard: positive rudder; go deeper: bow down, positive stern planes).
    law.set_setpoint(depth_m=30.0, heading_rad=math.radians(90.0))
    out = law.update(0.0, down_m=10.0, theta_rad=0.0, q_radps=0.0, psi_rad=0.0, r_radps=0.0)
    assert out.rudder_rad == pytest.approx(m.fin_limit_rad)
    assert out.stern_planes_rad == pytest.approx(min(m.fin_limit_rad, tu.pitch_gain * tu.max_pitch_rad))
    assert out.pitch_setpoint_rad == pytest.approx(-tu.max_pitch_rad)
    law.set_setpoint(depth_m=10.0, heading_rad=math.radians(-90.0))
    out = law.update(0.1, down_m=10.0, theta_rad=0.0, q_radps=0.0, psi_rad=0.0, r_radps=0.0)
    assert out.rudder_rad == pytest.approx(-m.fin_limit_rad) and out.stern_planes_rad == pytest.approx(0.0)


def test_six_dof_frames_agree_between_enu_flu_and_ned_frd():
    # A pose with roll, pitch and yaw in NED/FRD, written in ENU/FLU, comes back the same.
    phi, theta, psi = 0.1, -0.2, 0.7
    cr, sr, cp, sp, cy, sy = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    r_ned = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                      [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                      [-sp, cp * sr, cp * cr]])
    a, b = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]]), np.diag([1, -1, -1])
    r_enu = a.T @ r_ned @ b  # inverse of R_ned = A R_enu B (A, B their own inverses)
    w = math.sqrt(max(0.0, 1 + np.trace(r_enu))) / 2
    q = ((r_enu[2, 1] - r_enu[1, 2]) / (4 * w), (r_enu[0, 2] - r_enu[2, 0]) / (4 * w), (r_enu[1, 0] - r_enu[0, 1]) / (4 * w), w)
    x = marine_frames.state6_from_enu_flu((1.0, 2.0, -3.0), q, (1.5, 0.2, -0.1), (0.01, 0.02, 0.03))
    assert (x.phi_rad, x.theta_rad, x.horizontal.psi_rad) == pytest.approx((phi, theta, psi), abs=1e-12)
    assert (x.down_m, x.w_mps, x.p_radps, x.q_radps) == pytest.approx((3.0, 0.1, 0.01, -0.02))
    assert (x.horizontal.north_m, x.horizontal.east_m, x.horizontal.v_mps, x.horizontal.r_radps) == pytest.approx((2.0, 1.0, -0.2, -0.03))
