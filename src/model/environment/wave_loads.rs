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

use super::rao::{VesselRaos, DOF};
use super::waves::WaveComponent;
use crate::model::Vector6;

/// Wave loads at one instant, BODY at CO, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveLoads {
    pub first_order: Vector6,
    /// Mean plus slowly varying (Newman) drift.
    pub drift: Vector6,
}

/// One component's loads per unit amplitude at one tabulated heading, already
/// interpolated in frequency.
/// Real and imaginary parts apart, so the per-DOF loops vectorise.
#[derive(Clone, Copy, Debug, Default)]
struct HeadingPoint {
    force_re: [f64; DOF],
    force_im: [f64; DOF],
    drift: [f64; DOF],
}

/// What depends on one component only (fixed for a sea state).
#[derive(Clone, Copy, Debug, Default)]
struct Prepared {
    /// k cos chi and k sin chi, rad/m: the spatial phase is kn * N + ke * E.
    kn: f64,
    ke: f64,
    /// Index into the sea's distinct directions.
    direction: usize,
}

/// Heading cell of one direction at the current psi: (j0, j1, weight of j1).
type HeadingCell = (usize, usize, f64);

/// A vessel's RAOs prepared for one sea (one set of components).
///
/// `new` interpolates the tables in frequency once per component, on the force table's
/// headings (a drift table on other headings is resampled there), so that `evaluate`
/// only interpolates between two headings per component.
#[derive(Clone, Debug)]
pub struct WaveLoadModel {
    raos: Arc<VesselRaos>,
    prepared: Vec<Prepared>,
    /// `rows[k * n_headings + j]`: component k at heading j.
    rows: Vec<HeadingPoint>,
    has_drift: bool,
    /// Scratch for A_k e^{i theta_k} (allocated once, in `new`).
    phasors: Vec<(f64, f64)>,
    /// The distinct directions of the sea (rad, toward) and their heading cells: a sea
    /// of N frequencies x M directions needs M heading look-ups per step, not N M.
    directions: Vec<f64>,
    cells: Vec<HeadingCell>,
}

impl WaveLoadModel {
    pub fn new(raos: Arc<VesselRaos>, components: &[WaveComponent]) -> Self {
        // Empty tables (`VesselRaos::default()`) give no loads.
        let heads: &[f64] = if raos.force.is_empty() {
            &[]
        } else {
            &raos.force.headings_rad
        };
        let mut rows = Vec::with_capacity(components.len() * heads.len());
        let mut directions: Vec<f64> = Vec::new();
        let prepared = components
            .iter()
            .map(|c| {
                let fw = raos.force.frequency_weight(c.omega_rad_s);
                for &b in heads {
                    let x = raos.force.interpolate_at(fw, b);
                    rows.push(HeadingPoint {
                        force_re: x.map(|v| v.re),
                        force_im: x.map(|v| v.im),
                        drift: raos
                            .drift
                            .as_ref()
                            .map(|d| d.interpolate(c.omega_rad_s, b))
                            .unwrap_or_default(),
                    });
                }
                let (s, co) = c.direction_to_rad.sin_cos();
                let direction = match directions.iter().position(|d| *d == c.direction_to_rad) {
                    Some(i) => i,
                    None => {
                        directions.push(c.direction_to_rad);
                        directions.len() - 1
                    }
                };
                Prepared {
                    kn: c.wavenumber_rad_m * co,
                    ke: c.wavenumber_rad_m * s,
                    direction,
                }
            })
            .collect();
        let has_drift = raos.drift.as_ref().is_some_and(|d| !d.is_empty());
        Self {
            raos,
            prepared,
            rows,
            has_drift,
            phasors: vec![(0.0, 0.0); components.len()],
            cells: vec![(0, 0, 0.0); directions.len()],
            directions,
        }
    }

    /// The tables this model uses.
    pub fn raos(&self) -> &Arc<VesselRaos> {
        &self.raos
    }

