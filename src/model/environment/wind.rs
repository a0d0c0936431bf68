//! Wind: mean wind at 10 m, optional gusts and wandering direction, relative wind (13)-(16)
//! and the loads (12) tau_wind = 1/2 rho_a V_rw^2 [C_X A_Fw, C_Y A_Lw, C_Z A_Fw,
//! C_K A_Lw H_Lw, C_M A_Fw H_Fw, C_N A_Lw L_oa].
//!
//! The wind is horizontal; it is taken into BODY by the
//! heading only (the coefficients are measured on an upright hull).

use std::f64::consts::PI;

use super::gauss_markov::GaussMarkov;
use super::gusts::GustField;
use super::wind_coefficients::WindCoefficients;
use crate::model::rng::Rng;
use crate::model::{Vector3, Vector6};

/// Density of air at 20 C, kg/m^3.
pub const AIR_DENSITY_KG_M3: f64 = 1.224;

/// Relative wind speed V_rw (m/s) and angle gamma_rw = -atan2(v_rw, u_rw) (rad) for a craft
/// with heading `psi_rad` and BODY velocity (u, v), in a wind whose air moves with `wind_ned_mps`.
/// gamma_rw = 0: wind on the bow; +pi/2: wind from port.
#[inline]
pub fn relative_wind(u_mps: f64, v_mps: f64, psi_rad: f64, wind_ned_mps: &Vector3) -> (f64, f64) {
    let (s, c) = psi_rad.sin_cos();
    // Air velocity in BODY (yaw rotation R_z(psi)^T).
    let u_w = c * wind_ned_mps[0] + s * wind_ned_mps[1];
    let v_w = -s * wind_ned_mps[0] + c * wind_ned_mps[1];
    let (u_rw, v_rw) = (u_mps - u_w, v_mps - v_w);
    ((u_rw * u_rw + v_rw * v_rw).sqrt(), -v_rw.atan2(u_rw))
}

/// The wind load (12) in BODY at CO on a hull with `coefficients` at `eta` moving with `nu`,
/// in air of `air_density_kg_m3` moving with `wind_ned_mps`.
#[inline]
pub fn wind_load(
    coefficients: &WindCoefficients,
    air_density_kg_m3: f64,
    wind_ned_mps: &Vector3,
    eta: &Vector6,
    nu: &Vector6,
) -> Vector6 {
    let (v_rw, gamma) = relative_wind(nu[0], nu[1], eta[5], wind_ned_mps);
    let q = 0.5 * air_density_kg_m3 * v_rw * v_rw;
    Vector6::from(coefficients.load_per_q(gamma)) * q
}

/// NED velocity of air blowing FROM `direction_from_rad` (clockwise from North) at `speed_mps`.
#[inline]
pub fn wind_velocity_ned(speed_mps: f64, direction_from_rad: f64) -> Vector3 {
    let (s, c) = (direction_from_rad + PI).sin_cos();
    Vector3::new(speed_mps * c, speed_mps * s, 0.0)
}

/// The wind of one scenario acting on one hull.
#[derive(Clone, Debug)]
pub struct WindModel {
    /// Mean speed at 10 m, m/s.
    pub speed_mps: f64,
    /// Mean direction the wind comes FROM, rad clockwise from North.
    pub direction_from_rad: f64,
    pub air_density_kg_m3: f64,
    gusts: Option<GustField>,
    /// Deviation of the direction from its mean, rad (Gauss-Markov).
    wander: Option<GaussMarkov>,
    rng: Rng,
    last_time_s: Option<f64>,
    /// None: the vessel has no wind model (the wind is still reported).
    coefficients: Option<WindCoefficients>,
}

impl WindModel {
    pub fn new(speed_mps: f64, direction_from_rad: f64, rng: Rng) -> Self {
        Self {
            speed_mps,
            direction_from_rad,
            air_density_kg_m3: AIR_DENSITY_KG_M3,
            gusts: None,
            wander: None,
            rng,
            last_time_s: None,
            coefficients: None,
        }
    }

