//! `Environment::sample` must not allocate (it runs once per step in the real-time loop):
//! a counting global allocator watches this thread while a full environment (wind with
//! gusts and wander, spread sea, 3-D Gauss-Markov current, zero-speed current load) is
//! sampled. The RAO wave-load model's own evaluation is the RAO engineer's to check.

mod alloc_support;

use alloc_support::count_allocations;
use vessel_sim::config::environment::{
    build_environment_with_current_load, EnvironmentConfig, VesselCurrentLoadConfig,
    VesselWindConfig,
};
use vessel_sim::model::Vector6;

const SCENARIO: &str = "\
environment:
  wind:
    speed_mps: 12.0
    direction_from_deg: 30.0
    gusts: {spectrum: harris, n_frequencies: 30}
    direction_wander: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.5}
  waves:
    spectrum: torsethaugen
    hs_m: 3.0
    tp_s: 12.0
    n_frequencies: 100
    spreading: {s: 2, n_directions: 3}
  current:
    speed_mps: 0.5
    angle_of_attack_deg: 1.0
    gauss_markov:
      speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.005, max_mps: 1.0}
      direction: {mu_per_s: 0.001, sigma_deg_per_sqrt_s: 0.1}
      angle_of_attack: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.05}
";

#[test]
fn sample_does_not_allocate() {
    let cfg = EnvironmentConfig::from_scenario_yaml("s", SCENARIO).unwrap();
    let wind: VesselWindConfig = serde_yaml::from_str(
        "{coefficients: {model: blendermann, vessel_class: 4}, frontal_area_m2: 900, \
         lateral_area_m2: 5000, length_overall_m: 250, lateral_centroid_height_m: 15}",
    )
    .unwrap();
    let load: VesselCurrentLoadConfig = serde_yaml::from_str(
        "{frontal_area_m2: 50, lateral_area_m2: 200, length_overall_m: 30, symmetric: true, \
         rows: [{angle_deg: 0, cx: -0.1}, {angle_deg: 180, cx: 0.1}]}",
    )
    .unwrap();
    let mut env =
        build_environment_with_current_load(&cfg, Some(&wind), Some(&load), None, 9, "s", SCENARIO)
            .unwrap();
    let nu = Vector6::new(2.0, 0.1, 0.0, 0.0, 0.0, 0.01);
    let (check, n) = count_allocations(|| {
        let mut check = 0.0;
        for i in 0..1000 {
            let t = i as f64 * 0.05;
            let eta = Vector6::new(2.0 * t, 0.1 * t, 0.0, 0.0, 0.0, 0.3);
            let s = env.sample(t, &eta, &nu);
            check += s.wave_elevation_m + s.tau_wind[1] + s.current_ned_mps[0] + s.tau_current[0];
        }
        check
    });
    assert!(check.is_finite());
    assert_eq!(n, 0, "{n} allocations inside Environment::sample");
}
