//! The environment's start-up ramp (`environment.ramp_s`): wind and current speeds and wave
//! amplitudes grow with r(t) = (1 - cos(pi t / T)) / 2 from the first sample, so the loads
//! that are linear in amplitude grow as r and the quadratic ones (wind, drift) as r^2; after
//! T the environment is exactly the one without a ramp, and a change while ramping does not
//! restart it.

use std::f64::consts::PI;
use std::path::Path;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::Vector6;

const RAMP_S: f64 = 20.0;

fn scenario(ramp: &str) -> Scenario {
    let text = format!(
        "simulation: {{seed: 5}}\nvessel: supply\nenvironment:\n{ramp}  wind: {{speed_mps: 12.0, direction_from_deg: 30, gusts: {{spectrum: harris}}}}\n  waves: {{spectrum: jonswap, hs_m: 2.5, tp_s: 9.0, direction_from_deg: 160}}\n  current: {{speed_mps: 0.6, direction_to_deg: 45, gauss_markov: {{speed: {{mu_per_s: 0.01, sigma_mps_per_sqrt_s: 0.02}}}}}}\n"
    );
    Scenario::from_yaml_str(&text, "ramp.yaml", Path::new(".")).unwrap()
}

fn envs() -> (Environment, Environment) {
    let with = scenario(&format!("  ramp_s: {RAMP_S}\n"));
    let without = scenario("");
    (
        with.build_environment(&with.environment).unwrap(),
        without.build_environment(&without.environment).unwrap(),
    )
}

fn r(t: f64) -> f64 {
    let x = (t / RAMP_S).clamp(0.0, 1.0);
    0.5 * (1.0 - (PI * x).cos())
}

fn close(a: &Vector6, b: &Vector6) -> bool {
    (a - b).norm() <= 1e-12 * (1.0 + b.norm())
}

#[test]
fn the_sea_wind_and_current_build_up_as_the_ramp_says() {
    let (mut ramped, mut full) = envs();
    let eta = Vector6::new(10.0, -5.0, 0.0, 0.0, 0.0, 0.4);
    let rest = Vector6::zeros();
    let mut checked = 0;
    for k in 0..=300 {
        let t = 0.1 * k as f64;
        let a: EnvironmentSample = ramped.sample(t, &eta, &rest);
        let b = full.sample(t, &eta, &rest);
        let f = r(t);
        assert!(
            (a.current_ned_mps - b.current_ned_mps * f).norm() <= 1e-15,
            "t = {t}"
        );
        assert!(
            (a.wind_ned_mps - b.wind_ned_mps * f).norm() <= 1e-12,
            "t = {t}"
        );
        assert!((a.wave_elevation_m - f * b.wave_elevation_m).abs() <= 1e-12);
        assert!(close(&a.tau_waves, &(b.tau_waves * f)), "t = {t}");
        // Quadratic in amplitude and in the relative wind (the craft is at rest).
        assert!(close(&a.tau_drift, &(b.tau_drift * (f * f))), "t = {t}");
        assert!(close(&a.tau_wind, &(b.tau_wind * (f * f))), "t = {t}");
        if t >= RAMP_S {
            assert_eq!(a, b, "after the ramp: the same environment, to the bit");
        }
        checked += 1;
    }
    assert_eq!(checked, 301);
    assert_eq!(r(0.0), 0.0);
    assert!((ramped.ramp_factor(RAMP_S / 2.0) - 0.5).abs() < 1e-15);
}

#[test]
fn a_change_while_ramping_does_not_restart_it() {
    let s = scenario(&format!("  ramp_s: {RAMP_S}\n"));
    let mut env = s.build_environment(&s.environment).unwrap();
    let eta = Vector6::zeros();
    env.sample(0.0, &eta, &eta);
    env.sample(10.0, &eta, &eta);
    let mut cfg = s.environment.clone();
    cfg.set_parameter("environment.waves.hs_m", 3.0).unwrap();
    let rebuilt = s.rebuild_environment(&s.environment, &cfg, &env).unwrap();
    assert!(
        (rebuilt.ramp_factor(10.0) - 0.5).abs() < 1e-15,
        "the ramp goes on"
    );
    // A fresh environment (a reset) ramps again from its first sample.
    let mut fresh = s.build_environment(&s.environment).unwrap();
    fresh.sample(10.0, &eta, &eta);
    assert_eq!(fresh.ramp_factor(10.0), 0.0);
    assert!((fresh.ramp_factor(20.0) - 0.5).abs() < 1e-15);
}

#[test]
fn a_negative_ramp_is_refused_with_its_key() {
    let text = "vessel: otter\nenvironment:\n  ramp_s: -3\n";
    let e = Scenario::from_yaml_str(text, "r.yaml", Path::new(".")).unwrap_err();
    assert_eq!(e.key_path, "environment.ramp_s", "{e}");
    assert_eq!(e.line, Some(3), "{e}");
    assert!(e.message.contains(">= 0"), "{e}");
}
