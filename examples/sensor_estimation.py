"""State estimates from the simulator's sensors for the example controllers, instead of the
ground-truth odometry. Pure Python (no ROS import, no numpy), NED/FRD, SI units, radians;
the rclpy nodes turn the sensor messages into these calls (`marine_frames` for the axes).

- `CompassGyroGnss` (the Otter): heading by a complementary filter of the tilt-compensated
  magnetometer heading (roll and pitch from the IMU's AHRS output) and the gyro's Euler yaw
  rate; surge speed from the GNSS velocity over ground projected on that heading, the
  antenna's lever-arm velocity omega x r taken out with the gyro; north and east of CO from
  the fix (`SmallDistanceMap`) less the antenna's lever arm R(Theta) r, dead-reckoned
  through an outage with the mean GNSS velocity.
- `DepthImu` (the REMUS 100): depth of CO from the absolute pressure (p - p_atm) / (rho g)
  less the lever arm's depth R(Theta) r, attitude from the AHRS, rates from the gyro.

Both assume the sensor axes aligned with the body axes (the catalogue mounts them so) and
hold the last sample between samples; `estimate(t)` extrapolates the heading to t with the
last yaw rate. Equations: docs/sensor-models.md.

`TickGate` makes a lockstep run deterministic: the simulator delivers a tick's samples after
that tick's /clock, so which of them a controller has seen when it answers depends on timing;
the gate hands the estimator, at tick k, exactly the samples stamped before the previous
tick's time less the latency (delivered two ticks ago or earlier), in stamp order.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

STANDARD_ATMOSPHERE_PA = 101_325.0
WGS84_A_M = 6_378_137.0
WGS84_F = 1.0 / 298.257223563


def wrap_pi(angle_rad: float) -> float:
    """Angle folded into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def tilt_compensated_heading(m_frd, phi_rad: float, theta_rad: float, declination_rad: float = 0.0) -> float:
    """True heading from a body-frame (FRD) magnetic field: the field levelled by roll and
    pitch, m_h = R_y(theta) R_x(phi) m, points to magnetic North at -psi_m about down;
    true heading = magnetic heading + declination (East positive)."""
    mx, my, mz = m_frd
    sp, cp = math.sin(phi_rad), math.cos(phi_rad)
    st, ct = math.sin(theta_rad), math.cos(theta_rad)
    north = mx * ct + (my * sp + mz * cp) * st
    east = -(my * cp - mz * sp)
    return wrap_pi(math.atan2(east, north) + declination_rad)


def euler_yaw_rate(phi_rad: float, theta_rad: float, q_radps: float, r_radps: float) -> float:
    """d psi / dt from the body rates (Fossen 2021, eq. 2.41): (q sin phi + r cos phi) / cos theta."""
    return (q_radps * math.sin(phi_rad) + r_radps * math.cos(phi_rad)) / math.cos(theta_rad)


def lever_arm_velocity(omega_frd, r_frd):
    """omega x r: the velocity a point at lever arm r has besides the velocity of CO."""
    p, q, r = omega_frd
    x, y, z = r_frd
    return (q * z - r * y, r * x - p * z, p * y - q * x)


def body_to_ned(r_frd, phi_rad: float, theta_rad: float, psi_rad: float):
    """R(Theta) r, zyx Euler angles (Fossen 2021, eq. 2.18)."""
    x, y, z = r_frd
    cf, sf = math.cos(phi_rad), math.sin(phi_rad)
    ct, st = math.cos(theta_rad), math.sin(theta_rad)
    cp, sp = math.cos(psi_rad), math.sin(psi_rad)
    return (cp * ct * x + (-sp * cf + cp * st * sf) * y + (sp * sf + cp * cf * st) * z,
            sp * ct * x + (cp * cf + sf * st * sp) * y + (-cp * sf + st * sp * cf) * z,
            -st * x + ct * sf * y + ct * cf * z)


