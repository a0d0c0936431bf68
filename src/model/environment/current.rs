//! Ocean current: constant, 2-D (50)-(52) or 3-D (46)-(49), speed and directions as
//! Gauss-Markov processes (42)-(45) advanced by the elapsed time, and the zero-speed
//! current load (39)-(41) for DP-type models.
//!
//! `beta_c` is the direction the current flows TOWARD
//! (clockwise from North), alpha_c the flow's vertical angle (3-D only, + down).

use super::gauss_markov::GaussMarkov;
use super::wind_coefficients::CoefficientTable;
use crate::model::rng::Rng;
use crate::model::{Vector3, Vector6};

/// Density of sea water, kg/m^3.
pub const WATER_DENSITY_KG_M3: f64 = 1025.0;

/// The current of one scenario.
#[derive(Clone, Debug)]
pub struct CurrentModel {
    /// V_c, m/s (Gauss-Markov or constant).
    pub speed: GaussMarkov,
    /// beta_c, rad, direction the water flows TOWARD.
    pub direction_to: GaussMarkov,
    /// alpha_c, rad; `None` for the 2-D model.
    pub angle_of_attack: Option<GaussMarkov>,
    rng: Rng,
    last_time_s: Option<f64>,
    velocity_ned: Vector3,
}

impl CurrentModel {
    pub fn new(
        speed: GaussMarkov,
        direction_to: GaussMarkov,
        angle_of_attack: Option<GaussMarkov>,
        rng: Rng,
    ) -> Self {
        let mut m = Self {
            speed,
            direction_to,
            angle_of_attack,
            rng,
            last_time_s: None,
            velocity_ned: Vector3::zeros(),
        };
        m.update_velocity();
        m
    }

    /// A constant 2-D current.
    pub fn constant(speed_mps: f64, direction_to_rad: f64) -> Self {
        let fixed = |x: f64| GaussMarkov::new(x, 0.0, 0.0, f64::NEG_INFINITY, f64::INFINITY);
        Self::new(fixed(speed_mps), fixed(direction_to_rad), None, Rng::new(0))
    }

    fn update_velocity(&mut self) {
        let v = self.speed.value();
        let (sb, cb) = self.direction_to.value().sin_cos();
        self.velocity_ned = match &self.angle_of_attack {
            None => Vector3::new(v * cb, v * sb, 0.0),
            Some(a) => {
                let (sa, ca) = a.value().sin_cos();
                Vector3::new(v * ca * cb, v * sb, v * sa * cb)
            }
        };
    }

    /// Advance the processes to `time_s` (by the time elapsed since the last call) and
    /// return the NED velocity of the water, m/s.
    #[inline]
    pub fn advance(&mut self, time_s: f64) -> Vector3 {
        let h = self.last_time_s.map_or(0.0, |t0| time_s - t0);
        if h > 0.0 {
            self.speed.advance(h, &mut self.rng);
            self.direction_to.advance(h, &mut self.rng);
            if let Some(a) = self.angle_of_attack.as_mut() {
                a.advance(h, &mut self.rng);
            }
            self.update_velocity();
        }
        // Time going back (a reset) restarts the clock without advancing the processes.
        if h != 0.0 || self.last_time_s.is_none() {
            self.last_time_s = Some(time_s);
        }
        self.velocity_ned
    }

    pub fn velocity_ned(&self) -> Vector3 {
        self.velocity_ned
    }
}

/// Zero-speed current load (39)-(41): X = 1/2 rho A_Fc C_X V_c^2, Y = 1/2 rho A_Lc C_Y V_c^2,
/// N = 1/2 rho A_Lc L_oa C_N V_c^2, with gamma_c the angle of the oncoming flow relative to
/// the bow, signed as the wind's (0: flow on the bow, +pi/2: from port).
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroSpeedCurrentLoad {
    pub water_density_kg_m3: f64,
    pub frontal_area_m2: f64,
    pub lateral_area_m2: f64,
    pub length_overall_m: f64,
    /// Table of gamma_c -> [C_X, C_Y, _, _, _, C_N] (the Z, K, M columns are ignored).
    pub table: CoefficientTable,
}

impl ZeroSpeedCurrentLoad {
    /// Load in BODY at CO for the water velocity `current_ned_mps` and heading `psi_rad`.
    #[inline]
    pub fn load(&self, current_ned_mps: &Vector3, psi_rad: f64) -> Vector6 {
        let (s, c) = psi_rad.sin_cos();
        let u_c = c * current_ned_mps[0] + s * current_ned_mps[1];
        let v_c = -s * current_ned_mps[0] + c * current_ned_mps[1];
        let v2 = u_c * u_c + v_c * v_c;
        if v2 == 0.0 {
            return Vector6::zeros();
        }
        // The flow meets the hull at rest with velocity -v_c relative to it.
        let gamma_c = -(-v_c).atan2(-u_c);
        let k = self.table.coefficients(gamma_c);
        let q = 0.5 * self.water_density_kg_m3 * v2;
        Vector6::new(
            q * self.frontal_area_m2 * k[0],
            q * self.lateral_area_m2 * k[1],
            0.0,
            0.0,
            0.0,
            q * self.lateral_area_m2 * self.length_overall_m * k[5],
        )
    }
}
