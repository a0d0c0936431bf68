//! Long-run statistics: wave elevation over 3 simulated hours (4 std = Hs), Gauss-Markov
//! current variance and correlation time independent of the time step, gust variance.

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

/// Simpson's rule of S(f) on a log grid, independent of the harmonic construction.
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
