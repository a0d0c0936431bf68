//! OWNER: environment/RAO (issue 3). First-order (23) and second-order drift loads
//! from wave components and a vessel's RAO tables.
//!
//! Contract with `Environment` (env owner calls this once per step):
//! `WaveLoadModel::new(raos, components)` precomputes what depends only on the sea
//! (frequency interpolation per component); `evaluate` gives the loads at one instant.
//!
//! The sea is a field in space and time. Component k, travelling toward chi_k (clockwise
//! from North), has at the craft's CO (N, E) the phase
//!   theta_k = omega_k t - k_k (N cos chi_k + E sin chi_k) + eps_k,
//! and meets the hull at heading beta_k = chi_k - psi. With tables X (complex RAO,
//! N/m) and F2 (mean drift, N/m^2), SI and in Fossen axes (module `rao`):
//! - first order (23): tau1 = Re sum_k X(omega_k, beta_k) A_k e^{i theta_k};
//! - drift, Newman's approximation T_jk = (T_jj + T_kk)/2, T_kk = F2(omega_k, beta_k):
//!   tau2 = Re[P conj(Q)], P = sum_j A_j T_jj e^{i theta_j}, Q = sum_k A_k e^{i theta_k}:
//!   O(N), its time mean is the mean drift sum_k F2 A_k^2. Positive along + BODY axes.
//!
//! The tables are dimensional (rho g, and WAMIT's length scale, applied when they were
//! read), so no rho g appears here. A craft moving at U over ground sees d theta_k/dt =
//! omega_k - k_k U cos beta_k = the encounter frequency (25) in deep water: the encounter
//! frequency is not a separate input, it is how the phase at the moving CO changes. The
//! RAOs are looked up at the wave frequency omega_k (zero-speed tables).

use std::sync::Arc;

use super::rao::{Complex, FrequencyWeight, VesselRaos, DOF};
use super::waves::WaveComponent;
use crate::model::Vector6;

/// Wave loads at one instant, BODY at CO, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveLoads {
    pub first_order: Vector6,
    /// Mean plus slowly varying (Newman) drift.
    pub drift: Vector6,
}

/// What depends on one component only (fixed for a sea state).
#[derive(Clone, Copy, Debug, Default)]
struct Prepared {
    force_freq: FrequencyWeight,
    drift_freq: FrequencyWeight,
    /// k cos chi and k sin chi, rad/m: the spatial phase is kn * N + ke * E.
    kn: f64,
    ke: f64,
}

/// A vessel's RAOs prepared for one sea (one set of components).
#[derive(Clone, Debug)]
pub struct WaveLoadModel {
    raos: Arc<VesselRaos>,
    prepared: Vec<Prepared>,
}

impl WaveLoadModel {
    pub fn new(raos: Arc<VesselRaos>, components: &[WaveComponent]) -> Self {
        let prepared = components
            .iter()
            .map(|c| {
                let (s, co) = c.direction_to_rad.sin_cos();
                Prepared {
                    force_freq: raos.force.frequency_weight(c.omega_rad_s),
                    drift_freq: raos
                        .drift
                        .as_ref()
                        .map(|d| d.frequency_weight(c.omega_rad_s))
                        .unwrap_or_default(),
                    kn: c.wavenumber_rad_m * co,
                    ke: c.wavenumber_rad_m * s,
                }
            })
            .collect();
        Self { raos, prepared }
    }

    /// The tables this model uses.
    pub fn raos(&self) -> &Arc<VesselRaos> {
        &self.raos
    }

    /// Loads at `time_s` on a craft at `eta` (NED, rad) moving with `nu` (BODY).
    /// `components` must be the ones given to `new` (same order). `nu` is not needed:
    /// the motion enters through the position in `eta` (see the module docs).
    /// Allocation-free.
    pub fn evaluate(
        &mut self,
        components: &[WaveComponent],
        time_s: f64,
        eta: &Vector6,
        _nu: &Vector6,
    ) -> WaveLoads {
        debug_assert_eq!(components.len(), self.prepared.len());
        let (north, east, psi) = (eta[0], eta[1], eta[5]);
        let force = &self.raos.force;
        let mut tau1 = [0.0; DOF];
        let mut p = [Complex::new(0.0, 0.0); DOF];
        let mut q = Complex::new(0.0, 0.0);
        for (c, pr) in components.iter().zip(&self.prepared) {
            let theta =
                c.omega_rad_s * time_s - (pr.kn * north + pr.ke * east) + c.phase_rad;
            let (s, co) = theta.sin_cos();
            let (ar, ai) = (c.amplitude_m * co, c.amplitude_m * s);
            let beta = c.direction_to_rad - psi;
            let x = force.interpolate_at(pr.force_freq, beta);
            for d in 0..DOF {
                tau1[d] += x[d].re * ar - x[d].im * ai;
            }
            if let Some(drift) = &self.raos.drift {
                let t = drift.interpolate_at(pr.drift_freq, beta);
                for d in 0..DOF {
                    p[d].re += t[d] * ar;
                    p[d].im += t[d] * ai;
                }
                q.re += ar;
                q.im += ai;
            }
        }
        let mut drift = Vector6::zeros();
        for d in 0..DOF {
            drift[d] = p[d].re * q.re + p[d].im * q.im;
        }
        WaveLoads {
            first_order: Vector6::from_column_slice(&tau1),
            drift,
        }
    }
}