    pub fn with_gusts(mut self, gusts: GustField) -> Self {
        self.gusts = Some(gusts);
        self
    }

    /// Direction wander: a Gauss-Markov deviation (mean 0, rad) added to the mean direction.
    pub fn with_wander(mut self, wander: GaussMarkov) -> Self {
        self.wander = Some(wander);
        self
    }

    pub fn with_coefficients(mut self, coefficients: WindCoefficients) -> Self {
        self.coefficients = Some(coefficients);
        self
    }

    pub fn coefficients(&self) -> Option<&WindCoefficients> {
        self.coefficients.as_ref()
    }

    pub fn gusts(&self) -> Option<&GustField> {
        self.gusts.as_ref()
    }

    /// Speed (m/s) and FROM direction (rad) at `time_s`; advances the wander process.
    #[inline]
    pub fn advance(&mut self, time_s: f64) -> (f64, f64) {
        let h = self.last_time_s.map_or(0.0, |t0| time_s - t0);
        // Time going back (a reset) restarts the clock without advancing the processes.
        if h != 0.0 || self.last_time_s.is_none() {
            self.last_time_s = Some(time_s);
        }
        let mut direction = self.direction_from_rad;
        if let Some(w) = self.wander.as_mut() {
            w.advance(h, &mut self.rng);
            direction += w.value();
        }
        let gust = self.gusts.as_ref().map_or(0.0, |g| g.speed_mps(time_s));
        ((self.speed_mps + gust).max(0.0), direction)
    }

    /// Air velocity in NED and the wind load in BODY at CO at `time_s`.
    #[inline]
    pub fn sample(&mut self, time_s: f64, eta: &Vector6, nu: &Vector6) -> (Vector3, Vector6) {
        self.sample_scaled(time_s, eta, nu, 1.0)
    }

    /// `sample` with the wind speed scaled by `scale` (a start-up ramp): the load follows
    /// the scaled relative wind.
    pub fn sample_scaled(
        &mut self,
        time_s: f64,
        eta: &Vector6,
        nu: &Vector6,
        scale: f64,
    ) -> (Vector3, Vector6) {
        let (speed, direction) = self.advance(time_s);
        let wind_ned = wind_velocity_ned(speed * scale, direction);
        let tau = match &self.coefficients {
            None => Vector6::zeros(),
            Some(c) => wind_load(c, self.air_density_kg_m3, &wind_ned, eta, nu),
        };
        (wind_ned, tau)
    }

    /// The hull's coefficients taken out (a shared wind for several hulls keeps none).
    pub fn take_coefficients(&mut self) -> Option<WindCoefficients> {
        self.coefficients.take()
    }

    /// Direction wander state (rad), to carry over to a rebuilt model.
    pub fn wander_value(&self) -> Option<f64> {
        self.wander.as_ref().map(|w| w.value())
    }

    pub fn set_wander_value(&mut self, value_rad: f64) {
        if let Some(w) = self.wander.as_mut() {
            w.set_value(value_rad);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_and_port_winds_give_the_textbook_angles() {
        // Heading North, at rest: wind from North is on the bow, wind from West from port.
        let (v, g) = relative_wind(0.0, 0.0, 0.0, &wind_velocity_ned(10.0, 0.0));
        assert!((v - 10.0).abs() < 1e-12 && g.abs() < 1e-12);
        let (_, g) = relative_wind(0.0, 0.0, 0.0, &wind_velocity_ned(10.0, 1.5 * PI));
        assert!((g - PI / 2.0).abs() < 1e-12);
        // Steaming at 5 m/s into calm air: a 5 m/s head wind.
        let (v, g) = relative_wind(5.0, 0.0, 0.7, &Vector3::zeros());
        assert!((v - 5.0).abs() < 1e-12 && g.abs() < 1e-12);
    }
}
