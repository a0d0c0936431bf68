"""Heading-and-speed autopilot for Fossen's Otter USV, by differential thrust.

Pure Python (no ROS, no numpy): `node.py` wraps it in rclpy, the closed-loop tests drive it
over cyclonedds. Everything is NED/FRD, SI, radians; time comes from the caller (the
simulation clock), so a run in lockstep is deterministic.

Design (Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, ch. 15-16):
- Yaw plant, first-order Nomoto form: m_r r_dot + d_r r = N, with m_r = M[5][5] (rigid body +
  added inertia) and d_r = m_r / T_yaw (PVS `otter()`: T_yaw = 1 s).
- A second-order reference model, turn rate and turn acceleration limited, gives psi_d, r_d,
  r_dot_d; the moment is feed-forward m_r r_dot_d + d_r r_d plus PID on the tracking error,
  gains by pole placement: the error dynamics m_r s^3 + (d_r + K_d) s^2 + K_p s + K_i = 0
  have the roots -w_n (double, from K_p, K_d at zeta = 1) and -w_n / 10 (the integrator).
- Surge plant m_u u_dot + d_u u = X: feed-forward d_u U_d + m_u U_dot_d plus PI on speed.
- Allocation for two fixed propellers at y = -l (port) and +l (starboard): X = F_p + F_s,
  N = l (F_p - F_s); yaw has priority when a propeller saturates; f = k n|n| with separate
  ahead/astern k, so n = sqrt(f / k) with the sign of f.
- Integrators stop while the allocation saturates (conditional integration, no wind-up).
- Without a speed measurement (u = None: a GNSS outage) the speed loop has no feedback: the
  surge force is the feed-forward plus the integral as it was, held (an integral fed a
  stale speed would wind up and run the craft away).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def wrap_pi(angle_rad: float) -> float:
    """Angle folded into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class OtterModel:
    """The plant as the autopilot assumes it; defaults are PVS `otter()` (m_payload 25 kg)."""

    yaw_inertia_kgm2: float = 42.65  # M[5][5], rigid body + added, about CO
    yaw_time_constant_s: float = 1.0  # T_yaw: d_r = m_r / T_yaw
    surge_mass_kg: float = 85.5  # M[0][0], rigid body + added
    surge_damping_nspm: float = 74.3  # X_prop / U at steady speed: 2 x 110.8 N at 2.982 m/s
    thruster_arm_m: float = 0.395  # |y| of each propeller
    k_ahead: float = 0.01108  # N / (rad/s)^2
    k_astern: float = 0.006445
    n_max_radps: float = 103.93
    n_min_radps: float = -101.74

    @property
    def yaw_damping_nms(self) -> float:
        return self.yaw_inertia_kgm2 / self.yaw_time_constant_s

    @property
    def thrust_max_n(self) -> float:
        return self.k_ahead * self.n_max_radps**2

    @property
    def thrust_min_n(self) -> float:
        return -self.k_astern * self.n_min_radps**2


@dataclass(frozen=True)
class AutopilotTuning:
    # w_n of the heading error dynamics. Stiff on purpose: in a moderate sea (Hs 1.25 m) the
    # first-order wave yaw moment on the 2 m hull (std ~8 N m near 1 rad/s) gives about
    # 3.8 deg RMS at 1 rad/s, 1.3-1.5 deg at 3 rad/s (closed-loop test, three seeds).
    heading_bandwidth_radps: float = 3.0
    max_turn_rate_radps: float = math.radians(12.0)
    max_turn_accel_radps2: float = math.radians(8.0)
    reference_bandwidth_radps: float = 0.6  # w_n of the heading reference model (zeta = 1)
    speed_bandwidth_radps: float = 0.5  # surge error pole
    max_accel_mps2: float = 0.25  # speed reference ramp
    heading_integral_limit_rads: float = 1.0  # |integral of heading error|, rad s
    speed_integral_limit_m: float = 5.0


@dataclass(frozen=True)
class Gains:
    kp: float
    kd: float
    ki: float


def heading_gains(model: OtterModel, tuning: AutopilotTuning) -> Gains:
    """Pole placement: roots -w_n, -w_n, -w_n/10 of m s^3 + (d + K_d) s^2 + K_p s + K_i."""
    m, d, w = model.yaw_inertia_kgm2, model.yaw_damping_nms, tuning.heading_bandwidth_radps
    a = w / 10.0
    # (s + w)^2 (s + a) = s^3 + (2w + a) s^2 + (w^2 + 2 a w) s + a w^2, times m.
    return Gains(kp=m * (w * w + 2.0 * a * w), kd=m * (2.0 * w + a) - d, ki=m * a * w * w)


def speed_gains(model: OtterModel, tuning: AutopilotTuning) -> Gains:
    """PI on surge: the error dynamics m s^2 + (d + K_p) s + K_i = m (s + w)^2."""
    m, d, w = model.surge_mass_kg, model.surge_damping_nspm, tuning.speed_bandwidth_radps
    return Gains(kp=max(2.0 * m * w - d, 0.0), kd=0.0, ki=m * w * w)


@dataclass
class Allocation:
    thrust_n: tuple[float, float]  # (port, starboard)
    shaft_speed_radps: tuple[float, float]
    saturated: bool


