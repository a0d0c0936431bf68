//! Wave spectra S(omega), one-sided, in m^2 s (Fossen 2021, Sec. 10.2; eq. (21)).
//!
//! Pure functions of omega (rad/s); parameters are
//! checked by the constructors, so a built `WaveSpectrum` is always physical.

use std::f64::consts::PI;

/// Acceleration of gravity used by the wave models, m/s^2 (the value MSS uses).
pub const GRAVITY_M_S2: f64 = 9.81;

/// A one-sided wave spectrum.
#[derive(Clone, Debug, PartialEq)]
pub enum WaveSpectrum {
    /// S = A omega^-5 exp(-B omega^-4): Pierson-Moskowitz and the ITTC/modified PM forms.
    Bretschneider { a: f64, b: f64 },
    /// JONSWAP with the DNV normalisation (1 - 0.287 ln gamma) so that 4 sqrt(m0) = Hs.
    Jonswap {
        hs_m: f64,
        omega_peak_rad_s: f64,
        gamma: f64,
    },
    /// Torsethaugen (1996) two-peaked spectrum: wind sea plus swell.
    Torsethaugen(Torsethaugen),
    /// The original JONSWAP of a fetch-limited sea (Hasselmann et al. 1973), gamma = 3.3:
    /// S = alpha g^2 omega^-5 exp(-1.25 (w0/omega)^4) 3.3^r.
    JonswapFetch { alpha: f64, omega_peak_rad_s: f64 },
}

/// Why a spectrum's parameters were refused.
pub type SpectrumError = String;

fn positive(name: &str, x: f64) -> Result<(), SpectrumError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} must be a finite number > 0, got {x}"))
    }
}

/// Peak periods outside this range are not wind-generated gravity waves.
const TP_MAX_S: f64 = 30.0;

/// A sea steeper than the breaking limit 2 pi Hs / (g Tp^2) <= 1/15 (DNV-RP-C205) cannot exist.
fn check_steepness(hs_m: f64, tp_s: f64, what: &str) -> Result<(), SpectrumError> {
    let tp_min = (15.0 * 2.0 * PI * hs_m / GRAVITY_M_S2).sqrt();
    if tp_s < tp_min {
        return Err(format!(
            "{what} gives a peak period of {tp_s:.3} s, shorter than the breaking limit \
             sqrt(30 pi Hs / g) = {tp_min:.3} s for Hs = {hs_m} m (steepness above 1/15)"
        ));
    }
    if tp_s > TP_MAX_S {
        return Err(format!(
            "{what} gives a peak period of {tp_s:.3} s, above {TP_MAX_S} s (not a wind sea or swell)"
        ));
    }
    Ok(())
}

impl WaveSpectrum {
    /// Pierson-Moskowitz from the mean wind speed at 20 m: A = 8.1e-3 g^2, B = 0.74 (g/V20)^4.
    pub fn pierson_moskowitz(wind_speed_20m_mps: f64) -> Result<Self, SpectrumError> {
        positive("the wind speed at 20 m", wind_speed_20m_mps)?;
        let g = GRAVITY_M_S2;
        Ok(Self::Bretschneider {
            a: 8.1e-3 * g * g,
            b: 0.74 * (g / wind_speed_20m_mps).powi(4),
        })
    }

    /// ITTC / modified PM from Hs and the modal (peak) period T0: A = 487 Hs^2/T0^4, B = 1949/T0^4.
    pub fn ittc_t0(hs_m: f64, t0_s: f64) -> Result<Self, SpectrumError> {
        Self::ittc(hs_m, t0_s, 487.0, 1949.0, 1.0, "the modal period T0")
    }

    /// ITTC / modified PM from Hs and the mean period T1 = 2 pi m0/m1: A = 173, B = 691.
    pub fn ittc_t1(hs_m: f64, t1_s: f64) -> Result<Self, SpectrumError> {
        // T0 = T1 / 0.772 for this spectrum shape (Fossen 2021, Table 10.x: T1 = 0.772 T0).
        Self::ittc(hs_m, t1_s, 173.0, 691.0, 1.0 / 0.772, "the mean period T1")
    }

