//! A World of 1, 10 and 100 Otters (`otter_consistent`) in the default scenario's sea
//! (wind with NORSOK gusts, a spread JONSWAP sea of 500 components on each hull's
//! Froude-Krylov pontoons, a Gauss-Markov current): one `World::step` of every craft,
//! the sea advanced once and evaluated once per craft, every pair of hulls measured.
//! Throughput in craft-steps per second ("elem/s"); a step's time gives the steps per
//! second and the real-time factor at 100 Hz (10 ms steps).
//!   cargo bench --bench world

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vessel_sim::config::fleet::FleetScenario;
use vessel_sim::config::scenario::DEFAULT_SCENARIO;

/// The default scenario's simulation and environment sections with `n` Otters on a grid
/// 30 m apart, each under way on a heading of its own.
fn fleet_text(n: usize) -> String {
    let start = DEFAULT_SCENARIO
        .find("environment:")
        .expect("an environment");
    let mut text = format!(
        "simulation: {{rate_hz: 100, seed: 1}}\n{}\nvessels:\n",
        &DEFAULT_SCENARIO[start..]
    );
    let side = (n as f64).sqrt().ceil() as usize;
    for i in 0..n {
        let (row, col) = (i / side, i % side);
        text += &format!(
            "  - {{name: otter{i}, vessel: otter_consistent, initial: {{eta: {{north_m: {}, east_m: {}, yaw_deg: {}}}}}, commands: {{thruster_speed: {{port: {}, starboard: 80}}}}}}\n",
            30.0 * row as f64,
            30.0 * col as f64,
            (37 * i) % 360,
            70 + (i % 20)
        );
    }
    text
}

fn world_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("world");
    for n in [1usize, 10, 100] {
        let fleet = FleetScenario::from_yaml_str(
            &fleet_text(n),
            "bench",
            Path::new(env!("CARGO_MANIFEST_DIR")),
        )
        .unwrap();
        let mut world = fleet.build_world().unwrap();
        assert_eq!(
            world
                .environment()
                .waves()
                .unwrap()
                .field
                .components()
                .len(),
            500
        );
        // Past the ramp, the sea at full strength.
        for _ in 0..1100 {
            world.step().unwrap();
        }
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(format!("default_sea_{n}_otters"), |b| {
            b.iter(|| {
                world.step().unwrap();
                black_box(world.vessel(0).state().eta[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, world_step);
criterion_main!(benches);
