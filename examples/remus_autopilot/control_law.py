"""Depth-and-heading autopilot for the REMUS 100 AUV, by its tail rudder and stern planes.

Pure Python (no ROS, no numpy): `node.py` wraps it in rclpy, the closed-loop test drives it
over cyclonedds. NED/FRD, SI, radians; time from the caller (the simulation clock). The
propeller is left to the scenario (a constant shaft speed); the law commands the two fins.

Fin signs are the vessel file's (config/vessels/remus100.yaml): a positive rudder lifts the
tail to port and turns the bow to starboard (psi grows); positive stern planes lift the tail
and pitch the bow down (theta falls), so the vehicle goes deeper while moving ahead.

Design (Fossen 2021, ch. 15-16; the structure of PVS `depthHeadingAutopilot`, own gains):
- Heading: first-order Nomoto model T r_dot + r = K delta_r; PID on the heading error with
  the rate fed back: delta_r = Kp e + Ki int(e) - Kd r, gains by pole placement from
  (K, T): closed loop T s^3 + (1 + K Kd) s^2 + K Kp s + K Ki, roots -w_n (double, zeta = 1)
  and -w_n / 10.
- Depth: an outer loop turns the depth error into a pitch setpoint, theta_d = -atan(Kz (z_d
  - z) + Kzi int(z_d - z)), held within +-max pitch (deeper wanted: bow down); an inner PD
  on pitch with the pitch rate: delta_s = Ktheta (theta - theta_d) + Kq q.
- Deflections saturate at the fins' limit; the integrators stop while their fin (or the
  pitch setpoint) saturates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def wrap_pi(angle_rad: float) -> float:
    """Angle folded into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class RemusModel:
    """The plant as the autopilot assumes it. K and T are the REMUS's yaw response at 2.4 m/s
    as the simulator's vessel file gives it (`vessel-sim batch` of remus100_transit, a 10 deg
    rudder step: 5.75 deg/s steady yaw rate, 63 % of it after 0.28 s, the fin's own 0.1 s lag
    included); the fin limit is the file's."""

    nomoto_gain_per_s: float = 0.575  # r_ss / delta_r
    nomoto_time_constant_s: float = 0.28
    fin_limit_rad: float = math.radians(15.0)


@dataclass(frozen=True)
class RemusTuning:
    # Below 1 / (2.1 T) = 1.7 rad/s the plant alone is better damped than the target and Kd
    # would come out negative.
    heading_bandwidth_radps: float = 2.0
    heading_integral_limit_rads: float = 0.5
    depth_gain_rad_per_m: float = 0.12  # Kz: 1 m of depth error asks for ~7 deg of pitch
    depth_integral_gain_rad_per_ms: float = 0.012
    depth_integral_limit_ms: float = 50.0
    max_pitch_rad: float = math.radians(20.0)
    pitch_gain: float = 2.0  # Ktheta, rad of stern plane per rad of pitch error
    pitch_rate_gain_s: float = 1.5  # Kq


@dataclass(frozen=True)
class FinCommand:
    rudder_rad: float
    stern_planes_rad: float
    heading_error_rad: float
    depth_error_m: float
    pitch_setpoint_rad: float


class DepthHeadingAutopilot:
    def __init__(self, model: RemusModel | None = None, tuning: RemusTuning | None = None):
        self.model = model or RemusModel()
        self.tuning = tuning or RemusTuning()
        k, t, w = self.model.nomoto_gain_per_s, self.model.nomoto_time_constant_s, self.tuning.heading_bandwidth_radps
        # (s + w)^2 (s + w/10) = s^3 + 2.1 w s^2 + 1.2 w^2 s + 0.1 w^3, times T.
        self.kd = (2.1 * w * t - 1.0) / k
        self.kp = 1.2 * w * w * t / k
        self.ki = 0.1 * w**3 * t / k
        self.psi_d_rad = 0.0
        self.z_d_m = 0.0
        self._e_psi_int = 0.0
        self._e_z_int = 0.0
        self._t_prev: float | None = None

    def set_setpoint(self, depth_m: float, heading_rad: float) -> None:
        self.z_d_m, self.psi_d_rad = depth_m, heading_rad

    def update(self, t_s: float, down_m: float, theta_rad: float, q_radps: float,
               psi_rad: float, r_radps: float) -> FinCommand:
        dt = 0.0 if self._t_prev is None else max(0.0, t_s - self._t_prev)
        self._t_prev = t_s
        lim, tu = self.model.fin_limit_rad, self.tuning

        e_psi = wrap_pi(self.psi_d_rad - psi_rad)
        rudder_free = self.kp * e_psi + self.ki * self._e_psi_int - self.kd * r_radps
        rudder = max(-lim, min(lim, rudder_free))
        if rudder == rudder_free:  # conditional integration: no wind-up in saturation
            self._e_psi_int = max(-tu.heading_integral_limit_rads,
                                  min(tu.heading_integral_limit_rads, self._e_psi_int + e_psi * dt))

        e_z = self.z_d_m - down_m
        theta_d_free = -math.atan(tu.depth_gain_rad_per_m * e_z + tu.depth_integral_gain_rad_per_ms * self._e_z_int)
        theta_d = max(-tu.max_pitch_rad, min(tu.max_pitch_rad, theta_d_free))
        planes_free = tu.pitch_gain * (theta_rad - theta_d) + tu.pitch_rate_gain_s * q_radps
        planes = max(-lim, min(lim, planes_free))
        if planes == planes_free and theta_d == theta_d_free:
            self._e_z_int = max(-tu.depth_integral_limit_ms, min(tu.depth_integral_limit_ms, self._e_z_int + e_z * dt))
        return FinCommand(rudder, planes, e_psi, e_z, theta_d)
