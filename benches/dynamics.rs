//! One RK4 step of the dynamics core (`Simulator::step`): the catalogue vessels in calm
//! water, and the supply vessel in a full environment (the scenario path of
//! benches/environment.rs: JONSWAP sea of 200 frequencies with its RAO first-order and
//! Newman drift loads in 6 DOF, wind with NORSOK gusts, Gauss-Markov current), the
//! environment sample included. Goal: >= 50 000 steps/s with the environment.
//! Steps/s = 1 / (time per iteration).
//!   cargo bench --no-default-features --bench dynamics
//!
//! The environment is sampled once per step, at the step's start, not at each of the four
//! RK4 stages, and its loads are held over the step. Why: one sample of a 200-component sea
//! (200 x 6 DOF first-order terms, the drift sums, 200 elevation terms, 50 gust harmonics)
//! costs about ten times the rest of a step (some 6 us against 0.7 us on this bench), so
//! sampling at every stage would make a step about four times dearer (~25 us, 40 000
//! steps/s: short of the goal); and the environment varies on time scales of seconds (wave
//! periods 4-20 s, gust energy mostly at periods of tens of seconds, current over minutes),
//! far longer than the 10-50 ms step. Holding the load over a step (a zero-order hold: an
//! O(h) error of a smooth forcing, in effect a delay of h/2, a phase lag omega h / 2 of
//! 0.45 deg for a 4 s wave at h = 10 ms, 2.3 deg at 50 ms) changes the response very
//! little. The current is still rotated into BODY at every stage. src/model/simulator.rs
//! documents the same choice.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vessel_sim::config::scenario::Scenario;
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::{Vector3, Vector6};

fn simulator(name: &str) -> (Simulator, Commands) {
    let v = VesselConfig::from_catalogue(name).unwrap().unwrap();
    let n = v.thrusters.len();
    // Fins (the REMUS's rudder and stern planes) deflected: their loads are in the step.
    let commands = Commands {
        tau_body: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1),
        thruster_speed: vec![50.0; n],
        thruster_angle_rad: vec![0.0; n],
        fin_angle_rad: vec![0.05; v.fins.len()],
    };
    let sim = Simulator::new(
        v.vessel,
        v.thrusters,
        Environment::calm(),
        State::at_rest(),
        0.01,
    )
    .with_fins(v.fins);
    (sim, commands)
}

/// The supply vessel on the scenario path, sailing at 3 m/s on its main propellers,
/// in the full environment.
const SUPPLY_FULL_ENVIRONMENT: &str = "\
simulation: {rate_hz: 100, seed: 7}
vessel: supply
initial:
  nu: {u_mps: 3.0}
commands:
  thruster_speed: {main_port: 10.0, main_starboard: 10.0, bow_tunnel_1: 5.0}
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

fn supply_in_full_environment() -> (Simulator, Commands) {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/scenarios");
    let scenario = Scenario::from_yaml_str(SUPPLY_FULL_ENVIRONMENT, "bench", &base).unwrap();
    assert!(
        scenario.raos().is_some(),
        "the supply vessel has RAO tables"
    );
    let sim = scenario.build_simulator().unwrap();
    let waves = sim.environment().waves().expect("a sea");
    assert_eq!(waves.field.components().len(), 200);
    (sim, scenario.initial_commands())
}

fn rk4_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("rk4_step");
    group.throughput(Throughput::Elements(1));
    for name in ["otter", "remus100", "supply"] {
        let (mut sim, commands) = simulator(name);
        group.bench_function(name, |b| {
            b.iter(|| {
                if sim.time_s() > 600.0 {
                    sim.reset_state();
                }
                black_box(sim.step(black_box(&commands)).is_ok())
            })
        });
    }
    // With a current (rotated into BODY at every stage) given as the step's sample.
    let (mut sim, commands) = simulator("otter");
    let sample = EnvironmentSample {
        current_ned_mps: Vector3::new(0.3, -0.2, 0.0),
        ..Default::default()
    };
    group.bench_function("otter_with_current", |b| {
        b.iter(|| {
            if sim.time_s() > 600.0 {
                sim.reset_state();
            }
            black_box(sim.step_with_sample(&commands, sample.clone()).is_ok())
        })
    });
    // The supply vessel with the environment sampled in the step.
    let (mut sim, commands) = supply_in_full_environment();
    group.bench_function("supply_full_environment_200_freq", |b| {
        b.iter(|| {
            if sim.time_s() > 600.0 {
                sim.reset_state();
            }
            black_box(sim.step(black_box(&commands)).is_ok())
        })
    });
    group.finish();
}

criterion_group!(benches, rk4_step);
criterion_main!(benches);
