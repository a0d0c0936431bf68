"""Dynamic positioning (DP) of Fossen's offshore supply vessel: PID + wind feed-forward.

Pure Python (no ROS, no numpy): `node.py` wraps it in rclpy, the closed-loop tests drive it
over cyclonedds. NED/FRD, SI, radians; time from the caller (the simulation clock).

Design (Fossen, Handbook, ch. 13 and 16, "DP PID with wind feed-forward"):
- Low-speed 3-DOF model M nu_dot + D nu = tau + tau_env with nu = (u, v, r) and
  M = diag(m11, m22, m66) (rigid body + added mass at low frequency).
- The position and heading error is taken in NED and rotated into BODY,
  e_b = R(psi)^T (eta - eta_d); per axis a PID with gains from pole placement,
  m s^3 + K_d s^2 + K_p s + K_i = m (s + w)^2 (s + w/10) (hydrodynamic damping neglected:
  small at DP speeds and on the safe side).
- Measured wind load feed-forward: tau_ff = -tau_wind. A DP system measures wind speed and
  direction and applies its wind-coefficient model; here the measurement is the simulator's
  wind wrench itself (topic `wrench/wind`), i.e. a perfect anemometer and wind model.
- The velocity used by the derivative term is low-pass filtered (first order), so the
  thrust does not chase the first-order wave motion (a DP system's wave filter, simplified).
- Saturation per axis; integrators stop while saturated (conditional integration).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def wrap_pi(angle_rad: float) -> float:
    """Angle folded into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class SupplyModel:
    """Inertia per axis of MSS's supply vessel (ShipX/Veres data): M_RB + A, with A the
    added mass at the highest computed frequency (as config/vessels/supply.yaml uses):
    m = 6.362e6 kg and I_z = 2.911e9 kg m^2 plus A11 = 0.455e6, A22 = 1.516e6, A66 = 0.916e9."""

    m11_kg: float = 6.8177e6
    m22_kg: float = 7.8784e6
    m66_kgm2: float = 3.8265e9


@dataclass(frozen=True)
class DpTuning:
    # 0.2 rad/s (31 s period): well below the wave band (0.6-1.2 rad/s), fast enough for the
    # slowly varying drift. In Hs 2.5 m the low-frequency excursion is then 0.2-0.4 m.
    surge_bandwidth_radps: float = 0.2
    sway_bandwidth_radps: float = 0.2
    yaw_bandwidth_radps: float = 0.2
    # Time constant of the derivative's low-pass: at 0.7 rad/s it passes a quarter of the
    # first-order wave velocity, so the thrust does not saturate chasing it.
    velocity_filter_s: float = 5.0
    max_force_n: tuple[float, float] = (1.2e6, 1.2e6)  # |X|, |Y|
    max_moment_nm: float = 6.0e7
    wind_feed_forward: bool = True


@dataclass(frozen=True)
class AxisGains:
    kp: float
    kd: float
    ki: float


def pid_gains(inertia: float, bandwidth_radps: float) -> AxisGains:
    """m s^3 + K_d s^2 + K_p s + K_i = m (s + w)^2 (s + w/10)."""
    w, a = bandwidth_radps, bandwidth_radps / 10.0
    return AxisGains(kp=inertia * (w * w + 2.0 * a * w), kd=inertia * (2.0 * w + a), ki=inertia * a * w * w)


@dataclass
class DpOutput:
    tau_body: tuple[float, float, float]  # (X N, Y N, N N m), BODY FRD at CO
    error_body: tuple[float, float, float]  # (m, m, rad)
    position_error_m: float  # horizontal distance to the setpoint
    saturated: bool


class DpController:
    """Hold (north, east, heading). Call `update` at every odometry sample."""

    def __init__(self, model: SupplyModel | None = None, tuning: DpTuning | None = None):
        self.model = model or SupplyModel()
        self.tuning = tuning or DpTuning()
        m, t = self.model, self.tuning
        self.gains = (
            pid_gains(m.m11_kg, t.surge_bandwidth_radps),
            pid_gains(m.m22_kg, t.sway_bandwidth_radps),
            pid_gains(m.m66_kgm2, t.yaw_bandwidth_radps),
        )
        self.setpoint = (0.0, 0.0, 0.0)  # north m, east m, psi rad
        self._t_s: float | None = None
        self._nu_f = [0.0, 0.0, 0.0]
        self._integral = [0.0, 0.0, 0.0]

    def set_setpoint(self, north_m: float, east_m: float, psi_rad: float) -> None:
        self.setpoint = (north_m, east_m, wrap_pi(psi_rad))

    def update(
        self,
        t_s: float,
        eta: tuple[float, float, float],
        nu: tuple[float, float, float],
        tau_wind_body: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> DpOutput:
        """eta = (N m, E m, psi rad) in NED; nu = (u, v m/s, r rad/s) in BODY;
        tau_wind_body = measured wind (X, Y, N) in BODY FRD."""
        if self._t_s is None:
            dt = 0.0
            self._nu_f = list(nu)
        else:
            dt = max(t_s - self._t_s, 0.0)
        self._t_s = t_s
        if dt > 0.0:
            alpha = dt / (self.tuning.velocity_filter_s + dt)
            self._nu_f = [f + alpha * (x - f) for f, x in zip(self._nu_f, nu)]
        north, east, psi = eta
        n_d, e_d, psi_d = self.setpoint
        c, s = math.cos(psi), math.sin(psi)
        dn, de = north - n_d, east - e_d
        error = (c * dn + s * de, -s * dn + c * de, wrap_pi(psi - psi_d))
        ff = tuple(-w for w in tau_wind_body) if self.tuning.wind_feed_forward else (0.0, 0.0, 0.0)
        limits = (*self.tuning.max_force_n, self.tuning.max_moment_nm)
        tau = []
        saturated = False
        for i, g in enumerate(self.gains):
            raw = ff[i] - g.kp * error[i] - g.kd * self._nu_f[i] - g.ki * self._integral[i]
            out = max(-limits[i], min(limits[i], raw))
            if out != raw:
                saturated = True
            else:
                self._integral[i] += error[i] * dt
            tau.append(out)
        return DpOutput(
            tau_body=(tau[0], tau[1], tau[2]),
            error_body=error,
            position_error_m=math.hypot(dn, de),
            saturated=saturated,
        )
