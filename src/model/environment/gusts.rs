//! Wind gusts: a gust spectrum (Harris or NORSOK) realised as a seeded sum of harmonics
//! u_g(t) = sum_i sqrt(2 S(f_i) df_i) cos(2 pi f_i t + phi_i), along the mean wind.
//!
//! Spectra are one-sided in f (Hz), m^2/s^2/Hz, for the
//! 10-minute / 1-hour mean wind speed U10 at 10 m (DNV-RP-C205 Sec. 2.3).

use std::f64::consts::PI;

use crate::model::rng::Rng;

/// A gust spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GustSpectrum {
    /// Harris (1971): S(f) = 4 kappa L U10 / (2 + (f L / U10)^2)^(5/6).
    Harris {
        length_scale_m: f64,
        surface_drag_coefficient: f64,
    },
    /// NORSOK N-003 (Andersen & Lovseth): S(f) = 320 (U0/10)^2 (z/10)^0.45 / (1 + x^n)^(5/(3n)),
    /// x = 172 f (z/10)^(2/3) (U0/10)^-0.75, n = 0.468, here at z = 10 m.
    Norsok,
}

impl GustSpectrum {
    /// S(f) in m^2/s^2/Hz for the mean wind speed `u10_mps` at 10 m.
    pub fn density(&self, f_hz: f64, u10_mps: f64) -> f64 {
        if u10_mps <= 0.0 || f_hz < 0.0 {
            return 0.0;
        }
        match *self {
            Self::Harris {
                length_scale_m: l,
                surface_drag_coefficient: kappa,
            } => {
                let x = f_hz * l / u10_mps;
                4.0 * kappa * l * u10_mps / (2.0 + x * x).powf(5.0 / 6.0)
            }
            Self::Norsok => {
                const N: f64 = 0.468;
                let x = 172.0 * f_hz * (u10_mps / 10.0).powf(-0.75);
                320.0 * (u10_mps / 10.0).powi(2) / (1.0 + x.powf(N)).powf(5.0 / (3.0 * N))
            }
        }
    }
}

/// The gust realisation: amplitudes, angular frequencies and phases.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GustField {
    amplitude_mps: Vec<f64>,
    omega_rad_s: Vec<f64>,
    phase_rad: Vec<f64>,
}

impl GustField {
    /// `n` harmonics in log-spaced bins over [f_min, f_max] Hz (wind spectra span decades),
    /// each at a random frequency inside its bin with a random phase.
    pub fn generate(
        spectrum: &GustSpectrum,
        u10_mps: f64,
        n: usize,
        f_min_hz: f64,
        f_max_hz: f64,
        rng: &mut Rng,
    ) -> Self {
        let n = n.max(1);
        let ratio = (f_max_hz / f_min_hz).powf(1.0 / n as f64);
        let mut out = Self::default();
        for i in 0..n {
            let lo = f_min_hz * ratio.powi(i as i32);
            let hi = lo * ratio;
            let f = rng.uniform_in(lo, hi);
            let phase = 2.0 * PI * rng.uniform();
            out.amplitude_mps
                .push((2.0 * spectrum.density(f, u10_mps) * (hi - lo)).sqrt());
            out.omega_rad_s.push(2.0 * PI * f);
            out.phase_rad.push(phase);
        }
        out
    }

    /// Gust speed along the mean wind at `time_s`, m/s.
    #[inline]
    pub fn speed_mps(&self, time_s: f64) -> f64 {
        let mut u = 0.0;
        for ((a, w), p) in self
            .amplitude_mps
            .iter()
            .zip(&self.omega_rad_s)
            .zip(&self.phase_rad)
        {
            u += a * (w * time_s + p).cos();
        }
        u
    }

    /// The variance the harmonics carry, sum a^2 / 2, m^2/s^2.
    pub fn variance(&self) -> f64 {
        self.amplitude_mps.iter().map(|a| 0.5 * a * a).sum()
    }
}
