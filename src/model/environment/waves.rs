//! Spectra -> wave components; elevation at a point.
//!
//! The sea is a field in space and time: component k has the phase
//! theta_k = omega_k t - k_k (N cos chi_k + E sin chi_k) + eps_k, chi_k its direction of
//! travel, so a moving craft meets it at the encounter frequency (25) without being told.

use std::f64::consts::PI;

use super::spectra::{WaveSpectrum, GRAVITY_M_S2};
#[cfg(target_arch = "x86_64")]
use super::wave_loads::avx2;
use super::wave_loads::{sin_cos, LaneSum};
use crate::model::rng::Rng;

/// One harmonic component of the sea, in NED.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveComponent {
    /// Wave frequency (not encounter), rad/s.
    pub omega_rad_s: f64,
    /// Amplitude A_k, m (spreading weight included).
    pub amplitude_m: f64,
    /// Direction the component travels TOWARD, rad clockwise from North.
    pub direction_to_rad: f64,
    /// Wave number, rad/m (deep water: omega^2/g).
    pub wavenumber_rad_m: f64,
    /// Random phase epsilon_k, rad.
    pub phase_rad: f64,
}

impl WaveComponent {
    /// Phase theta_k at `time_s` and NED point (north_m, east_m).
    #[inline]
    pub fn phase_at(&self, time_s: f64, north_m: f64, east_m: f64) -> f64 {
        let (s, c) = self.direction_to_rad.sin_cos();
        self.omega_rad_s * time_s - self.wavenumber_rad_m * (north_m * c + east_m * s)
            + self.phase_rad
    }
}

/// Encounter frequency (25): omega_e = omega - omega^2 U cos(beta) / g, signed (as MSS
/// `encounter.m`); beta is the wave direction of travel relative to the heading, so beta = 0
/// is a following sea and beta = pi a head sea.
pub fn encounter_frequency(omega_rad_s: f64, speed_mps: f64, beta_rad: f64) -> f64 {
    omega_rad_s - omega_rad_s * omega_rad_s * speed_mps * beta_rad.cos() / GRAVITY_M_S2
}

/// Directional spreading D(mu) = c_s cos^(2s)(mu) for |mu| < pi/2 about the mean direction,
/// c_s = Gamma(s+1) / (sqrt(pi) Gamma(s+1/2)) so that its integral is 1 (s = 1: 2/pi cos^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spreading {
    /// Spreading exponent s >= 1 (larger = narrower).
    pub s: f64,
    /// Number of direction bins over [-pi/2, pi/2].
    pub n_directions: usize,
}

impl Spreading {
    /// D(mu), 1/rad.
    pub fn density(&self, mu_rad: f64) -> f64 {
        if mu_rad.abs() >= PI / 2.0 {
            return 0.0;
        }
        let c = super::spectra::gamma_fn(self.s + 1.0)
            / (PI.sqrt() * super::spectra::gamma_fn(self.s + 0.5));
        c * mu_rad.cos().powf(2.0 * self.s)
    }
}

/// How to turn a spectrum into components.
#[derive(Clone, Debug, PartialEq)]
pub struct SeaState {
    pub spectrum: WaveSpectrum,
    /// Mean direction the waves come FROM, rad clockwise from North.
    pub direction_from_rad: f64,
    /// Frequency bins over [omega_min, omega_max].
    pub n_frequencies: usize,
    pub omega_min_rad_s: f64,
    pub omega_max_rad_s: f64,
    /// None: long-crested (one direction).
    pub spreading: Option<Spreading>,
}

/// The wave field: components with what the hot path needs precomputed, one array per
/// quantity (so that the per-component loops vectorise).
#[derive(Clone, Debug, Default)]
pub struct WaveField {
    components: Vec<WaveComponent>,
    /// k_k cos chi_k and k_k sin chi_k, rad/m.
    k_north: Vec<f64>,
    k_east: Vec<f64>,
    omega: Vec<f64>,
    phase: Vec<f64>,
    amplitude: Vec<f64>,
}

