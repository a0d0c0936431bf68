//! Long-run statistics: wave elevation over 3 simulated hours (4 std = Hs, and its Welch PSD
//! against S(omega) band by band), Gauss-Markov current variance and correlation time
//! independent of the time step, gust variance against the closed forms of Harris and
//! NORSOK, the wind direction's wander against its Gauss-Markov law.

use vessel_sim::config::environment::{build_environment, EnvironmentConfig};
use vessel_sim::model::environment::gauss_markov::GaussMarkov;
use vessel_sim::model::environment::gusts::{GustField, GustSpectrum};
use vessel_sim::model::rng::Rng;
use vessel_sim::model::Vector6;

fn env_from(yaml: &str, seed: u64) -> vessel_sim::model::environment::Environment {
    let text = format!("environment:\n{yaml}");
    let cfg = EnvironmentConfig::from_scenario_yaml("test.yaml", &text).unwrap();
    build_environment(&cfg, None, None, seed, "test.yaml", &text).unwrap()
}

/// 4 std of the elevation sampled every 0.5 s over 3 h at a fixed point.
fn four_sigma(yaml: &str, seed: u64) -> f64 {
    let env = env_from(yaml, seed);
    let field = &env.waves().unwrap().field;
    let n = (3.0 * 3600.0 / 0.5) as usize;
    let (mut s1, mut s2) = (0.0, 0.0);
    for i in 0..n {
        let z = field.elevation(i as f64 * 0.5, 120.0, -40.0);
        s1 += z;
        s2 += z * z;
    }
    let mean = s1 / n as f64;
    4.0 * (s2 / n as f64 - mean * mean).sqrt()
}

/// 4 sqrt(m0) of a spectrum by Simpson's rule on [0.05, 15] rad/s.
fn hs_of(s: &vessel_sim::model::environment::spectra::WaveSpectrum) -> f64 {
    let (a, b, n) = (0.05, 15.0, 30_000);
    let h = (b - a) / n as f64;
    let mut acc = s.density(a) + s.density(b);
    for i in 1..n {
        acc += if i % 2 == 1 { 4.0 } else { 2.0 } * s.density(a + i as f64 * h);
    }
    4.0 * (acc * h / 3.0).sqrt()
}

#[test]
fn four_std_of_the_elevation_is_hs_for_each_spectrum() {
    let fetch = hs_of(
        &vessel_sim::model::environment::spectra::WaveSpectrum::jonswap_fetch(15.0, 100e3).unwrap(),
    );
    let cases = [
        ("  waves: {spectrum: pierson_moskowitz, hs_m: 2.5}\n", 2.5),
        ("  waves: {spectrum: ittc, hs_m: 3.0, tp_s: 9.0}\n", 3.0),
        ("  waves: {spectrum: ittc, hs_m: 1.5, t1_s: 6.0, direction_from_deg: 30}\n", 1.5),
        ("  waves: {spectrum: ittc, hs_m: 4.0, tz_s: 7.5}\n", 4.0),
        ("  waves: {spectrum: jonswap, hs_m: 3.0, tp_s: 9.0, gamma: 3.3}\n", 3.0),
        ("  waves: {spectrum: jonswap, hs_m: 5.0, w0_rad_s: 0.6, gamma: 1.0}\n", 5.0),
        ("  waves: {spectrum: torsethaugen, hs_m: 3.0, tp_s: 9.0}\n", 3.0),
        ("  waves: {spectrum: torsethaugen, hs_m: 2.0, tp_s: 16.0}\n", 2.0),
        (
            "  waves:\n    spectrum: jonswap\n    hs_m: 2.0\n    tp_s: 8.0\n    n_frequencies: 60\n    \
             spreading: {s: 2, n_directions: 7}\n",
            2.0,
        ),
        (
            "  waves: {spectrum: jonswap_fetch, wind_speed_10m_mps: 15, fetch_m: 100000}\n",
            fetch,
        ),
    ];
    for (seed, (yaml, hs)) in cases.iter().enumerate() {
        let est = four_sigma(yaml, 100 + seed as u64);
        println!("{}: 4 std = {est:.4} m (Hs {hs} m)", yaml.trim());
        assert!(
            (est / hs - 1.0).abs() < 0.03,
            "{yaml}: 4 std = {est} m, Hs = {hs} m"
        );
    }
}