def allocate(x_n: float, n_nm: float, model: OtterModel) -> Allocation:
    """Surge force and yaw moment -> propeller thrusts and shaft speeds, yaw first."""
    f_max, f_min, arm = model.thrust_max_n, model.thrust_min_n, model.thruster_arm_m
    half_diff = n_nm / (2.0 * arm)
    half_sum = 0.5 * x_n
    limit = 0.5 * (f_max - f_min)
    saturated = False
    if abs(half_diff) > limit:
        half_diff = math.copysign(limit, half_diff)
        saturated = True
    lo, hi = f_min + abs(half_diff), f_max - abs(half_diff)
    if half_sum < lo or half_sum > hi:
        half_sum = min(max(half_sum, lo), hi)
        saturated = True
    thrust = (half_sum + half_diff, half_sum - half_diff)
    speeds = tuple(_shaft_speed(f, model) for f in thrust)
    return Allocation(thrust_n=thrust, shaft_speed_radps=speeds, saturated=saturated)


def _shaft_speed(thrust_n: float, model: OtterModel) -> float:
    if thrust_n >= 0.0:
        return min(math.sqrt(thrust_n / model.k_ahead), model.n_max_radps)
    return max(-math.sqrt(-thrust_n / model.k_astern), model.n_min_radps)


@dataclass
class AutopilotOutput:
    shaft_speed_radps: tuple[float, float]  # (port, starboard), rad/s
    tau_x_n: float  # what the allocation delivers
    tau_n_nm: float
    psi_ref_rad: float
    r_ref_radps: float
    u_ref_mps: float
    heading_error_rad: float
    saturated: bool


class HeadingSpeedAutopilot:
    """Call `update` at every odometry sample with the simulation time."""

    def __init__(self, model: OtterModel | None = None, tuning: AutopilotTuning | None = None):
        self.model = model or OtterModel()
        self.tuning = tuning or AutopilotTuning()
        self.heading = heading_gains(self.model, self.tuning)
        self.speed = speed_gains(self.model, self.tuning)
        self.psi_d_rad = 0.0
        self.u_d_mps = 0.0
        self._t_s: float | None = None
        self._psi_ref = self._r_ref = self._r_dot_ref = 0.0
        self._u_ref = self._u_dot_ref = 0.0
        self._int_psi = self._int_u = 0.0

    def set_setpoint(self, psi_d_rad: float, u_d_mps: float) -> None:
        self.psi_d_rad = wrap_pi(psi_d_rad)
        self.u_d_mps = u_d_mps

    def _start(self, psi_rad: float, r_radps: float, u_mps: float) -> None:
        # The reference starts where the craft is, so the first command has no jump.
        self._psi_ref, self._r_ref, self._r_dot_ref = psi_rad, r_radps, 0.0
        self._u_ref = u_mps

    def _advance_reference(self, dt: float) -> None:
        """Critically damped second order toward psi_d, turn rate and acceleration limited."""
        t = self.tuning
        w = t.reference_bandwidth_radps
        e = wrap_pi(self._psi_ref - self.psi_d_rad)
        acc = _clamp(-w * w * e - 2.0 * w * self._r_ref, t.max_turn_accel_radps2)
        r_new = _clamp(self._r_ref + acc * dt, t.max_turn_rate_radps)
        self._r_dot_ref = (r_new - self._r_ref) / dt if dt > 0.0 else 0.0
        self._psi_ref = wrap_pi(self._psi_ref + 0.5 * (self._r_ref + r_new) * dt)
        self._r_ref = r_new
        step = t.max_accel_mps2 * dt
        u_new = self._u_ref + _clamp(self.u_d_mps - self._u_ref, step)
        self._u_dot_ref = (u_new - self._u_ref) / dt if dt > 0.0 else 0.0
        self._u_ref = u_new

    def update(self, t_s: float, psi_rad: float, r_radps: float, u_mps: float | None) -> AutopilotOutput:
        if self._t_s is None:
            self._start(psi_rad, r_radps, 0.0 if u_mps is None else u_mps)
            dt = 0.0
        else:
            dt = max(t_s - self._t_s, 0.0)
        self._t_s = t_s
        self._advance_reference(dt)
        m, tu = self.model, self.tuning
        e_psi = wrap_pi(psi_rad - self._psi_ref)
        e_r = r_radps - self._r_ref
        e_u = 0.0 if u_mps is None else u_mps - self._u_ref
        g, s = self.heading, self.speed
        n_cmd = (
            m.yaw_inertia_kgm2 * self._r_dot_ref
            + m.yaw_damping_nms * self._r_ref
            - g.kp * e_psi
            - g.kd * e_r
            - g.ki * self._int_psi
        )
        x_cmd = m.surge_damping_nspm * self._u_ref + m.surge_mass_kg * self._u_dot_ref - s.kp * e_u - s.ki * self._int_u
        alloc = allocate(x_cmd, n_cmd, m)
        if not alloc.saturated:
            self._int_psi = _clamp(self._int_psi + e_psi * dt, tu.heading_integral_limit_rads)
            if u_mps is not None:
                self._int_u = _clamp(self._int_u + e_u * dt, tu.speed_integral_limit_m)
        f_p, f_s = alloc.thrust_n
        return AutopilotOutput(
            shaft_speed_radps=alloc.shaft_speed_radps,
            tau_x_n=f_p + f_s,
            tau_n_nm=m.thruster_arm_m * (f_p - f_s),
            psi_ref_rad=self._psi_ref,
            r_ref_radps=self._r_ref,
            u_ref_mps=self._u_ref,
            heading_error_rad=wrap_pi(psi_rad - self.psi_d_rad),
            saturated=alloc.saturated,
        )


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))
