//! Thrusters (physics.md section 6): position, fixed direction or rate-limited azimuth,
//! thrust curve f(n), first-order shaft dynamics and saturation.
//! tau = sum_i [d_i; r_i x d_i] f_i.
//!

use super::vessel::damping::interp_clamped;
use super::{Vector3, Vector6};

/// How the thrust direction is set.
#[derive(Clone, Debug, PartialEq)]
pub enum Orientation {
    /// A fixed unit direction in BODY.
    Fixed { direction: Vector3 },
    /// Azimuth angle alpha in the BODY x-y plane, d = [cos a, sin a, 0] (0 = ahead,
    /// +90 deg = to starboard), turning toward its command at most at `rate_limit_rad_s`.
    /// With `range_rad` the angle is held in [min, max]; without it the thruster turns
    /// freely and takes the shorter way round.
    Azimuth {
        rate_limit_rad_s: f64,
        range_rad: Option<(f64, f64)>,
    },
}

/// Thrust as a function of shaft speed.
#[derive(Clone, Debug, PartialEq)]
pub enum ThrustCurve {
    /// f = K n |n| with K = k_ahead for n > 0 and k_astern for n < 0, N/(rad/s)^2.
    Quadratic { k_ahead: f64, k_astern: f64 },
    /// Linear interpolation in a table (increasing speeds), clamped at its ends.
    Table { speed: Vec<f64>, thrust_n: Vec<f64> },
    /// Open-water coefficients in the advance ratio (`Propeller`).
    Propeller(Propeller),
}

impl ThrustCurve {
    /// Thrust at shaft speed `speed` with no inflow (bollard), N.
    #[inline]
    pub fn thrust_n(&self, speed: f64) -> f64 {
        self.thrust_and_moment(speed, 0.0).0
    }

    /// The delivered thrust, N, and the moment about the thrust direction the shaft torque
    /// puts on the hull, N m, at shaft speed `speed` and advance speed `advance_mps` (the
    /// flow into the propeller before the wake fraction; only a `Propeller` reads it).
    #[inline]
    pub fn thrust_and_moment(&self, speed: f64, advance_mps: f64) -> (f64, f64) {
        match self {
            ThrustCurve::Quadratic { k_ahead, k_astern } => {
                let k = if speed > 0.0 { *k_ahead } else { *k_astern };
                (k * speed * speed.abs(), 0.0)
            }
            ThrustCurve::Table { speed: s, thrust_n } => (interp_clamped(s, thrust_n, speed), 0.0),
            ThrustCurve::Propeller(p) => p.thrust_and_moment(speed, advance_mps),
        }
    }
}

/// Where a propeller's advance speed comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AdvanceSpeed {
    /// The flow through the water along the shaft at the propeller, d . (v_r + omega x r).
    #[default]
    AxialThroughWater,
    /// The craft's speed over ground |[u, v, w]|, as Fossen's PVS remus100 and torpedo
    /// take it (a current then leaves the propeller's thrust unchanged).
    SpeedOverGround,
}

/// A fixed-pitch propeller whose open-water thrust and torque coefficients are linear in
/// the advance ratio J = V_a / (n D) between the bollard point (J = 0) and a design point
/// J_d, as Fossen 2021 (Section 9.4) and PVS's remus100 approximate a Wageningen B-series
/// curve: K_T(J) = K_T0 + (K_Td - K_T0) J / J_d, the same for K_Q; V_a = (1 - w) U_a
/// with w the wake fraction. Delivered thrust (1 - t) rho D^4 K_T n|n| (t the thrust
/// deduction), shaft torque Q = rho D^5 K_Q n|n|, n in revolutions per second. Astern
/// (n <= 0) the bollard coefficients hold: the linear fit is for J >= 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Propeller {
    pub diameter_m: f64,
    pub water_density_kg_m3: f64,
    pub kt_bollard: f64,
    pub kt_design: f64,
    pub kq_bollard: f64,
    pub kq_design: f64,
    pub j_design: f64,
    pub wake_fraction: f64,
    pub thrust_deduction: f64,
    /// The moment on the hull about the thrust direction per N m of shaft torque; its sign
    /// is the propeller's hand (0: the torque is not modelled).
    pub torque_moment_scale: f64,
    pub advance_speed: AdvanceSpeed,
    /// Shaft speed per revolution per second: 2 pi for a speed in rad/s.
    pub speed_per_rps: f64,
}

impl Propeller {
    /// Delivered thrust, N, and the torque's moment on the hull, N m, at shaft speed
    /// `speed` and advance speed `advance_mps` (before the wake fraction).
    #[inline]
    pub fn thrust_and_moment(&self, speed: f64, advance_mps: f64) -> (f64, f64) {
        let n = speed / self.speed_per_rps;
        let d = self.diameter_m;
        let rho_d4 = self.water_density_kg_m3 * d.powi(4);
        let n2 = n * n.abs();
        // n|n| K(J) with J = V_a/(n D): K_0 n|n| + (K_d - K_0)/J_d (V_a/D) |n| (finite at n = 0).
        let (kt, kq) = if n > 0.0 {
            let va_over_d = (1.0 - self.wake_fraction) * advance_mps / d;
            let slope = va_over_d * n.abs() / self.j_design;
            (
                self.kt_bollard * n2 + (self.kt_design - self.kt_bollard) * slope,
                self.kq_bollard * n2 + (self.kq_design - self.kq_bollard) * slope,
            )
        } else {
            (self.kt_bollard * n2, self.kq_bollard * n2)
        };
        let thrust = (1.0 - self.thrust_deduction) * rho_d4 * kt;
        let torque = rho_d4 * d * kq;
        (thrust, self.torque_moment_scale * torque)
    }
}