/// Variance and lag-(1/mu) autocorrelation of the current speed sampled every `h` s.
fn current_stats(h: f64, total_s: f64, seed: u64) -> (f64, f64) {
    let mut env = env_from(
        "  current:\n    speed_mps: 1.0\n    direction_to_deg: 0\n    gauss_markov:\n      \
         speed: {mu_per_s: 0.1, sigma_mps_per_sqrt_s: 0.02, min_mps: 0.0, max_mps: 10.0}\n",
        seed,
    );
    let n = (total_s / h) as usize;
    let (eta, nu) = (Vector6::zeros(), Vector6::zeros());
    let x: Vec<f64> = (0..n)
        .map(|i| env.sample(i as f64 * h, &eta, &nu).current_ned_mps[0] - 1.0)
        .collect();
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
    let lag = (10.0 / h).round() as usize;
    let cov = (0..n - lag)
        .map(|i| (x[i] - mean) * (x[i + lag] - mean))
        .sum::<f64>()
        / (n - lag) as f64;
    (var, cov / var)
}

#[test]
fn gauss_markov_current_statistics_do_not_depend_on_the_step() {
    // Theory: variance sigma^2 / (2 mu) = 0.002 m^2/s^2, autocorrelation e^{-mu tau}, e^-1 at tau = 1/mu.
    let var_theory = 0.02f64.powi(2) / (2.0 * 0.1);
    for (h, seed) in [(0.05, 1), (0.5, 2), (5.0, 3)] {
        let (var, rho) = current_stats(h, 400_000.0, seed);
        println!("h = {h} s: variance {var:.6} (theory {var_theory}), rho(10 s) = {rho:.4} (theory {:.4})", (-1.0f64).exp());
        // 400 000 s is 40 000 correlation times: the estimates' standard errors are ~1%.
        assert!(
            (var / var_theory - 1.0).abs() < 0.05,
            "h = {h}: variance {var}"
        );
        assert!((rho - (-1.0f64).exp()).abs() < 0.03, "h = {h}: rho {rho}");
    }
}

#[test]
fn random_walk_variance_grows_as_sigma_squared_t() {
    // mu = 0: Var x(T) = sigma^2 T, whatever the step; 4000 independent walks.
    let (sigma, t_end): (f64, f64) = (0.3, 50.0);
    for h in [0.1f64, 1.0, 25.0] {
        let mut rng = Rng::new(7);
        let runs = 4000;
        let mut s2 = 0.0;
        for _ in 0..runs {
            let mut p = GaussMarkov::new(0.0, 0.0, sigma, f64::NEG_INFINITY, f64::INFINITY);
            let steps = (t_end / h).round() as usize;
            for _ in 0..steps {
                p.advance(h, &mut rng);
            }
            s2 += p.value().powi(2);
        }
        let var = s2 / runs as f64;
        let theory = sigma * sigma * t_end;
        // Standard error of a variance from 4000 normal samples: sqrt(2/4000) = 2.2%.
        assert!(
            (var / theory - 1.0).abs() < 0.08,
            "h = {h}: {var} vs {theory}"
        );
    }
}

#[test]
fn saturation_holds_the_speed_in_its_limits() {
    let mut env = env_from(
        "  current:\n    speed_mps: 0.2\n    gauss_markov:\n      \
         speed: {mu_per_s: 0.0, sigma_mps_per_sqrt_s: 0.5, min_mps: 0.1, max_mps: 0.4}\n",
        5,
    );
    let (eta, nu) = (Vector6::zeros(), Vector6::zeros());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..20_000 {
        let v = env.sample(i as f64 * 0.1, &eta, &nu).current_ned_mps.norm();
        lo = lo.min(v);
        hi = hi.max(v);
    }
    assert!(lo >= 0.1 - 1e-12 && hi <= 0.4 + 1e-12, "{lo} {hi}");
    assert!(
        lo < 0.11 && hi > 0.39,
        "the walk reaches both limits: {lo} {hi}"
    );
}

