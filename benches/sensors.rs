//! The cost the sensors add to a tick: the default scenario's Otter suite (IMU with AHRS at
//! 50 Hz, GNSS at 5 Hz, compass at 10 Hz, from a 100 Hz loop), sampled after each step, as
//! the mean over 100 ticks (one whole schedule), and the same suite with every sensor due
//! at every tick (the worst tick). Goal: <= 2 us per tick on average.
//!   cargo bench --bench sensors
//! Time per tick = time per iteration / 100.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::sensors::SensorSuite;

fn suite(every_tick: bool) -> (SensorSuite, vessel_sim::model::simulator::Simulator) {
    let mut s = Scenario::embedded_default().unwrap();
    if every_tick {
        let text = s
            .text
            .replace("  - {name: imu, rate_hz: 50}", "  - {name: imu, rate_hz: 100}\n  - {name: gnss, rate_hz: 100}\n  - {name: compass, rate_hz: 100}");
        s = Scenario::from_yaml_str(&text, "bench", Path::new(".")).unwrap();
    }
    let mut sim = s.build_simulator().unwrap();
    let c = s.initial_commands();
    // A craft in motion in the default sea (ramped in over 10 s).
    for _ in 0..2000 {
        sim.step(&c).unwrap();
    }
    (s.build_sensor_suite(), sim)
}

fn bench(c: &mut Criterion) {
    for (label, every) in [
        ("otter suite, default rates", false),
        ("otter suite, all due every tick", true),
    ] {
        let (mut suite, sim) = suite(every);
        let state = sim.state().clone();
        let env = sim.last_output().environment.clone();
        c.bench_function(&format!("{label}: 100 ticks"), |b| {
            b.iter(|| {
                for _ in 0..100 {
                    suite.sample_state(black_box(&state), black_box(&env));
                }
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