impl WaveField {
    /// Draw the components (22) of `sea` from `rng`, with a uniform random phase each.
    ///
    /// Frequencies: the band is cut into `n_frequencies` bins of width d_omega (times
    /// `n_directions` slots each with spreading, one slot per direction in a random order,
    /// so that every component has a frequency of its own). Each component's frequency is
    /// drawn at random inside the central half of its slot: random, so the record does
    /// not repeat every 2 pi / d_omega, and never closer than half a slot to a neighbour,
    /// so a record of a few hours has the variance m0 (pairs closer than 1/T in frequency
    /// would beat more slowly than the record and bias it). Amplitude
    /// A_k = sqrt(2 S(omega_k) d_omega w_j), w_j = D(mu_j) d_mu normalised to sum to 1,
    /// all scaled by one factor (~1) so that sum A_k^2 / 2 is the band's m0 exactly.
    /// Components are ordered by direction, then frequency.
    pub fn generate(sea: &SeaState, rng: &mut Rng) -> Self {
        let n = sea.n_frequencies.max(1);
        let d_omega = (sea.omega_max_rad_s - sea.omega_min_rad_s) / n as f64;
        let mean_to = sea.direction_from_rad + PI;
        // Direction bins and their weights (summing to 1 exactly, so the variance is m0).
        let dirs: Vec<(f64, f64)> = match sea.spreading {
            None => vec![(0.0, 1.0)],
            Some(sp) => {
                let m = sp.n_directions.max(1);
                let d_mu = PI / m as f64;
                let raw: Vec<(f64, f64)> = (0..m)
                    .map(|j| {
                        let mu = -PI / 2.0 + (j as f64 + 0.5) * d_mu;
                        (mu, sp.density(mu) * d_mu)
                    })
                    .collect();
                let total: f64 = raw.iter().map(|d| d.1).sum();
                raw.into_iter().map(|(mu, w)| (mu, w / total)).collect()
            }
        };
        let m = dirs.len();
        let slot = d_omega / m as f64;
        let mut by_direction: Vec<Vec<WaveComponent>> = vec![Vec::with_capacity(n); m];
        let mut order: Vec<usize> = (0..m).collect();
        for i in 0..n {
            // Fisher-Yates: which direction takes which slot of this bin.
            for r in (1..m).rev() {
                let k = ((rng.uniform() * (r + 1) as f64) as usize).min(r);
                order.swap(r, k);
            }
            for (r, &j) in order.iter().enumerate() {
                let (mu, weight) = dirs[j];
                let s = (i * m + r) as f64;
                let omega = sea.omega_min_rad_s + (s + 0.25 + 0.5 * rng.uniform()) * slot;
                let phase = 2.0 * PI * rng.uniform();
                by_direction[j].push(WaveComponent {
                    omega_rad_s: omega,
                    amplitude_m: (2.0 * sea.spectrum.density(omega) * d_omega * weight).sqrt(),
                    direction_to_rad: wrap_pi(mean_to + mu),
                    wavenumber_rad_m: omega * omega / GRAVITY_M_S2,
                    phase_rad: phase,
                });
            }
        }
        let mut components: Vec<WaveComponent> = by_direction.into_iter().flatten().collect();
        // The random points make sum A_k^2 / 2 a Monte Carlo estimate of the band's m0
        // (a few % off with few bins on a peaked spectrum); rescale to the band's m0 by
        // Simpson's rule, so the realised sea has the spectrum's variance for any N.
        let carried: f64 = components.iter().map(|c| 0.5 * c.amplitude_m.powi(2)).sum();
        let m0 = band_variance(&sea.spectrum, sea.omega_min_rad_s, sea.omega_max_rad_s);
        if carried > 0.0 && m0 > 0.0 {
            let scale = (m0 / carried).sqrt();
            for c in &mut components {
                c.amplitude_m *= scale;
            }
        }
        Self::from_components(components)
    }