/// Simpson's rule of S(f) on a log grid: checks the harmonic construction against the crate's
/// own density (the density itself: `gust_variance_matches_the_closed_forms_...`).
fn spectrum_integral(s: &GustSpectrum, u10: f64, lo: f64, hi: f64) -> f64 {
    let n = 20_000;
    let (a, b) = (lo.ln(), hi.ln());
    let h = (b - a) / n as f64;
    let g = |x: f64| s.density(x.exp(), u10) * x.exp();
    let mut acc = g(a) + g(b);
    for i in 1..n {
        acc += if i % 2 == 1 { 4.0 } else { 2.0 } * g(a + i as f64 * h);
    }
    acc * h / 3.0
}

#[test]
fn gust_variance_matches_the_gust_spectrum() {
    for (s, u10) in [
        (
            GustSpectrum::Harris {
                length_scale_m: 1800.0,
                surface_drag_coefficient: 0.0026,
            },
            12.0,
        ),
        (GustSpectrum::Norsok, 15.0),
    ] {
        let (lo, hi) = (0.002, 0.5);
        let theory = spectrum_integral(&s, u10, lo, hi);
        let field = GustField::generate(&s, u10, 200, lo, hi, &mut Rng::new(3));
        assert!(
            (field.variance() / theory - 1.0).abs() < 0.02,
            "{s:?}: harmonics {} vs integral {theory}",
            field.variance()
        );
        // The time series over 1e6 s (2000 cycles of the slowest harmonic) has that variance.
        let n = 1_000_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let u = field.speed_mps(i as f64 * 1.0);
            s1 += u;
            s2 += u * u;
        }
        let var = s2 / n as f64 - (s1 / n as f64).powi(2);
        println!(
            "{s:?}: gust std {:.4} m/s, spectrum {:.4} m/s",
            var.sqrt(),
            theory.sqrt()
        );
        assert!(
            (var / theory - 1.0).abs() < 0.05,
            "{s:?}: {var} vs {theory}"
        );
    }
}

#[test]
fn a_reset_clock_restarts_the_current_process_without_freezing_it() {
    let mut env = env_from(
        "  current:\n    speed_mps: 1.0\n    gauss_markov:\n      \
         speed: {mu_per_s: 0.1, sigma_mps_per_sqrt_s: 0.05, max_mps: 5.0}\n",
        4,
    );
    let (eta, nu) = (Vector6::zeros(), Vector6::zeros());
    for i in 0..=1000 {
        env.sample(i as f64, &eta, &nu);
    }
    // The simulator restarts at t = 0: the process keeps moving from the first new step on.
    let before = env.current().unwrap().velocity_ned();
    let a = env.sample(0.0, &eta, &nu).current_ned_mps;
    assert_eq!(a, before, "going back in time does not advance the process");
    let b = env.sample(1.0, &eta, &nu).current_ned_mps;
    assert_ne!(a, b);
}

/// JONSWAP (Hs, omega0 = 2 pi / Tp, gamma = 3.3) written out from physics.md section 5
/// (MSS `waveSpectrum` type 7), m^2 s: independent of the crate's spectra. The modified PM
/// in omega0: A = 5/16 Hs^2 omega0^4, B = 5/4 omega0^4 (the 487 and 1949 of the T0 form,
/// unrounded: rounded, B moves the low-frequency tail by 4 % at 0.2 rad/s).
fn jonswap_by_hand(omega: f64, hs: f64, tp: f64) -> f64 {
    let omega0 = 2.0 * std::f64::consts::PI / tp;
    let (a, b) = (5.0 / 16.0 * hs * hs * omega0.powi(4), 1.25 * omega0.powi(4));
    let gamma: f64 = 3.3;
    let sigma = if omega <= omega0 { 0.07 } else { 0.09 };
    let r = (-(omega - omega0).powi(2) / (2.0 * sigma * sigma * omega0 * omega0)).exp();
    (1.0 - 0.287 * gamma.ln()) * a * omega.powi(-5) * (-b * omega.powi(-4)).exp() * gamma.powf(r)
}