    /// Loads at `time_s` on a craft at `eta` (NED, rad) moving with `nu` (BODY).
    /// `components` must be the ones given to `new` (same order). `nu` is not needed:
    /// the motion enters through the position in `eta` (see the module docs).
    /// Allocation-free.
    // Several per-DOF arrays advance in lockstep: indexing reads clearer than zips.
    #[allow(clippy::needless_range_loop)]
    pub fn evaluate(
        &mut self,
        components: &[WaveComponent],
        time_s: f64,
        eta: &Vector6,
        _nu: &Vector6,
    ) -> WaveLoads {
        debug_assert_eq!(components.len(), self.prepared.len());
        if self.rows.is_empty() {
            return WaveLoads::default();
        }
        let (north, east, psi) = (eta[0], eta[1], eta[5]);
        let table = &self.raos.force;
        let nh = table.headings_rad.len();
        let mut tau1 = [0.0; DOF];
        let (mut p_re, mut p_im) = ([0.0; DOF], [0.0; DOF]);
        let (mut q_re, mut q_im) = (0.0, 0.0);
        // Phases first, in a loop the compiler can vectorise.
        for ((c, pr), ph) in components.iter().zip(&self.prepared).zip(&mut self.phasors) {
            let theta = c.omega_rad_s * time_s - (pr.kn * north + pr.ke * east) + c.phase_rad;
            let (s, co) = sin_cos(theta);
            *ph = (c.amplitude_m * co, c.amplitude_m * s);
        }
        for (cell, chi) in self.cells.iter_mut().zip(&self.directions) {
            *cell = table.heading_weight(chi - psi);
        }
        for (k, (pr, &(ar, ai))) in self.prepared.iter().zip(&self.phasors).enumerate() {
            let (j0, j1, v) = self.cells[pr.direction];
            let (a, b) = (&self.rows[k * nh + j0], &self.rows[k * nh + j1]);
            // The heading weights go on the phasor A e^{i theta}: Re{X a} with
            // X = (1 - v) X_a + v X_b.
            let (ua_r, ua_i, vb_r, vb_i) = ((1.0 - v) * ar, (1.0 - v) * ai, v * ar, v * ai);
            for d in 0..DOF {
                tau1[d] += a.force_re[d] * ua_r - a.force_im[d] * ua_i + b.force_re[d] * vb_r
                    - b.force_im[d] * vb_i;
            }
            if self.has_drift {
                for d in 0..DOF {
                    p_re[d] += a.drift[d] * ua_r + b.drift[d] * vb_r;
                    p_im[d] += a.drift[d] * ua_i + b.drift[d] * vb_i;
                }
                q_re += ar;
                q_im += ai;
            }
        }
        let mut drift = Vector6::zeros();
        for d in 0..DOF {
            drift[d] = p_re[d] * q_re + p_im[d] * q_im;
        }
        WaveLoads {
            first_order: Vector6::from_column_slice(&tau1),
            drift,
        }
    }
}

/// sin and cos of `x` together, branch-free so that the phase loop vectorises (the phase
/// of every component is needed at every step). x = n pi/2 + r, |r| <= pi/4, with pi/2
/// split into a 33-bit head (exact times n < 2^20, i.e. |x| < 1.6e6; beyond, the error
/// grows like |x| 1e-22, far below the rounding of omega t itself) and a tail; then the
/// Taylor series of sin r and cos r to r^15 and r^16 (truncation below 5e-17).
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    const PIO2_HI: f64 = 1.570_796_326_734_125_6; // pi/2 to 33 bits
    const PIO2_LO: f64 = 6.077_100_506_506_192e-11; // pi/2 - PIO2_HI
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: adding it rounds to an integer
    const S: [f64; 7] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5_040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
    ];
    const C: [f64; 8] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
    ];
    let n = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = (x - n * PIO2_HI) - n * PIO2_LO;
    let z = r * r;
    let ps = S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * (S[5] + z * S[6])))));
    let sr = r + r * z * ps;
    let pc = C[0]
        + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * (C[5] + z * (C[6] + z * C[7]))))));
    let cr = 1.0 + z * pc;
    // Quadrant q = n mod 4: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr).
    let q = (n as i64) & 3;
    let odd = (q & 1) as f64;
    let (s0, c0) = (sr + odd * (cr - sr), cr + odd * (sr - cr));
    let sign_s = 1.0 - (q & 2) as f64;
    let sign_c = 1.0 - ((q + 1) & 2) as f64;
    (sign_s * s0, sign_c * c0)
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn fast_sin_cos_agrees_with_libm() {
        let mut worst: f64 = 0.0;
        let mut x = -2.0e6;
        while x < 2.0e6 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 12.345_678_9;
        }
        for i in 0..100_000 {
            let x = -20.0 + i as f64 * 4e-4;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 1e-15, "worst {worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn empty_tables_give_no_loads() {
        use super::*;
        let c = WaveComponent {
            omega_rad_s: 0.8,
            amplitude_m: 1.0,
            direction_to_rad: 1.0,
            wavenumber_rad_m: 0.065,
            phase_rad: 0.0,
        };
        let mut m = WaveLoadModel::new(Arc::new(VesselRaos::default()), &[c]);
        let l = m.evaluate(&[c], 3.0, &Vector6::zeros(), &Vector6::zeros());
        assert_eq!(l, WaveLoads::default());
    }
}
