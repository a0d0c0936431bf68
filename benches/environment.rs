//! One `Environment::sample`: 200 wave frequencies (elevation + the RAO engineer's
//! first-order and drift model), Blendermann wind with NORSOK gusts and a wandering
//! direction, and a Gauss-Markov 3-D current. Goal: >= 100 000 evaluations/s.

use std::sync::Arc;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use vessel_sim::config::environment::{build_environment, EnvironmentConfig, VesselWindConfig};
use vessel_sim::model::environment::rao::VesselRaos;
use vessel_sim::model::Vector6;

const SCENARIO: &str = "\
environment:
  wind:
    speed_mps: 12.0
    direction_from_deg: 30.0
    gusts: {spectrum: norsok, n_frequencies: 50}
    direction_wander: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.5}
  waves: {spectrum: jonswap, hs_m: 3.0, tp_s: 9.0, direction_from_deg: 200, n_frequencies: 200}
  current:
    speed_mps: 0.5
    direction_to_deg: 90.0
    angle_of_attack_deg: 0.0
    gauss_markov:
      speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.005, min_mps: 0.0, max_mps: 1.0}
      direction: {mu_per_s: 0.001, sigma_deg_per_sqrt_s: 0.1}
      angle_of_attack: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.05}
";

const VESSEL_WIND: &str = "\
wind:
  frontal_area_m2: 160.7
  lateral_area_m2: 434.8
  length_overall_m: 55.0
  lateral_centroid_height_m: 5.1
  lateral_centroid_x_m: 1.48
  coefficients: {model: blendermann, vessel_class: research_vessel}
";

fn environment_sample(c: &mut Criterion) {
    let cfg = EnvironmentConfig::from_scenario_yaml("bench", SCENARIO).unwrap();
    let wind = VesselWindConfig::from_vessel_yaml("bench", VESSEL_WIND)
        .unwrap()
        .unwrap();
    // The RAO tables: none until the RAO engineer's loaders land in this branch; then pass
    // e.g. the supply vessel's (config/raos/supply_mss_vessel.json) here.
    let raos: Option<Arc<VesselRaos>> = None;
    let mut env = build_environment(&cfg, Some(&wind), raos, 1, "bench", SCENARIO).unwrap();
    let nu = Vector6::new(3.0, 0.2, 0.0, 0.01, 0.02, 0.03);
    let mut t = 0.0;
    let mut g = c.benchmark_group("environment");
    g.throughput(Throughput::Elements(1));
    g.bench_function("sample_200_freq_wind_gusts_gm_current", |b| {
        b.iter(|| {
            t += 0.01;
            let eta = Vector6::new(3.0 * t, 0.2 * t, 0.0, 0.01, 0.02, 0.3);
            black_box(env.sample(black_box(t), &eta, &nu))
        })
    });
    g.finish();
}

criterion_group!(benches, environment_sample);
criterion_main!(benches);