/// One-sided PSD (m^2 s / rad) of `x` sampled every `dt` s by Welch's method: Hann-windowed
/// segments of `len` samples overlapping by half, at omega_k = 2 pi k / (len dt), k = 1..=k_max.
fn welch(x: &[f64], dt: f64, len: usize, k_max: usize) -> Vec<(f64, f64)> {
    use std::f64::consts::PI;
    let window: Vec<f64> = (0..len)
        .map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / len as f64).cos())
        .collect();
    let w2: f64 = window.iter().map(|w| w * w).sum();
    let (cos, sin): (Vec<f64>, Vec<f64>) = (0..len)
        .map(|n| (2.0 * PI * n as f64 / len as f64).sin_cos())
        .map(|(s, c)| (c, s))
        .unzip();
    let mut psd = vec![0.0; k_max + 1];
    let mut segments = 0;
    let mut start = 0;
    while start + len <= x.len() {
        let seg = &x[start..start + len];
        let mean = seg.iter().sum::<f64>() / len as f64;
        for (k, p) in psd.iter_mut().enumerate().skip(1) {
            let (mut re, mut im) = (0.0, 0.0);
            for n in 0..len {
                let v = window[n] * (seg[n] - mean);
                let idx = (k * n) % len;
                re += v * cos[idx];
                im -= v * sin[idx];
            }
            *p += re * re + im * im;
        }
        segments += 1;
        start += len / 2;
    }
    // |X|^2 dt / sum w^2 is the two-sided density in Hz; x2 one-sided, / 2 pi per rad/s.
    let scale = 2.0 * dt / (w2 * segments as f64) / (2.0 * PI);
    (1..=k_max)
        .map(|k| (2.0 * PI * k as f64 / (len as f64 * dt), psd[k] * scale))
        .collect()
}

#[test]
fn the_simulated_elevation_has_the_spectrum_band_by_band() {
    let (hs, tp, lo, hi, n) = (3.0, 9.0, 0.2, 2.5, 200);
    let yaml = format!(
        "  waves: {{spectrum: jonswap, hs_m: {hs}, tp_s: {tp}, gamma: 3.3, n_frequencies: {n}, \
         omega_min_rad_s: {lo}, omega_max_rad_s: {hi}}}\n"
    );
    let env = env_from(&yaml, 21);
    let field = &env.waves().unwrap().field;

    // Each amplitude is sqrt(2 S(omega_k) d_omega) times one rescale factor (to make
    // sum A^2 / 2 the band's m0): the same for every component, and close to 1.
    let d_omega = (hi - lo) / n as f64;
    let factors: Vec<f64> = field
        .components()
        .iter()
        .map(|c| c.amplitude_m / (2.0 * jonswap_by_hand(c.omega_rad_s, hs, tp) * d_omega).sqrt())
        .filter(|f| f.is_finite())
        .collect();
    let f0 = factors[n / 2];
    let spread = factors
        .iter()
        .map(|f| (f / f0 - 1.0).abs())
        .fold(0.0, f64::max);
    println!("rescale factor {f0:.6}, spread over the components {spread:.1e}");
    assert!(
        spread < 1e-9,
        "amplitudes not sqrt(2 S d_omega) x one factor: {spread}"
    );
    assert!((f0 - 1.0).abs() < 0.01, "rescale factor {f0}");

    // Welch PSD of 3 h sampled every 0.5 s at a fixed point, against S(omega), band by band.
    let dt = 0.5;
    let x: Vec<f64> = (0..(3.0 * 3600.0 / dt) as usize)
        .map(|i| field.elevation(i as f64 * dt, 120.0, -40.0))
        .collect();
    let len = 1024; // 512 s: bins of 0.0123 rad/s
    let psd = welch(&x, dt, len, 260);
    let d_bin = psd[0].0;
    let m0_total: f64 = psd.iter().map(|(_, p)| p * d_bin).sum();
    let mut checked = 0;
    let band = 0.1;
    let mut b_lo = 0.3;
    while b_lo < 2.0 {
        let b_hi = b_lo + band;
        let measured: f64 = psd
            .iter()
            .filter(|(w, _)| *w >= b_lo && *w < b_hi)
            .map(|(_, p)| p * d_bin)
            .sum();
        // The same bins' share of S by the midpoint rule (S varies little over a bin).
        let expected: f64 = psd
            .iter()
            .filter(|(w, _)| *w >= b_lo && *w < b_hi)
            .map(|(w, _)| jonswap_by_hand(*w, hs, tp) * d_bin)
            .sum();
        if expected > 0.02 * hs * hs / 16.0 {
            let ratio = measured / expected;
            println!("band {b_lo:.1}-{b_hi:.1} rad/s: Welch {measured:.4} m^2, S {expected:.4} m^2, ratio {ratio:.3}");
            assert!(
                (ratio - 1.0).abs() < 0.1,
                "band {b_lo:.1}-{b_hi:.1}: {ratio}"
            );
            checked += 1;
        }
        b_lo = b_hi;
    }
    assert!(checked >= 6, "{checked} bands checked");
    println!(
        "Welch m0 {m0_total:.4} m^2, Hs^2/16 {:.4} m^2",
        hs * hs / 16.0
    );
    assert!((m0_total / (hs * hs / 16.0) - 1.0).abs() < 0.03);
}