    /// ITTC / modified PM from Hs and the zero-crossing period Tz: A = 123, B = 495.
    pub fn ittc_tz(hs_m: f64, tz_s: f64) -> Result<Self, SpectrumError> {
        Self::ittc(
            hs_m,
            tz_s,
            123.0,
            495.0,
            1.0 / 0.710,
            "the zero-crossing period Tz",
        )
    }

    fn ittc(
        hs_m: f64,
        t_s: f64,
        ca: f64,
        cb: f64,
        to_peak: f64,
        what: &str,
    ) -> Result<Self, SpectrumError> {
        positive("Hs", hs_m)?;
        positive(what, t_s)?;
        check_steepness(hs_m, t_s * to_peak, what)?;
        let t4 = t_s.powi(4);
        Ok(Self::Bretschneider {
            a: ca * hs_m * hs_m / t4,
            b: cb / t4,
        })
    }

    /// JONSWAP from Hs, the peak frequency omega0 and the peak enhancement gamma in [1, 7].
    /// DNV-RP-C205 recommends 3.6 <= Tp/sqrt(Hs) <= 5; steeper seas (omega0 sqrt(Hs) > 1.75,
    /// the limit MSS enforces) are refused, longer ones accepted.
    pub fn jonswap(hs_m: f64, omega_peak_rad_s: f64, gamma: f64) -> Result<Self, SpectrumError> {
        positive("Hs", hs_m)?;
        positive("the peak frequency", omega_peak_rad_s)?;
        if !(1.0..=7.0).contains(&gamma) {
            return Err(format!(
                "the JONSWAP peak enhancement gamma must lie in [1, 7], got {gamma}"
            ));
        }
        let tp = 2.0 * PI / omega_peak_rad_s;
        if omega_peak_rad_s * hs_m.sqrt() > 1.75 {
            return Err(format!(
                "JONSWAP is valid for omega0 sqrt(Hs) <= 1.75 (Tp/sqrt(Hs) >= 3.59, DNV-RP-C205); \
                 Tp = {tp:.3} s with Hs = {hs_m} m gives {:.3}",
                omega_peak_rad_s * hs_m.sqrt()
            ));
        }
        check_steepness(hs_m, tp, "the peak period")?;
        Ok(Self::Jonswap {
            hs_m,
            omega_peak_rad_s,
            gamma,
        })
    }

    /// JONSWAP from the wind speed at 10 m and the fetch: x = g F / U10^2,
    /// f0 = 3.5 (g / U10) x^-0.33 Hz, alpha = 0.076 x^-0.22.
    pub fn jonswap_fetch(wind_speed_10m_mps: f64, fetch_m: f64) -> Result<Self, SpectrumError> {
        positive("the wind speed at 10 m", wind_speed_10m_mps)?;
        positive("the fetch", fetch_m)?;
        let g = GRAVITY_M_S2;
        let x = g * fetch_m / (wind_speed_10m_mps * wind_speed_10m_mps);
        // The fit holds for fetch-limited seas; beyond x ~ 2.2e4 the sea is fully developed (PM).
        if !(1.0..=2.2e4).contains(&x) {
            return Err(format!(
                "the dimensionless fetch g F / U10^2 = {x:.1} lies outside the JONSWAP fit \
                 [1, 22000] (beyond it the sea is fully developed: use pierson_moskowitz)"
            ));
        }
        Ok(Self::JonswapFetch {
            alpha: 0.076 * x.powf(-0.22),
            omega_peak_rad_s: 2.0 * PI * 3.5 * (g / wind_speed_10m_mps) * x.powf(-0.33),
        })
    }

    /// Torsethaugen from Hs and the peak frequency omega0 (either peak may dominate).
    pub fn torsethaugen(hs_m: f64, omega_peak_rad_s: f64) -> Result<Self, SpectrumError> {
        positive("Hs", hs_m)?;
        positive("the peak frequency", omega_peak_rad_s)?;
        let tp = 2.0 * PI / omega_peak_rad_s;
        check_steepness(hs_m, tp, "the peak period")?;
        if tp > TORSETHAUGEN_TU_S {
            return Err(format!(
                "Torsethaugen is fitted for peak periods up to {TORSETHAUGEN_TU_S} s, got {tp:.3} s"
            ));
        }
        Ok(Self::Torsethaugen(Torsethaugen::new(hs_m, tp)?))
    }

