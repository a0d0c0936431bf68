//! Thrusters (physics.md section 6): position, fixed direction or rate-limited azimuth,
//! thrust curve f(n), first-order shaft dynamics and saturation.
//! tau = sum_i [d_i; r_i x d_i] f_i.
//!
//! OWNER: dynamics core (issue 2).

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
}

impl ThrustCurve {
    #[inline]
    pub fn thrust_n(&self, speed: f64) -> f64 {
        match self {
            ThrustCurve::Quadratic { k_ahead, k_astern } => {
                let k = if speed > 0.0 { *k_ahead } else { *k_astern };
                k * speed * speed.abs()
            }
            ThrustCurve::Table { speed: s, thrust_n } => interp_clamped(s, thrust_n, speed),
        }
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

    /// Thrust at shaft speed `speed`, N (zero when failed).
    #[inline]
    pub fn thrust_n(&self, speed: f64) -> f64 {
        if self.failed {
            0.0
        } else {
            self.curve.thrust_n(speed)
        }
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
