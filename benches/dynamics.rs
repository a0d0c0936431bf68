//! One RK4 step of the dynamics core, calm water (the environment's own cost is
//! measured in benches/environment.rs). Steps/s = 1 / (time per iteration).
//!   cargo bench --no-default-features --bench dynamics

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::{Vector3, Vector6};

fn simulator(name: &str) -> (Simulator, Commands) {
    let v = VesselConfig::from_catalogue(name).unwrap().unwrap();
    let n = v.thrusters.len();
    let commands = Commands {
        tau_body: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1),
        thruster_speed: vec![50.0; n],
        thruster_angle_rad: vec![0.0; n],
    };
    let sim = Simulator::new(
        v.vessel,
        v.thrusters,
        Environment::calm(),
        State::at_rest(),
        0.01,
    );
    (sim, commands)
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
    group.finish();
}

criterion_group!(benches, rk4_step);
criterion_main!(benches);