    /// Spectral density at omega (rad/s), m^2 s. Zero for omega <= 0.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        match *self {
            Self::Bretschneider { a, b } => a * omega.powi(-5) * (-b * omega.powi(-4)).exp(),
            Self::Jonswap {
                hs_m,
                omega_peak_rad_s: w0,
                gamma,
            } => {
                let pm = 5.0 / 16.0
                    * hs_m
                    * hs_m
                    * w0.powi(4)
                    * omega.powi(-5)
                    * (-1.25 * (w0 / omega).powi(4)).exp();
                let sigma = if omega < w0 { 0.07 } else { 0.09 };
                let r = (-(omega - w0).powi(2) / (2.0 * (sigma * w0).powi(2))).exp();
                (1.0 - 0.287 * gamma.ln()) * pm * gamma.powf(r)
            }
            Self::Torsethaugen(ref t) => t.density(omega),
            Self::JonswapFetch {
                alpha,
                omega_peak_rad_s: w0,
            } => {
                let g = GRAVITY_M_S2;
                let sigma = if omega < w0 { 0.07 } else { 0.09 };
                let r = (-(omega - w0).powi(2) / (2.0 * (sigma * w0).powi(2))).exp();
                alpha
                    * g
                    * g
                    * omega.powi(-5)
                    * (-1.25 * (w0 / omega).powi(4)).exp()
                    * 3.3f64.powf(r)
            }
        }
    }

    /// The frequency of the (main) peak, rad/s.
    pub fn peak_frequency(&self) -> f64 {
        match *self {
            // dS/domega = 0 at omega^4 = 4B/5.
            Self::Bretschneider { b, .. } => (0.8 * b).powf(0.25),
            Self::Jonswap {
                omega_peak_rad_s, ..
            } => omega_peak_rad_s,
            Self::Torsethaugen(ref t) => 2.0 * PI / t.tp_s,
            Self::JonswapFetch {
                omega_peak_rad_s, ..
            } => omega_peak_rad_s,
        }
    }

    /// A frequency band [lo, hi] holding all but ~0.3% of the variance (lower 0.1%, upper
    /// 0.2%), found numerically so that two-peaked spectra are covered too.
    pub fn energy_band(&self) -> (f64, f64) {
        let wp = self.peak_frequency();
        let (lo, hi, n) = (0.05 * wp, 12.0 * wp, 6000usize);
        let h = (hi - lo) / n as f64;
        let mut cum = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        cum.push(0.0);
        for i in 0..n {
            let (a, b) = (lo + i as f64 * h, lo + (i + 1) as f64 * h);
            acc += 0.5 * (self.density(a) + self.density(b)) * h;
            cum.push(acc);
        }
        // The omega^-5 tail beyond `hi`: integral of S ~ S(hi) hi / 4.
        let total = acc + self.density(hi) * hi / 4.0;
        let find = |q: f64| {
            let idx = cum.iter().position(|&c| c >= q * total).unwrap_or(n);
            lo + idx as f64 * h
        };
        (find(0.001).max(1e-3), find(0.998))
    }
}

/// Torsethaugen's upper limit of the swell peak period, s.
const TORSETHAUGEN_TU_S: f64 = 25.0;

/// Torsethaugen (1996) spectrum, its two peaks prepared from (Hs, Tp). Parameter names
/// follow the Norsk Hydro / SINTEF report STF22 A96204 (as in MSS torsetSpectrum.m).
#[derive(Clone, Debug, PartialEq)]
pub struct Torsethaugen {
    pub hs_m: f64,
    pub tp_s: f64,
    wind: TorsethaugenPeak,
    swell: TorsethaugenPeak,
}

/// One peak: S(f) = g0 A_gamma f_n^-n exp(-(n/m) f_n^-m) gamma^exp(...) Tp Hs^2 / 16, f_n = f Tp.
#[derive(Clone, Debug, PartialEq)]
struct TorsethaugenPeak {
    hs_m: f64,
    tp_s: f64,
    gamma: f64,
    n: f64,
    m: f64,
    /// g0 * A_gamma, the normalisation that makes the peak's variance Hs^2/16.
    scale: f64,
}

