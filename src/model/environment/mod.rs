//! Environmental loads: wind, waves (spectra, RAO tables), ocean current.
//!
//! OWNER: environment (issue 3). Contract with the simulator: once per step the
//! simulator calls `Environment::sample(time_s, eta, nu)` and holds the sample over
//! the step (RK4 stages see the same loads and the same NED current).

pub mod rao;
pub mod wave_loads;
pub mod waves;

use super::{Vector3, Vector6};

/// The environment at the craft for one step. Loads in BODY at CO, SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnvironmentSample {
    pub tau_wind: Vector6,
    pub tau_waves: Vector6,
    pub tau_drift: Vector6,
    /// Current velocity in NED (the way the water moves), m/s.
    pub current_ned_mps: Vector3,
    /// Wind velocity at 10 m in NED (the way the air moves), m/s.
    pub wind_ned_mps: Vector3,
    /// Wave elevation at the craft, m, positive up.
    pub wave_elevation_m: f64,
}

/// All environment models of one scenario. `Environment::calm()` is no wind, waves or current.
#[derive(Clone, Debug, Default)]
pub struct Environment {}

impl Environment {
    pub fn calm() -> Self {
        Self {}
    }

    /// Sample the environment at `time_s` for a craft at `eta` moving with `nu`.
    pub fn sample(&mut self, _time_s: f64, _eta: &Vector6, _nu: &Vector6) -> EnvironmentSample {
        EnvironmentSample::default()
    }
}