// Gamma function values (Abramowitz & Stegun tables, to 16 digits) for the closed forms.
const GAMMA_1_3: f64 = 2.678_938_534_707_748; // Gamma(1/3)
const GAMMA_5_6: f64 = 1.128_787_029_908_126; // Gamma(5/6)
const GAMMA_1_N: f64 = 1.065_753_199_519_071; // Gamma(1/n), n = 0.468: Gamma(2.136752)
const GAMMA_2_3N: f64 = 0.886_200_948_568_262; // Gamma(2/(3n)) = Gamma(1.424501)
const GAMMA_5_3N: f64 = 3.557_868_118_170_141; // Gamma(5/(3n)) = Gamma(3.561254)

#[test]
fn gust_variance_matches_the_closed_forms_of_harris_and_norsok() {
    use std::f64::consts::PI;
    // Harris: S(f) = 4 kappa L U / (2 + (f L / U)^2)^(5/6). With x = f L / U,
    // int_0^inf S df = 4 kappa U^2 int_0^inf (2 + x^2)^(-5/6) dx
    //               = 4 kappa U^2 2^(-1/3) sqrt(pi) Gamma(1/3) / (2 Gamma(5/6)).
    let (kappa, l, u): (f64, f64, f64) = (0.0026, 1800.0, 12.0);
    let harris_total =
        4.0 * kappa * u * u * 2f64.powf(-1.0 / 3.0) * PI.sqrt() * GAMMA_1_3 / (2.0 * GAMMA_5_6);
    assert!((harris_total - 2.500_047).abs() < 1e-6, "{harris_total}");
    // NORSOK at z = 10 m: S(f) = 320 (U/10)^2 / (1 + x^n)^(5/(3n)), x = 172 f (U/10)^(-3/4);
    // int_0^inf (1 + x^n)^(-5/(3n)) dx = B(1/n, 2/(3n)) / n (a Beta integral), so
    // sigma^2 = 320 (U/10)^2 / (172 (U/10)^(-3/4)) Gamma(1/n) Gamma(2/(3n)) / (n Gamma(5/(3n))).
    // At U = 15 m/s by hand: 320 x 2.25 / (172 x 0.73778) x 0.56722 = 3.2183 m^2/s^2.
    let n = 0.468;
    let u_n = 15.0;
    let norsok_total = 320.0 * (u_n / 10.0f64).powi(2) / (172.0 * (u_n / 10.0f64).powf(-0.75))
        * GAMMA_1_N
        * GAMMA_2_3N
        / (n * GAMMA_5_3N);
    assert!((norsok_total - 3.2183).abs() < 1e-4, "{norsok_total}");

    // The harmonics over [1e-5, 20] Hz miss at most the tails: below, S(0) f_lo; above, the
    // f^(-5/3) asymptote of both spectra integrated, which bounds them from above.
    let (lo, hi): (f64, f64) = (1e-5, 20.0);
    let cases = [
        (
            GustSpectrum::Harris {
                length_scale_m: l,
                surface_drag_coefficient: kappa,
            },
            u,
            harris_total,
            4.0 * kappa * l * u * 2f64.powf(-5.0 / 6.0) * lo
                + 4.0 * kappa * l * u * (u / l).powf(5.0 / 3.0) * 1.5 * hi.powf(-2.0 / 3.0),
        ),
        (
            GustSpectrum::Norsok,
            u_n,
            norsok_total,
            320.0 * (u_n / 10.0f64).powi(2) * lo
                + 320.0
                    * (u_n / 10.0f64).powi(2)
                    * (172.0 * (u_n / 10.0f64).powf(-0.75)).powf(-5.0 / 3.0)
                    * 1.5
                    * hi.powf(-2.0 / 3.0),
        ),
    ];
    for (s, speed, total, tails) in cases {
        let field = GustField::generate(&s, speed, 800, lo, hi, &mut Rng::new(5));
        let v = field.variance();
        println!("{s:?}: harmonics {v:.4} m^2/s^2, closed form {total:.4} (tails <= {tails:.4})");
        assert!(
            v > 0.99 * (total - tails) && v < 1.01 * total,
            "{s:?}: {v} vs closed form {total} - tails {tails}"
        );
    }
}