impl TorsethaugenPeak {
    fn new(hs_m: f64, tp_s: f64, gamma: f64, n: f64, m: f64) -> Result<Self, SpectrumError> {
        if hs_m <= 0.0 {
            // The other peak carries all the energy (Tp exactly at the wind/swell divide).
            return Ok(Self {
                hs_m: 0.0,
                tp_s: 1.0,
                gamma: 1.0,
                n,
                m,
                scale: 0.0,
            });
        }
        let g_arg = (n - 1.0) / m;
        // g0 = m (n/m)^((n-1)/m) / Gamma((n-1)/m).
        let g0 = m * (n / m).powf(g_arg) / gamma_fn(g_arg);
        // A_gamma = (1 + f1 ln(gamma)^f2) / gamma, fitted functions of n and m.
        let b1 = 2.0 * m.powf(0.28) - 5.3;
        let c1 = -1.45 * m.powf(0.1) + 0.96;
        let a2 = 2.2 / m.powf(3.3) + 0.57;
        let b2 = -0.58 * m.powf(0.37) + 0.53;
        let c2 = -1.04 / m.powf(1.9) + 0.94;
        let f1 = 4.1 * (n - b1).powf(c1);
        let f2 = a2 * n.powf(b2) + c2;
        let a_gamma = (1.0 + f1 * gamma.ln().powf(f2)) / gamma;
        let scale = g0 * a_gamma;
        if !(scale.is_finite() && scale > 0.0 && tp_s.is_finite() && tp_s > 0.0) {
            return Err(format!(
                "Torsethaugen parameters outside the model's validity (Hs = {hs_m} m, Tp = {tp_s} s)"
            ));
        }
        Ok(Self {
            hs_m,
            tp_s,
            gamma,
            n,
            m,
            scale,
        })
    }

    /// S(omega) in m^2 s: the report's S(f) (m^2/Hz) divided by 2 pi.
    fn density(&self, omega: f64) -> f64 {
        if self.hs_m <= 0.0 {
            return 0.0;
        }
        let fnorm = omega / (2.0 * PI) * self.tp_s;
        let sigma2 = if fnorm < 1.0 {
            2.0 * 0.07 * 0.07
        } else {
            2.0 * 0.09 * 0.09
        };
        let shape = fnorm.powf(-self.n) * (-(self.n / self.m) * fnorm.powf(-self.m)).exp();
        let peak = self.gamma.powf((-(fnorm - 1.0).powi(2) / sigma2).exp());
        self.scale * shape * peak * self.tp_s * self.hs_m * self.hs_m / 16.0 / (2.0 * PI)
    }
}

impl Torsethaugen {
    fn new(hs: f64, tp: f64) -> Result<Self, SpectrumError> {
        let g = GRAVITY_M_S2;
        let (af, ae, au, a10, a1) = (6.6, 2.0, TORSETHAUGEN_TU_S, 0.7, 0.5);
        let (kg, kg0, kg1, r, k0, k00, m0, b1) = (35.0, 3.5, 1.0, 0.857, 0.5, 3.2, 4.0, 2.0);
        let (a20, a2, a3, s0, s1, b2, b3) = (0.6, 0.3, 6.0, 0.08, 3.0, 0.7, 3.0);
        // The period that separates wind-sea-dominated from swell-dominated seas.
        let tf = af * hs.cbrt();
        let n = k0 * hs.sqrt() + k00;
        let (wind, swell) = if tp < tf {
            // Wind sea dominates; the swell peak sits at tf + b1.
            let tl = ae * hs.sqrt();
            let eps = (tf - tp) / (tf - tl);
            let rpw = (1.0 - a10) * (-(eps / a1).powi(2)).exp() + a10;
            let hsw = rpw * hs;
            let hss = (1.0 - rpw * rpw).sqrt() * hs;
            let sp = 2.0 * PI / g * hsw / (tp * tp);
            let gammaw = kg * (1.0 + kg0 * (-hs / kg1).exp()) * sp.powf(r);
            (
                TorsethaugenPeak::new(hsw, tp, gammaw, n, m0)?,
                TorsethaugenPeak::new(hss, tf + b1, 1.0, n, m0.max(1.0))?,
            )
        } else {
            // Swell dominates; the wind sea's period follows from its steepness s4.
            let epsu = (tp - tf) / (au - tf);
            let rps = (1.0 - a20) * (-(epsu / a2).powi(2)).exp() + a20;
            let hss = rps * hs;
            let hsw = (1.0 - rps * rps).sqrt() * hs;
            let mw = m0 * (1.0 - b2 * (-hs / b3).exp());
            let s4 = s0 * (1.0 - (-hs / s1).exp());
            let g0w = {
                let ga = (n - 1.0) / mw;
                mw * (n / mw).powf(ga) / gamma_fn(ga)
            };
            let tpw = (g0w * hsw * hsw / (16.0 * s4 * 0.4f64.powf(n))).powf(1.0 / (n - 1.0));
            let sf = 2.0 * PI / g * hs / (tf * tf);
            let gamma_f = kg * (1.0 + kg0 * (-hs / kg1).exp()) * sf.powf(r);
            let gammas = gamma_f * (1.0 + a3 * epsu);
            (
                TorsethaugenPeak::new(hsw, tpw, 1.0, n, mw)?,
                TorsethaugenPeak::new(hss, tp, gammas, n, m0)?,
            )
        };
        Ok(Self {
            hs_m: hs,
            tp_s: tp,
            wind,
            swell,
        })
    }