/// exp(-dt/T), the error left after `dt_s` of a first-order lag of time constant
/// `time_constant_s` (0: none left, the lag is instant).
#[inline]
pub fn first_order_decay(time_constant_s: f64, dt_s: f64) -> f64 {
    if time_constant_s > 0.0 {
        (-dt_s / time_constant_s).exp()
    } else {
        0.0
    }
}

/// One thruster, as its vessel file describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Thruster {
    pub name: String,
    /// Position of the thrust's point of action in BODY relative to CO, m.
    pub position_m: Vector3,
    pub orientation: Orientation,
    pub curve: ThrustCurve,
    /// First-order shaft time constant, s (0: the speed follows its command at once).
    pub time_constant_s: f64,
    /// Saturation of the shaft speed (and its command), rad/s (or the file's unit).
    pub speed_min: f64,
    pub speed_max: f64,
    /// A failed thruster delivers no thrust and its shaft spins down.
    pub failed: bool,
}

impl Thruster {
    /// The unit thrust direction in BODY at azimuth angle `angle_rad`.
    #[inline]
    pub fn direction(&self, angle_rad: f64) -> Vector3 {
        match &self.orientation {
            Orientation::Fixed { direction } => *direction,
            Orientation::Azimuth { .. } => {
                let (s, c) = angle_rad.sin_cos();
                Vector3::new(c, s, 0.0)
            }
        }
    }

    /// True if the load depends on the flow (a propeller's advance speed), false if it
    /// is set by the shaft speed and azimuth angle alone.
    #[inline]
    pub fn reads_flow(&self) -> bool {
        matches!(self.curve, ThrustCurve::Propeller(_))
    }

    /// Thrust at shaft speed `speed` with no inflow (bollard), N (zero when failed).
    #[inline]
    pub fn thrust_n(&self, speed: f64) -> f64 {
        if self.failed {
            0.0
        } else {
            self.curve.thrust_n(speed)
        }
    }

    /// The advance speed a propeller at `angle_rad` sees, m/s: over ground from `nu`, or
    /// through the water along its axis from `nu_r` (BODY).
    #[inline]
    fn advance_speed_mps(&self, angle_rad: f64, nu: &Vector6, nu_r: &Vector6) -> f64 {
        match &self.curve {
            ThrustCurve::Propeller(p) => match p.advance_speed {
                AdvanceSpeed::SpeedOverGround => {
                    (nu[0] * nu[0] + nu[1] * nu[1] + nu[2] * nu[2]).sqrt()
                }
                AdvanceSpeed::AxialThroughWater => {
                    let v = Vector3::new(nu_r[0], nu_r[1], nu_r[2]);
                    let w = Vector3::new(nu_r[3], nu_r[4], nu_r[5]);
                    self.direction(angle_rad)
                        .dot(&(v + w.cross(&self.position_m)))
                }
            },
            _ => 0.0,
        }
    }

    /// Thrust at shaft speed `speed` and azimuth `angle_rad`, N, with the craft moving at
    /// `nu` over ground and `nu_r` through the water (zero when failed).
    #[inline]
    pub fn thrust_in_flow_n(
        &self,
        speed: f64,
        angle_rad: f64,
        nu: &Vector6,
        nu_r: &Vector6,
    ) -> f64 {
        if self.failed {
            return 0.0;
        }
        let va = self.advance_speed_mps(angle_rad, nu, nu_r);
        self.curve.thrust_and_moment(speed, va).0
    }

    /// The generalized force at CO of this thruster at shaft speed `speed` and azimuth
    /// `angle_rad` in the flow of `nu` (over ground) and `nu_r` (through the water): the
    /// thrust [d f; r x d f] plus the shaft torque's moment about d.
    #[inline]
    pub fn load(&self, speed: f64, angle_rad: f64, nu: &Vector6, nu_r: &Vector6) -> Vector6 {
        if self.failed {
            return Vector6::zeros();
        }
        let va = self.advance_speed_mps(angle_rad, nu, nu_r);
        let (thrust, moment) = self.curve.thrust_and_moment(speed, va);
        let mut tau = self.generalized_force(thrust, angle_rad);
        if moment != 0.0 {
            let d = self.direction(angle_rad) * moment;
            tau[3] += d.x;
            tau[4] += d.y;
            tau[5] += d.z;
        }
        tau
    }

    /// The generalized force [d f; r x d f] at CO for a thrust `thrust_n` at `angle_rad`.
    #[inline]
    pub fn generalized_force(&self, thrust_n: f64, angle_rad: f64) -> Vector6 {
        let f = self.direction(angle_rad) * thrust_n;
        let m = self.position_m.cross(&f);
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }

    /// The shaft-speed command after saturation (zero when failed).
    #[inline]
    pub fn speed_command(&self, command: f64) -> f64 {
        if self.failed || !command.is_finite() {
            0.0
        } else {
            command.clamp(self.speed_min, self.speed_max)
        }
    }

    /// The azimuth angle after `dt_s` seconds turning from `angle_rad` toward `command_rad`
    /// at the rate limit: exact for a command held over dt.
    #[inline]
    pub fn angle_after(&self, angle_rad: f64, command_rad: f64, dt_s: f64) -> f64 {
        match &self.orientation {
            Orientation::Fixed { .. } => 0.0,
            Orientation::Azimuth {
                rate_limit_rad_s,
                range_rad,
            } => {
                if !command_rad.is_finite() {
                    return angle_rad;
                }
                let err = match range_rad {
                    Some((lo, hi)) => command_rad.clamp(*lo, *hi) - angle_rad,
                    None => super::kinematics::wrap_pi(command_rad - angle_rad),
                };
                let max = rate_limit_rad_s * dt_s;
                angle_rad + err.clamp(-max, max)
            }
        }
    }
}