#[test]
fn wind_direction_wanders_as_its_gauss_markov_process() {
    // mu = 0.01 1/s, sigma = 0.5 deg/sqrt(s): stationary std sigma / sqrt(2 mu) = 3.536 deg,
    // correlation e^-1 after 1/mu = 100 s, mean the configured 45 deg; speed untouched.
    let yaml = "  wind:\n    speed_mps: 12.0\n    direction_from_deg: 45.0\n    \
                direction_wander: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.5}\n";
    let mut env = env_from(yaml, 9);
    let (dt, n) = (1.0, 1_000_000);
    let mut dev = Vec::with_capacity(n);
    for i in 0..n {
        let s = env.sample(i as f64 * dt, &Vector6::zeros(), &Vector6::zeros());
        let v = s.wind_ned_mps;
        assert!((v.norm() - 12.0).abs() < 1e-9, "speed {}", v.norm());
        // The air moves toward from + 180 deg.
        let from = (-v[1]).atan2(-v[0]).to_degrees();
        dev.push((from - 45.0 + 180.0).rem_euclid(360.0) - 180.0);
    }
    let mean = dev.iter().sum::<f64>() / n as f64;
    let var = dev.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n as f64;
    let lag = 100;
    let cov = (0..n - lag)
        .map(|i| (dev[i] - mean) * (dev[i + lag] - mean))
        .sum::<f64>()
        / (n - lag) as f64;
    let std_theory = 0.5 / (2.0f64 * 0.01).sqrt();
    println!(
        "wander: mean {mean:.3} deg, std {:.3} deg (theory {std_theory:.3}), correlation at 1/mu {:.3}",
        var.sqrt(),
        cov / var
    );
    assert!(mean.abs() < 0.3, "mean deviation {mean} deg");
    assert!((var.sqrt() / std_theory - 1.0).abs() < 0.05);
    assert!((cov / var - (-1.0f64).exp()).abs() < 0.05);
    // Without the section the direction holds still.
    let mut still = env_from("  wind: {speed_mps: 12.0, direction_from_deg: 45.0}\n", 9);
    let a = still
        .sample(0.0, &Vector6::zeros(), &Vector6::zeros())
        .wind_ned_mps;
    let b = still
        .sample(5000.0, &Vector6::zeros(), &Vector6::zeros())
        .wind_ned_mps;
    assert_eq!(a, b);
}