    pub fn density(&self, omega: f64) -> f64 {
        self.wind.density(omega) + self.swell.density(omega)
    }
}

/// The Gamma function for x > 0 (Lanczos, g = 7, 9 terms; relative error ~1e-15).
pub fn gamma_fn(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1-x) = pi / sin(pi x).
        return PI / ((PI * x).sin() * gamma_fn(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m0(s: &WaveSpectrum) -> f64 {
        // Simpson on [0.01, 12] rad/s.
        let (a, b, n) = (0.01, 12.0, 20000);
        let h = (b - a) / n as f64;
        let mut acc = s.density(a) + s.density(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            acc += w * s.density(a + i as f64 * h);
        }
        acc * h / 3.0
    }

    #[test]
    fn gamma_function_known_values() {
        assert!((gamma_fn(5.0) - 24.0).abs() < 1e-12);
        assert!((gamma_fn(0.5) - PI.sqrt()).abs() < 1e-13);
        assert!((gamma_fn(1.5) - 0.5 * PI.sqrt()).abs() < 1e-13);
    }

    #[test]
    fn variance_is_hs_squared_over_16() {
        for s in [
            WaveSpectrum::ittc_t0(3.0, 9.0).unwrap(),
            WaveSpectrum::jonswap(3.0, 2.0 * PI / 9.0, 3.3).unwrap(),
            WaveSpectrum::jonswap(2.0, 0.9, 1.0).unwrap(),
            WaveSpectrum::torsethaugen(3.0, 2.0 * PI / 9.0).unwrap(),
            WaveSpectrum::torsethaugen(4.0, 2.0 * PI / 15.0).unwrap(),
            // Tp exactly at the divide tf = 6.6 Hs^(1/3): a single peak.
            WaveSpectrum::torsethaugen(3.375, 2.0 * PI / 9.9).unwrap(),
        ] {
            let hs = 4.0 * m0(&s).sqrt();
            let expect = match &s {
                WaveSpectrum::Jonswap { hs_m, .. } => *hs_m,
                WaveSpectrum::Torsethaugen(t) => t.hs_m,
                _ => 3.0,
            };
            // DNV's JONSWAP factor and Torsethaugen's fits are good to about 2%.
            assert!((hs / expect - 1.0).abs() < 0.02, "{s:?}: 4 sqrt(m0) = {hs}");
        }
    }

    #[test]
    fn invalid_parameters_are_refused() {
        assert!(WaveSpectrum::ittc_t0(-1.0, 9.0).is_err());
        assert!(WaveSpectrum::ittc_t0(3.0, 0.0).is_err());
        assert!(WaveSpectrum::ittc_t0(10.0, 4.0).is_err()); // steeper than breaking
        assert!(WaveSpectrum::jonswap(3.0, 1.2, 3.3).is_err()); // omega0 sqrt(Hs) > 1.75
        assert!(WaveSpectrum::jonswap(3.0, 0.7, 9.0).is_err());
        assert!(WaveSpectrum::torsethaugen(3.0, 2.0 * PI / 28.0).is_err());
    }
}