    /// A field from given components (e.g. a regular wave for a test).
    pub fn from_components(components: Vec<WaveComponent>) -> Self {
        let k_north = components
            .iter()
            .map(|c| c.wavenumber_rad_m * c.direction_to_rad.cos())
            .collect();
        let k_east = components
            .iter()
            .map(|c| c.wavenumber_rad_m * c.direction_to_rad.sin())
            .collect();
        Self {
            omega: components.iter().map(|c| c.omega_rad_s).collect(),
            phase: components.iter().map(|c| c.phase_rad).collect(),
            amplitude: components.iter().map(|c| c.amplitude_m).collect(),
            components,
            k_north,
            k_east,
        }
    }

    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// Elevation zeta = sum A_k cos(theta_k) at `time_s` and NED (north_m, east_m), m, up.
    /// `lane_sum` of the real parts of `phasors_into`, bit for bit (the same arithmetic).
    #[inline]
    pub fn elevation(&self, time_s: f64, north_m: f64, east_m: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU has AVX2 (detected at run time).
            return unsafe { self.elevation_avx2(time_s, north_m, east_m) };
        }
        self.elevation_portable(time_s, north_m, east_m)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn elevation_avx2(&self, time_s: f64, north_m: f64, east_m: f64) -> f64 {
        self.elevation_portable(time_s, north_m, east_m)
    }

    #[inline(always)]
    pub(crate) fn elevation_portable(&self, time_s: f64, north_m: f64, east_m: f64) -> f64 {
        // Blocks of cosines (a loop that vectorises), summed as `lane_sum` sums.
        const BLOCK: usize = 64;
        let n = self.components.len();
        let (omega, phase, amp) = (&self.omega[..n], &self.phase[..n], &self.amplitude[..n]);
        let (kn, ke) = (&self.k_north[..n], &self.k_east[..n]);
        let mut sum = LaneSum::default();
        let mut block = [0.0; BLOCK];
        let mut start = 0;
        while start < n {
            let m = BLOCK.min(n - start);
            for (j, x) in block[..m].iter_mut().enumerate() {
                let k = start + j;
                let theta = omega[k] * time_s - (kn[k] * north_m + ke[k] * east_m) + phase[k];
                *x = amp[k] * sin_cos(theta).1;
            }
            sum.add(&block[..m]);
            start += m;
        }
        sum.total()
    }

    /// The phasors A_k e^{i theta_k} at `time_s` and NED (north_m, east_m): real parts into
    /// `re`, imaginary into `im` (each as long as the components), in the components' order.
    /// The same values on every CPU (a wider SIMD level runs the same operations).
    #[inline]
    pub fn phasors_into(
        &self,
        time_s: f64,
        north_m: f64,
        east_m: f64,
        re: &mut [f64],
        im: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU has AVX2 (detected at run time).
            return unsafe { self.phasors_avx2(time_s, north_m, east_m, re, im) };
        }
        self.phasors_portable(time_s, north_m, east_m, re, im)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn phasors_avx2(&self, time_s: f64, north_m: f64, east_m: f64, re: &mut [f64], im: &mut [f64]) {
        self.phasors_portable(time_s, north_m, east_m, re, im)
    }

    #[inline(always)]
    pub(crate) fn phasors_portable(
        &self,
        time_s: f64,
        north_m: f64,
        east_m: f64,
        re: &mut [f64],
        im: &mut [f64],
    ) {
        let n = self.components.len();
        let (omega, phase, amp) = (&self.omega[..n], &self.phase[..n], &self.amplitude[..n]);
        let (kn, ke) = (&self.k_north[..n], &self.k_east[..n]);
        let (re, im) = (&mut re[..n], &mut im[..n]);
        for k in 0..n {
            let theta = omega[k] * time_s - (kn[k] * north_m + ke[k] * east_m) + phase[k];
            let (s, c) = sin_cos(theta);
            re[k] = amp[k] * c;
            im[k] = amp[k] * s;
        }
    }

    /// The variance the components carry, sum A_k^2 / 2, m^2.
    pub fn variance_m2(&self) -> f64 {
        self.components
            .iter()
            .map(|c| 0.5 * c.amplitude_m * c.amplitude_m)
            .sum()
    }
}