class SmallDistanceMap:
    """North and east (m) of a WGS-84 point from an origin by the radii of curvature at the
    origin (the inverse of MSS `flat2llh`). The simulator's plane is the azimuthal
    equidistant map; this one departs from it by about d^2 tan(lat0) / (2 R) (the parallels
    curve away from the geodesics): 6 mm at 200 m, 0.6 m at 2 km at 63 deg N. Inside the
    metre-level error of a standalone fix for a craft within a kilometre or so of the origin."""

    def __init__(self, lat0_deg: float, lon0_deg: float, h0_m: float = 0.0):
        self.lat0_rad, self.lon0_rad = math.radians(lat0_deg), math.radians(lon0_deg)
        e2 = WGS84_F * (2.0 - WGS84_F)
        w2 = 1.0 - e2 * math.sin(self.lat0_rad) ** 2
        r_n = WGS84_A_M / math.sqrt(w2)  # prime vertical
        r_m = r_n * (1.0 - e2) / w2  # meridian
        self.north_m_per_rad = r_m + h0_m
        self.east_m_per_rad = (r_n + h0_m) * math.cos(self.lat0_rad)

    def north_east(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        d_lon = wrap_pi(math.radians(lon_deg) - self.lon0_rad)
        return ((math.radians(lat_deg) - self.lat0_rad) * self.north_m_per_rad, d_lon * self.east_m_per_rad)


def lever_arm_depth(r_frd, phi_rad: float, theta_rad: float) -> float:
    """Down component of R(Theta) r (zyx angles; yaw does not change it)."""
    x, y, z = r_frd
    return -math.sin(theta_rad) * x + math.cos(theta_rad) * (math.sin(phi_rad) * y + math.cos(phi_rad) * z)


class ComplementaryHeading:
    """psi from the integrated yaw rate, pulled toward the compass heading with time constant
    tau: between compass samples psi moves with the rate; each compass sample corrects by
    (1 - e^(-h/tau)) of the innovation, h being the time since the previous correction.
    The compass's white noise is averaged over ~tau, the rate's bias is bounded by tau."""

    def __init__(self, time_constant_s: float):
        self.tau_s = time_constant_s
        self.psi_rad: float | None = None
        self._t_s = 0.0
        self._t_corrected_s: float | None = None
        self._rate_radps = 0.0

    def _advance(self, t_s: float) -> None:
        if self.psi_rad is not None and t_s > self._t_s:
            self.psi_rad = wrap_pi(self.psi_rad + self._rate_radps * (t_s - self._t_s))
            self._t_s = t_s

    def rate(self, t_s: float, psi_dot_radps: float) -> None:
        self._advance(t_s)
        self._rate_radps = psi_dot_radps

    def compass(self, t_s: float, psi_compass_rad: float) -> None:
        if self.psi_rad is None:
            self.psi_rad, self._t_s, self._t_corrected_s = psi_compass_rad, t_s, t_s
            return
        self._advance(t_s)
        h = max(t_s - (self._t_corrected_s if self._t_corrected_s is not None else t_s), 0.0)
        gain = 1.0 - math.exp(-h / self.tau_s) if self.tau_s > 0.0 else 1.0
        self.psi_rad = wrap_pi(self.psi_rad + gain * wrap_pi(psi_compass_rad - self.psi_rad))
        self._t_corrected_s = t_s

    def at(self, t_s: float) -> float | None:
        """The heading extrapolated to t with the last rate (None before the first compass sample)."""
        if self.psi_rad is None:
            return None
        return wrap_pi(self.psi_rad + self._rate_radps * max(t_s - self._t_s, 0.0))


@dataclass(frozen=True)
class SurfaceEstimate:
    psi_rad: float
    r_radps: float
    u_mps: float
    phi_rad: float
    theta_rad: float
    north_m: float | None = None  # of CO; None before the first fix
    east_m: float | None = None
    speed_fresh: bool = True  # False once the last GNSS velocity is older than max_velocity_age_s


class CompassGyroGnss:
    """The Otter's estimator: compass + gyro heading, GNSS speed (see the module text)."""

    def __init__(self, declination_rad: float = 0.0, time_constant_s: float = 2.0,
                 gnss_lever_arm_m=(0.0, 0.0, 0.0), origin: SmallDistanceMap | None = None,
                 max_velocity_age_s: float = 1.0, dead_reckoning_time_constant_s: float = 10.0):
        """`origin`: the map of the local north and east; None: the first fix is the origin.
        `max_velocity_age_s`: beyond it (an outage) the speed is reported stale and the
        position is dead-reckoned from the last fix with the GNSS velocity averaged over
        `dead_reckoning_time_constant_s` (one sample in waves can be half a metre per second
        off the mean)."""
        self.max_velocity_age_s = max_velocity_age_s
        self.dead_reckoning_tau_s = dead_reckoning_time_constant_s
        self._t_vel_s = 0.0
        self._v_ne_mean: tuple[float, float] | None = None
        self.declination_rad = declination_rad
        self.map = origin
        self._antenna_ne: tuple[float, float] | None = None
        self._t_fix_s = 0.0
        self.heading = ComplementaryHeading(time_constant_s)
        self.gnss_lever_arm_m = tuple(gnss_lever_arm_m)
        self._phi = self._theta = 0.0
        self._omega = (0.0, 0.0, 0.0)
        self._v_ne: tuple[float, float] | None = None
        self._gnss_has_fix = False

    def imu(self, t_s: float, omega_frd, phi_rad: float | None = None, theta_rad: float | None = None) -> None:
        """A gyro sample (FRD, rad/s), with the AHRS roll and pitch when it gives them."""
        if phi_rad is not None and theta_rad is not None:
            self._phi, self._theta = phi_rad, theta_rad
        self._omega = tuple(omega_frd)
        self.heading.rate(t_s, euler_yaw_rate(self._phi, self._theta, self._omega[1], self._omega[2]))

    def magnetometer(self, t_s: float, m_frd) -> None:
        self.heading.compass(t_s, tilt_compensated_heading(m_frd, self._phi, self._theta, self.declination_rad))

    def gnss_fix(self, t_s: float, has_fix: bool, latitude_deg: float = math.nan,
                 longitude_deg: float = math.nan) -> None:
        """A NavSatFix: without a fix the last position (moved on with the last velocity) and
        the last velocity are held."""
        self._gnss_has_fix = has_fix
        if not has_fix:
            return
        if self.map is None:
            self.map = SmallDistanceMap(latitude_deg, longitude_deg)
        self._antenna_ne = self.map.north_east(latitude_deg, longitude_deg)
        self._t_fix_s = t_s

    def gnss_velocity(self, t_s: float, v_north_mps: float, v_east_mps: float) -> None:
        if self._v_ne_mean is None:
            self._v_ne_mean = (v_north_mps, v_east_mps)
        else:
            a = 1.0 - math.exp(-max(t_s - self._t_vel_s, 0.0) / self.dead_reckoning_tau_s)
            m = self._v_ne_mean
            self._v_ne_mean = (m[0] + a * (v_north_mps - m[0]), m[1] + a * (v_east_mps - m[1]))
        self._v_ne = (v_north_mps, v_east_mps)
        self._t_vel_s = t_s

    def ready(self) -> bool:
        return self.heading.psi_rad is not None and self._v_ne is not None

    def estimate(self, t_s: float) -> SurfaceEstimate | None:
        psi = self.heading.at(t_s)
        if psi is None or self._v_ne is None:
            return None
        v_n, v_e = self._v_ne
        # Velocity of the antenna along the bow (level), less omega x r of the antenna.
        u_antenna = v_n * math.cos(psi) + v_e * math.sin(psi)
        u = u_antenna - lever_arm_velocity(self._omega, self.gnss_lever_arm_m)[0]
        fresh = t_s - self._t_vel_s <= self.max_velocity_age_s
        north = east = None
        if self._antenna_ne is not None:
            arm = body_to_ned(self.gnss_lever_arm_m, self._phi, self._theta, psi)
            dt = max(t_s - self._t_fix_s, 0.0)
            # Between fixes the last velocity; through an outage the mean one.
            d_n, d_e = (v_n, v_e) if fresh else self._v_ne_mean
            north = self._antenna_ne[0] + d_n * dt - arm[0]
            east = self._antenna_ne[1] + d_e * dt - arm[1]
        return SurfaceEstimate(psi_rad=psi, r_radps=self._omega[2], u_mps=u, phi_rad=self._phi, theta_rad=self._theta,
                               north_m=north, east_m=east, speed_fresh=fresh)


@dataclass(frozen=True)
class UnderwaterEstimate:
    down_m: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    p_radps: float
    q_radps: float
    r_radps: float


class DepthImu:
    """The REMUS 100's estimator: depth from pressure, attitude and rates from the IMU."""

    def __init__(self, depth_sensor_lever_arm_m=(0.0, 0.0, 0.0), water_density_kgpm3: float = 1026.0,
                 gravity_mps2: float = 9.81, atmospheric_pressure_pa: float = STANDARD_ATMOSPHERE_PA):
        self.lever_arm_m = tuple(depth_sensor_lever_arm_m)
        self.rho_g = water_density_kgpm3 * gravity_mps2
        self.p_atm_pa = atmospheric_pressure_pa
        self._attitude: tuple[float, float, float] | None = None
        self._omega = (0.0, 0.0, 0.0)
        self._sensor_depth_m: float | None = None

    def imu(self, omega_frd, phi_rad: float, theta_rad: float, psi_rad: float) -> None:
        self._omega = tuple(omega_frd)
        self._attitude = (phi_rad, theta_rad, psi_rad)

    def pressure(self, pressure_pa: float) -> None:
        self._sensor_depth_m = (pressure_pa - self.p_atm_pa) / self.rho_g

    def estimate(self) -> UnderwaterEstimate | None:
        if self._attitude is None or self._sensor_depth_m is None:
            return None
        phi, theta, psi = self._attitude
        down = self._sensor_depth_m - lever_arm_depth(self.lever_arm_m, phi, theta)
        p, q, r = self._omega
        return UnderwaterEstimate(down, phi, theta, psi, p, q, r)


def quaternion_ned_frd(phi_rad: float, theta_rad: float, psi_rad: float):
    """q(NED <- FRD) of zyx Euler angles, as (x, y, z, w)."""
    cr, sr = math.cos(0.5 * phi_rad), math.sin(0.5 * phi_rad)
    cp, sp = math.cos(0.5 * theta_rad), math.sin(0.5 * theta_rad)
    cy, sy = math.cos(0.5 * psi_rad), math.sin(0.5 * psi_rad)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def _qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def quaternion_enu_flu(phi_rad: float, theta_rad: float, psi_rad: float):
    """q(ENU <- FLU) of NED/FRD zyx angles: q(ENU <- NED) q(NED <- FRD) q(FRD <- FLU), (x, y, z, w)."""
    h = math.sqrt(0.5)
    return _qmul(_qmul((h, h, 0.0, 0.0), quaternion_ned_frd(phi_rad, theta_rad, psi_rad)), (1.0, 0.0, 0.0, 0.0))


class TickGate:
    """Samples held until a tick releases them: at tick k those stamped before
    t_(k-slack) - latency (ns), in order of stamp, then of `rank` (a fixed order of the
    sensors, so that samples of one instant are used in the same order whatever order they
    arrived in). The simulator sends tick k's samples after tick k's /clock, and its DDS
    writers can send them even after tick k+1's /clock (measured: a few samples per
    150 s lockstep run with one tick of slack): two ticks' age (slack 1) is what arrives
    before the tick that uses it."""

    def __init__(self, latency_s: float = 0.0, slack_ticks: int = 1):
        self.latency_ns = int(round(latency_s * 1e9))
        self.slack_ticks = slack_ticks
        self._ticks: list[int] = []  # the last distinct tick stamps, newest last
        self._held: list[tuple[int, int, int, object]] = []
        self._seq = 0
        self._released_below_ns: int | None = None
        self.late = 0  # samples that came after the tick that was to use them

    def add(self, stamp_ns: int, rank: int, apply) -> None:
        if self._released_below_ns is not None and stamp_ns < self._released_below_ns:
            self.late += 1
        self._seq += 1
        heapq.heappush(self._held, (stamp_ns, rank, self._seq, apply))

    def release(self, tick_ns: int) -> int:
        """Apply the samples due at tick `tick_ns` (a tick offered again is the same tick);
        returns how many."""
        if not self._ticks or tick_ns > self._ticks[-1]:
            self._ticks = (self._ticks + [tick_ns])[-(self.slack_ticks + 1):]
        if len(self._ticks) <= self.slack_ticks:
            return 0
        below = self._ticks[-1 - self.slack_ticks] - self.latency_ns
        n = 0
        while self._held and self._held[0][0] < below:
            heapq.heappop(self._held)[3]()
            n += 1
        self._released_below_ns = below
        return n
