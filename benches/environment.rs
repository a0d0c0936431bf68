//! One `Environment::sample` for the supply vessel, built through the real config path
//! (`Scenario` with `vessel: supply`, whose catalogue file brings its ShipX/VERES RAO
//! table and Blendermann wind coefficients): JONSWAP waves (elevation, first-order loads
//! (23) in 6 DOF and Newman drift), wind with NORSOK gusts and a wandering direction, and
//! a Gauss-Markov 3-D current. Goal: >= 100 000 evaluations/s.
//!
//! Cases: a long-crested sea of 200 frequencies, and a short-crested one of the same
//! 200 components (40 frequencies x 5 directions, cos-2s spreading).
//!   cargo bench --no-default-features --bench environment

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::Vector6;

/// A supply-vessel scenario whose `waves:` line is `waves`.
fn scenario_yaml(waves: &str) -> String {
    format!(
        "\
simulation: {{rate_hz: 100, seed: 7}}
vessel: supply
environment:
  wind:
    speed_mps: 12.0
    direction_from_deg: 30.0
    gusts: {{spectrum: norsok, n_frequencies: 50}}
    direction_wander: {{mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.5}}
  waves: {waves}
  current:
    speed_mps: 0.5
    direction_to_deg: 90.0
    angle_of_attack_deg: 0.0
    gauss_markov:
      speed: {{mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.005, min_mps: 0.0, max_mps: 1.0}}
      direction: {{mu_per_s: 0.001, sigma_deg_per_sqrt_s: 0.1}}
      angle_of_attack: {{mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.05}}
"
    )
}

/// The long-crested sea of 200 frequencies.
const LONG_CRESTED: &str =
    "{spectrum: jonswap, hs_m: 3.0, tp_s: 9.0, direction_from_deg: 200, n_frequencies: 200}";
/// 40 frequencies x 5 directions = 200 components.
const SHORT_CRESTED: &str = "{spectrum: jonswap, hs_m: 3.0, tp_s: 9.0, \
     direction_from_deg: 200, n_frequencies: 40, spreading: {s: 2.0, n_directions: 5}}";

fn environment(waves: &str) -> Environment {
    let text = scenario_yaml(waves);
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/scenarios");
    let scenario = Scenario::from_yaml_str(&text, "bench", &base).unwrap();
    assert!(
        scenario.raos().is_some(),
        "the supply vessel has RAO tables"
    );
    let env = scenario.build_environment(&scenario.environment).unwrap();
    let waves = env.waves().expect("a sea");
    assert_eq!(waves.field.components().len(), 200);
    env
}

fn environment_sample(c: &mut Criterion) {
    let mut g = c.benchmark_group("environment");
    g.throughput(Throughput::Elements(1));
    for (name, waves) in [
        (
            "supply_200_freq_long_crested_wind_gusts_gm_current",
            LONG_CRESTED,
        ),
        (
            "supply_40x5_short_crested_wind_gusts_gm_current",
            SHORT_CRESTED,
        ),
    ] {
        let mut env = environment(waves);
        let nu = Vector6::new(3.0, 0.2, 0.0, 0.01, 0.02, 0.03);
        let mut t = 0.0;
        g.bench_function(name, |b| {
            b.iter(|| {
                // 100 Hz steps of a craft sailing and slowly turning (the heading
                // interpolation of the RAO table changes every call).
                t += 0.01;
                let eta = Vector6::new(3.0 * t, 0.2 * t, 0.0, 0.01, 0.02, 0.03 * t);
                black_box(env.sample(black_box(t), &eta, &nu))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, environment_sample);
criterion_main!(benches);