/// The integral of S over [lo, hi], m^2 (composite Simpson, 4000 panels).
pub fn band_variance(spectrum: &WaveSpectrum, lo: f64, hi: f64) -> f64 {
    let n = 4000;
    let h = (hi - lo) / n as f64;
    let mut acc = spectrum.density(lo) + spectrum.density(hi);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        acc += w * spectrum.density(lo + i as f64 * h);
    }
    acc * h / 3.0
}

/// Wrap an angle into (-pi, pi].
pub fn wrap_pi(a: f64) -> f64 {
    let mut x = (a + PI).rem_euclid(2.0 * PI) - PI;
    if x <= -PI {
        x += 2.0 * PI;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitudes_are_sqrt_2_s_d_omega_and_frequencies_stay_apart() {
        let sea = SeaState {
            spectrum: WaveSpectrum::jonswap(3.0, 0.7, 3.3).unwrap(),
            direction_from_rad: 0.5,
            n_frequencies: 200,
            omega_min_rad_s: 0.4,
            omega_max_rad_s: 2.4,
            spreading: None,
        };
        let field = WaveField::generate(&sea, &mut Rng::new(11));
        let d_omega = 2.0 / 200.0;
        let c = field.components();
        assert_eq!(c.len(), 200);
        let ratio0 =
            c[100].amplitude_m / (2.0 * sea.spectrum.density(c[100].omega_rad_s) * d_omega).sqrt();
        assert!(
            (ratio0 - 1.0).abs() < 0.02,
            "the variance rescaling is a small correction: {ratio0}"
        );
        for (i, k) in c.iter().enumerate() {
            let a = (2.0 * sea.spectrum.density(k.omega_rad_s) * d_omega).sqrt();
            assert!(
                (k.amplitude_m - ratio0 * a).abs() <= 1e-12 * (1.0 + a),
                "component {i}"
            );
            let lo = 0.4 + i as f64 * d_omega;
            assert!(k.omega_rad_s >= lo + 0.25 * d_omega && k.omega_rad_s <= lo + 0.75 * d_omega);
            assert!((k.direction_to_rad - wrap_pi(0.5 + PI)).abs() < 1e-12);
            assert!((k.wavenumber_rad_m - k.omega_rad_s.powi(2) / GRAVITY_M_S2).abs() < 1e-15);
        }
        let m0 = band_variance(&sea.spectrum, 0.4, 2.4);
        assert!((field.variance_m2() / m0 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn spreading_integrates_to_one() {
        for s in [1.0, 2.0, 3.5, 10.0] {
            let sp = Spreading { s, n_directions: 1 };
            let n = 20000;
            let h = PI / n as f64;
            let total: f64 = (0..n)
                .map(|i| sp.density(-PI / 2.0 + (i as f64 + 0.5) * h) * h)
                .sum();
            assert!((total - 1.0).abs() < 1e-6, "s = {s}: {total}");
        }
        let sp = Spreading {
            s: 1.0,
            n_directions: 1,
        };
        assert!((sp.density(0.3) - 2.0 / PI * 0.3f64.cos().powi(2)).abs() < 1e-14);
    }

    #[test]
    fn a_moving_point_meets_a_regular_wave_at_the_encounter_frequency() {
        // A regular wave travelling East; a point moving at U with heading psi.
        let omega = 0.8;
        let wave = WaveField::from_components(vec![WaveComponent {
            omega_rad_s: omega,
            amplitude_m: 1.0,
            direction_to_rad: PI / 2.0,
            wavenumber_rad_m: omega * omega / GRAVITY_M_S2,
            phase_rad: 0.3,
        }]);
        let (u, psi) = (6.0, 0.4);
        let beta = PI / 2.0 - psi;
        let we = encounter_frequency(omega, u, beta);
        let c = &wave.components()[0];
        let at = |t: f64| c.phase_at(t, u * t * psi.cos(), u * t * psi.sin());
        let rate = (at(10.0) - at(0.0)) / 10.0;
        assert!((rate - we).abs() < 1e-12);
        assert!(we < omega, "a following component is met more slowly");
        let zeta = wave.elevation(3.0, u * 3.0 * psi.cos(), u * 3.0 * psi.sin());
        assert!((zeta - at(3.0).cos()).abs() < 1e-12);
    }
}
